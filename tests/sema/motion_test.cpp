// Motion (issue 10): direction parameters and units in validation, and
// resolve_motion's signs, conversions and spellings under FLU and FRD.
#include <gtest/gtest.h>

#include "nlbtc/codegen.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

Schema load(const std::string& name, const std::string& xml) {
  SourceFile source(name, xml);
  DiagnosticList diagnostics;
  auto schema = load_schema(source, diagnostics);
  if (!schema) throw std::runtime_error(render_all(diagnostics, source));
  return *schema;
}

Schema flu() { return testing::default_schema(); }

Schema frd() {
  const std::string path = std::string(NLBTC_SOURCE_DIR) + "/examples/schemas/auv-frd.xml";
  return load(path, testing::read_text(path));
}

// Every diagnostic of validate + resolve, rendered.
std::string diagnose_resolved(const std::string& lf, const Schema& schema) {
  SourceFile source("case.lf", lf);
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  EXPECT_FALSE(diagnostics.has_errors()) << "must parse: " << render_all(diagnostics, source);
  validate_and_resolve(program, schema, diagnostics);
  return render_all(diagnostics, source);
}

ast::Program resolved(const std::string& lf, const Schema& schema) {
  SourceFile source("case.lf", lf);
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  validate_and_resolve(program, schema, diagnostics);
  EXPECT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
  return program;
}

const ast::Action& only_action(const ast::Program& program) { return std::get<ast::Action>(program.forms.at(0).body->data); }

// "( move ( <param> lambda ( $0 ( <value> ) ) ) )" resolved: "port=spelling".
std::string move_result(const std::string& param, const std::string& value, const Schema& schema) {
  const ast::Program program = resolved("( move ( " + param + " lambda ( $0 ( " + value + " ) ) ) )", schema);
  if (program.forms.empty()) return "(nothing)";
  const ast::Param& p = only_action(program).params.at(0);
  const auto* number = std::get_if<ast::Number>(&p.value.data);
  return p.name + "=" + (number != nullptr ? number->spelling : std::string("(not a number)"));
}

TEST(Motion, EveryDirectionGetsItsAxisAndTheFramesSign) {
  struct Row {
    const char* direction;
    const char* in_flu;
    const char* in_frd;
  };
  const Row rows[] = {
      {"forward", "x=2", "x=2"},        {"back", "x=-2", "x=-2"},         {"left", "y=2", "y=-2"},
      {"right", "y=-2", "y=2"},         {"up", "z=2", "z=-2"},            {"down", "z=-2", "z=2"},
      {"turn_left", "yaw=2", "yaw=-2"}, {"turn_right", "yaw=-2", "yaw=2"}, {"pitch_up", "pitch=-2", "pitch=2"},
      {"pitch_down", "pitch=2", "pitch=-2"}, {"roll_right", "roll=2", "roll=2"}, {"roll_left", "roll=-2", "roll=-2"},
  };
  const Schema in_flu = flu();
  const Schema in_frd = frd();
  for (const Row& row : rows) {
    EXPECT_EQ(move_result(row.direction, "2", in_flu), row.in_flu) << row.direction;
    EXPECT_EQ(move_result(row.direction, "2", in_frd), row.in_frd) << row.direction;
  }
  // Plain axes keep the number as given in both frames.
  for (const char* axis : {"x", "y", "z", "roll", "pitch", "yaw"}) {
    EXPECT_EQ(move_result(axis, "-3", in_flu), std::string(axis) + "=-3");
    EXPECT_EQ(move_result(axis, "-3", in_frd), std::string(axis) + "=-3");
  }
}

TEST(Motion, SignFlipsEditTheSpelling) {
  const Schema schema = flu();
  EXPECT_EQ(move_result("down", "3", schema), "z=-3");
  EXPECT_EQ(move_result("down", "-2", schema), "z=2");
  EXPECT_EQ(move_result("down", "+2", schema), "z=-2");
  EXPECT_EQ(move_result("down", "2.50", schema), "z=-2.50");
  EXPECT_EQ(move_result("down", ".5", schema), "z=-.5");
  EXPECT_EQ(move_result("down", "0", schema), "z=0");
  EXPECT_EQ(move_result("down", "-0", schema), "z=0");
  EXPECT_EQ(move_result("down", "0.0", schema), "z=0.0");
  EXPECT_EQ(move_result("up", "-2", schema), "z=-2");  // a positive direction keeps the spelling
  const ast::Program program = resolved("( move ( back lambda ( $0 ( 3 ) ) ) )", schema);
  EXPECT_EQ(std::get<ast::Number>(only_action(program).params[0].value.data).value, -3.0);
}

TEST(Motion, EveryUnitIsConvertedToThePortUnitWithSixSignificantDigits) {
  const Schema schema = flu();
  const std::pair<const char*, const char*> rows[] = {
      {"2 m", "x=2"},           {"2.50 m", "x=2.50"},   // the port's own unit keeps the spelling
      {"30 cm", "x=0.3"},       {"250 mm", "x=0.25"},    {"1.2 km", "x=1200"},
      {"2 ft", "x=0.6096"},     {"6 in", "x=0.1524"},    {"3 yd", "x=2.7432"},
      {"1 ft", "x=0.3048"},     {"7 ft", "x=2.1336"},    {"13 in", "x=0.3302"},
      {"12345678 mm", "x=12345.7"}, {"1000 km", "x=1000000"}, {"0.001 mm", "x=0.000001"},
      {"100 in", "x=2.54"},     {"0 ft", "x=0"},
  };
  for (const auto& [value, expected] : rows) EXPECT_EQ(move_result("x", value, schema), expected) << value;
  EXPECT_EQ(move_result("yaw", "45 deg", schema), "yaw=45");
  EXPECT_EQ(move_result("yaw", "1 rad", schema), "yaw=57.2958");
  EXPECT_EQ(move_result("yaw", "3.14159265 rad", schema), "yaw=180");
  EXPECT_EQ(move_result("roll", "0.5 rad", schema), "roll=28.6479");
  EXPECT_EQ(move_result("pitch", "-0.25 rad", schema), "pitch=-14.3239");
  // Convert, then sign.
  EXPECT_EQ(move_result("down", "10 ft", schema), "z=-3.048");
  EXPECT_EQ(move_result("turn_right", "1 rad", schema), "yaw=-57.2958");
  EXPECT_EQ(move_result("back", "-2 ft", schema), "x=0.6096");
  EXPECT_EQ(move_result("down", "10 ft", frd()), "z=3.048");
}

TEST(Motion, AnyPortUnitWorksAndAPortWithoutUnitKeepsTheNumber) {
  const Schema schema = load("units.xml",
                             "<root><TreeNodesModel nlbtc_frame=\"FRD\">\n"
                             "<Action ID=\"Dive\">\n"
                             "  <input_port name=\"depth_cm\" type=\"int\" nlbtc_unit=\"cm\" nlbtc_axis=\"z\"/>\n"
                             "  <input_port name=\"heading\" type=\"double\" nlbtc_unit=\"rad\" nlbtc_axis=\"yaw\"/>\n"
                             "  <input_port name=\"speed\" type=\"double\"/>\n"
                             "  <input_port name=\"note\" type=\"std::string\"/>\n"
                             "</Action>\n"
                             "</TreeNodesModel></root>\n");
  const auto param = [&](const std::string& lf) {
    const ast::Program program = resolved("( dive " + lf + " )", schema);
    const ast::Param& p = only_action(program).params.at(0);
    if (const auto* s = std::get_if<ast::String>(&p.value.data)) return p.name + "=\"" + s->text + "\"";
    return p.name + "=" + std::get<ast::Number>(p.value.data).spelling;
  };
  EXPECT_EQ(param("( down lambda ( $0 ( 2 m ) ) )"), "depth_cm=200");
  EXPECT_EQ(param("( up lambda ( $0 ( 1 m ) ) )"), "depth_cm=-100");
  EXPECT_EQ(param("( turn_right lambda ( $0 ( 90 deg ) ) )"), "heading=1.5708");
  EXPECT_EQ(param("( turn_left lambda ( $0 ( 180 ) ) )"), "heading=-180");
  EXPECT_EQ(param("( speed lambda ( $0 ( 2 ft ) ) )"), "speed=2");
  EXPECT_EQ(param("( note lambda ( $0 ( 2 ft ) ) )"), "note=\"2 ft\"");
}

TEST(Motion, IntPortNeedsAnIntegerAfterConversion) {
  const Schema schema = load("units.xml",
                             "<root><TreeNodesModel>\n"
                             "<Action ID=\"Dive\"><input_port name=\"depth_cm\" type=\"int\" nlbtc_unit=\"cm\" "
                             "nlbtc_axis=\"z\"/></Action>\n"
                             "</TreeNodesModel></root>\n");
  EXPECT_EQ(diagnose_resolved("( dive ( down lambda ( $0 ( 1 in ) ) ) )", schema),
            "case.lf:1:29: error: dive.depth_cm expects an integer, got 1 in = -2.54 cm\n"
            "( dive ( down lambda ( $0 ( 1 in ) ) ) )\n"
            "                            ^~~~\n");
  EXPECT_EQ(diagnose_resolved("( dive ( down lambda ( $0 ( 2 m ) ) ) )", schema), "");
}

TEST(Motion, AConversionThatOverflowsIsAnError) {
  const std::string huge = "1" + std::string(308, '0');  // 1e308: a double, but not in metres once in km
  const std::string lf = "( move ( x lambda ( $0 ( " + huge + " km ) ) ) )";
  const std::string rendered = diagnose_resolved(lf, flu());
  EXPECT_EQ(rendered.substr(0, rendered.find('\n')),
            "case.lf:1:26: error: number " + huge + " km is out of range in metres");
}

TEST(Motion, ValidationErrorsAreLocatedAtTheirCause) {
  const Schema schema = flu();
  EXPECT_EQ(diagnose_resolved("( move ( turn_left lambda ( $0 ( 3 m ) ) ) )", schema),
            "case.lf:1:36: error: unit \"m\" (length) does not fit port yaw, which is in degrees\n"
            "( move ( turn_left lambda ( $0 ( 3 m ) ) ) )\n"
            "                                   ^\n");
  EXPECT_EQ(diagnose_resolved("( move ( forward lambda ( $0 ( 90 deg ) ) ) )", schema),
            "case.lf:1:35: error: unit \"deg\" (angle) does not fit port x, which is in metres\n"
            "( move ( forward lambda ( $0 ( 90 deg ) ) ) )\n"
            "                                  ^~~\n");
  EXPECT_EQ(diagnose_resolved("( move ( x lambda ( $0 ( 2 feet ) ) ) )", schema),
            "case.lf:1:28: error: unknown unit \"feet\"; did you mean \"ft\"?\n"
            "( move ( x lambda ( $0 ( 2 feet ) ) ) )\n"
            "                           ^~~~\n");
  EXPECT_EQ(diagnose_resolved("( move ( x lambda ( $0 ( 2 furlongs ) ) ) )", schema),
            "case.lf:1:28: error: unknown unit \"furlongs\"; known units: m, cm, mm, km, ft, in, yd, deg, rad\n"
            "( move ( x lambda ( $0 ( 2 furlongs ) ) ) )\n"
            "                           ^~~~~~~~\n");
  EXPECT_EQ(diagnose_resolved("( move ( forward lambda ( $0 ( 2 ) ) ) ( x lambda ( $1 ( 3 ) ) ) )", schema),
            "case.lf:1:42: error: parameters \"forward\" and \"x\" of action \"move\" are both on axis x; give one\n"
            "( move ( forward lambda ( $0 ( 2 ) ) ) ( x lambda ( $1 ( 3 ) ) ) )\n"
            "                                         ^\n"
            "case.lf:1:10: note: first given here\n"
            "( move ( forward lambda ( $0 ( 2 ) ) ) ( x lambda ( $1 ( 3 ) ) ) )\n"
            "         ^~~~~~~\n");
  EXPECT_EQ(diagnose_resolved("( move ( turn_left lambda ( $0 ( 2 ) ) ) ( turn_right lambda ( $1 ( 3 ) ) ) )", schema),
            "case.lf:1:44: error: parameters \"turn_left\" and \"turn_right\" of action \"move\" are both on axis yaw; "
            "give one\n"
            "( move ( turn_left lambda ( $0 ( 2 ) ) ) ( turn_right lambda ( $1 ( 3 ) ) ) )\n"
            "                                           ^~~~~~~~~~\n"
            "case.lf:1:10: note: first given here\n"
            "( move ( turn_left lambda ( $0 ( 2 ) ) ) ( turn_right lambda ( $1 ( 3 ) ) ) )\n"
            "         ^~~~~~~~~\n");
  EXPECT_EQ(diagnose_resolved("( move ( down lambda ( $0 ( 2 ) ) ) ( down lambda ( $1 ( 3 ) ) ) )", schema),
            "case.lf:1:39: error: duplicate parameter \"down\" for action \"move\"\n"
            "( move ( down lambda ( $0 ( 2 ) ) ) ( down lambda ( $1 ( 3 ) ) ) )\n"
            "                                      ^~~~\n"
            "case.lf:1:10: note: first given here\n"
            "( move ( down lambda ( $0 ( 2 ) ) ) ( down lambda ( $1 ( 3 ) ) ) )\n"
            "         ^~~~\n");
  EXPECT_EQ(diagnose_resolved("( flatten ( down lambda ( $0 ( 2 ) ) ) )", schema),
            "case.lf:1:13: error: unknown parameter \"down\" for action \"flatten\": it has no port on axis z; valid "
            "parameters: num\n"
            "( flatten ( down lambda ( $0 ( 2 ) ) ) )\n"
            "            ^~~~\n"
            "case.lf:1:3: error: action \"flatten\" is missing required parameter \"num\"\n"
            "( flatten ( down lambda ( $0 ( 2 ) ) ) )\n"
            "  ^~~~~~~\n");
  EXPECT_EQ(diagnose_resolved("( move ( down lambda ( $0 ( \"deep\" ) ) ) )", schema),
            "case.lf:1:29: error: move.down expects a number, got \"deep\"\n"
            "( move ( down lambda ( $0 ( \"deep\" ) ) ) )\n"
            "                            ^~~~~~\n");
  EXPECT_EQ(diagnose_resolved("( move ( forwrd lambda ( $0 ( 2 ) ) ) )", schema),
            "case.lf:1:10: error: unknown parameter \"forwrd\" for action \"move\"; did you mean \"forward\"?\n"
            "( move ( forwrd lambda ( $0 ( 2 ) ) ) )\n"
            "         ^~~~~~\n");
  // A direction on a placeholder with no value cannot take its sign; a
  // positive one is only a rename.
  EXPECT_EQ(diagnose_resolved("( move ( down lambda ( $0 ( s0 ) ) ) )", schema),
            "case.lf:1:29: error: direction \"down\" needs the number now to apply its sign (move.z = -s0), but s0 "
            "has no value\n"
            "( move ( down lambda ( $0 ( s0 ) ) ) )\n"
            "                            ^~\n");
  EXPECT_EQ(diagnose_resolved("( move ( up lambda ( $0 ( s0 ) ) ) )", schema), "");
  // A unit on a port without nlbtc_unit is fine: the number is kept.
  EXPECT_EQ(diagnose_resolved("( flatten ( num lambda ( $0 ( 2 ft ) ) ) )", schema), "");
  // Directions count for nlbtc_min_params.
  EXPECT_EQ(diagnose_resolved("( move ( down lambda ( $0 ( 2 ) ) ) )", schema), "");
}

TEST(Motion, BoundValuesCarryTheirUnits) {
  const Schema schema = flu();
  SourceFile source("bind.lf", "( seq ( move ( down lambda ( $0 ( s0 ) ) ) ) ( move ( turn_left lambda ( $1 ( s1 ) ) ) ) )");
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  const BoundValue values[] = {ast::Number{2, "2", "ft"}, ast::Number{3, "3", "m"}};
  bind_placeholders(program, values, diagnostics);
  validate_and_resolve(program, schema, diagnostics);
  // Bound values have no unit text in the LF: the error points at the placeholder.
  EXPECT_EQ(render_all(diagnostics, source),
            "bind.lf:1:79: error: unit \"m\" (length) does not fit port yaw, which is in degrees\n"
            "( seq ( move ( down lambda ( $0 ( s0 ) ) ) ) ( move ( turn_left lambda ( $1 ( s1 ) ) ) ) )\n"
            "                                                                              ^~\n");
  const auto& first = std::get<ast::Action>(std::get<ast::Sequence>(program.forms[0].body->data).children[0]->data);
  EXPECT_EQ(first.params[0].name, "z");
  EXPECT_EQ(std::get<ast::Number>(first.params[0].value.data), (ast::Number{-0.6096, "-0.6096", "m"}));
  ASSERT_TRUE(first.params[0].origin);
  EXPECT_EQ(first.params[0].origin->name, "down");
  EXPECT_EQ(std::get<ast::Number>(first.params[0].origin->value.data), (ast::Number{2, "2", "ft"}));
}

TEST(Motion, ResolutionIsIdempotentAndTheLfStaysAsGiven) {
  const Schema schema = flu();
  const std::string lf =
      "( seq ( move ( down lambda ( $0 ( 2 ft ) ) ) ( turn_left lambda ( $1 ( -1 rad ) ) ) ) "
      "( move ( x lambda ( $0 ( 3 ) ) ) ) ( say ( words lambda ( $0 ( \"hi\" ) ) ) ) )\n";
  SourceFile source("case.lf", lf);
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  validate_and_resolve(program, schema, diagnostics);
  ASSERT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
  const std::string xml = emit_xml(program, schema);
  const std::string ast_dump = emit_ast(program, "case.lf");
  validate_and_resolve(program, schema, diagnostics);
  resolve_motion(program, schema, diagnostics);
  EXPECT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
  EXPECT_EQ(emit_xml(program, schema), xml);
  EXPECT_EQ(emit_ast(program, "case.lf"), ast_dump);
  EXPECT_EQ(emit_lf(program), lf);  // frame-independent, as given
  EXPECT_NE(xml.find("<Move z=\"-0.6096\" yaw=\"-57.2958\"/>"), std::string::npos) << xml;
  // The same LF under FRD: the LF does not change, the tree does.
  ast::Program in_frd = parse_lf(source, diagnostics);
  validate_and_resolve(in_frd, frd(), diagnostics);
  EXPECT_EQ(emit_lf(in_frd), lf);
  EXPECT_NE(emit_xml(in_frd, frd()).find("<Move z=\"0.6096\" yaw=\"57.2958\"/>"), std::string::npos);
}

}  // namespace
}  // namespace nlbtc
