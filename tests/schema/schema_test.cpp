// The action schema is data: the default file loads into the seed's action
// set, and every mistake in a schema file is reported at its line.
#include <gtest/gtest.h>

#include "nlbtc/schema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

std::string load_errors(const std::string& xml) {
  SourceFile source("bad.xml", xml);
  DiagnosticList diagnostics;
  const auto schema = load_schema(source, diagnostics);
  EXPECT_EQ(schema.has_value(), !diagnostics.has_errors());
  return render_all(diagnostics, source);
}

TEST(Schema, DefaultSchemaDeclaresTheSeedActions) {
  const Schema schema = testing::default_schema();
  std::vector<std::string> ids;
  std::vector<std::string> lf_names;
  for (const ActionSpec& action : schema.actions()) {
    ids.push_back(action.node_id);
    lf_names.push_back(action.lf_name);
  }
  EXPECT_EQ(ids, (std::vector<std::string>{"Move", "Flatten", "Say", "Clean", "Bring", "Find", "Grab", "Goal", "Gate"}));
  EXPECT_EQ(lf_names,
            (std::vector<std::string>{"move", "flatten", "say", "clean", "bring", "find", "grab", "goal", "gate"}));

  const ActionSpec* move = schema.find_by_lf_name("move");
  ASSERT_NE(move, nullptr);
  EXPECT_EQ(move->min_params, 1);
  ASSERT_EQ(move->ports.size(), 6u);
  for (const PortSpec& port : move->ports) {
    EXPECT_EQ(port.type, PortType::Double) << port.name;
    EXPECT_FALSE(port.required) << port.name;
  }
  EXPECT_EQ(move->ports[3].name, "roll");
  EXPECT_EQ(move->ports[3].description, "degrees of roll");

  for (const char* name : {"flatten", "say", "bring", "find", "grab"}) {
    const ActionSpec* action = schema.find_by_lf_name(name);
    ASSERT_NE(action, nullptr) << name;
    ASSERT_EQ(action->ports.size(), 1u) << name;
    EXPECT_TRUE(action->ports[0].required) << name;
  }
  EXPECT_EQ(schema.find_by_lf_name("flatten")->ports[0].type, PortType::Double);
  EXPECT_EQ(schema.find_by_lf_name("say")->ports[0].type, PortType::String);

  const PortSpec* obj = schema.find_by_lf_name("clean")->find_port_by_lf_name("obj");
  ASSERT_NE(obj, nullptr);
  EXPECT_FALSE(obj->required);
  EXPECT_EQ(obj->default_value, std::optional<std::string>("area"));
  EXPECT_TRUE(schema.find_by_lf_name("gate")->ports.empty());
  EXPECT_EQ(schema.find_by_lf_name("rotate"), nullptr);
}

TEST(Schema, AddingAnActionNeedsOnlyData) {
  SourceFile source("extra.xml",
                    "<root><TreeNodesModel>\n"
                    "  <Action ID=\"Dive\"><input_port name=\"depth\" nlbtc_lf=\"d\" type=\"int\"/></Action>\n"
                    "</TreeNodesModel></root>\n");
  DiagnosticList diagnostics;
  const auto schema = load_schema(source, diagnostics);
  ASSERT_TRUE(schema.has_value()) << render_all(diagnostics, source);
  const ActionSpec* dive = schema->find_by_lf_name("dive");  // the LF name defaults to the lower-case ID
  ASSERT_NE(dive, nullptr);
  ASSERT_NE(dive->find_port_by_lf_name("d"), nullptr);
  EXPECT_EQ(dive->find_port_by_lf_name("d")->name, "depth");
  EXPECT_EQ(dive->find_port_by_lf_name("d")->type, PortType::Int);
}

TEST(Schema, BothStringSpellingsAreAccepted) {
  EXPECT_EQ(load_errors("<root><TreeNodesModel><Action ID=\"A\"><input_port name=\"a\" type=\"string\"/>"
                        "<input_port name=\"b\" type=\"std::string\"/></Action></TreeNodesModel></root>"),
            "");
}

TEST(Schema, BrokenSchemaGivesLocatedErrors) {
  const std::string xml =
      "<root BTCPP_format=\"4\">\n"
      "<TreeNodesModel>\n"
      "  <Action ID=\"Move\" nlbtc_lf=\"move\" nlbtc_min_params=\"7\">\n"
      "    <input_port name=\"x\" type=\"float\">x</input_port>\n"
      "  </Action>\n"
      "  <Action nlbtc_lf=\"nameless\"/>\n"
      "  <Action ID=\"Move\" nlbtc_lf=\"walk\"/>\n"
      "  <Action ID=\"Walk\" nlbtc_lf=\"move\"/>\n"
      "  <Action ID=\"Say\">\n"
      "    <input_port name=\"words\" type=\"std::string\"/>\n"
      "    <input_port type=\"std::string\" name=\"words\"/>\n"
      "    <output_port name=\"heard\" type=\"std::string\"/>\n"
      "    <input_port name=\"n\" type=\"int\" default=\"2.5\"/>\n"
      "    <input_port name=\"ID\" type=\"int\" nlbtc_required=\"yes\"/>\n"
      "  </Action>\n"
      "  <Action ID=\"Sequence\"/>\n"
      "  <Decorator ID=\"Twice\"/>\n"
      "</TreeNodesModel>\n"
      "</root>\n";
  EXPECT_EQ(load_errors(xml),
            "bad.xml:4:26: error: unknown port type \"float\" for \"Move.x\"; expected double, int or std::string\n"
            "    <input_port name=\"x\" type=\"float\">x</input_port>\n"
            "                         ^~~~\n"
            "bad.xml:3:37: error: nlbtc_min_params is 7 but \"Move\" has only 1 ports\n"
            "  <Action ID=\"Move\" nlbtc_lf=\"move\" nlbtc_min_params=\"7\">\n"
            "                                    ^~~~~~~~~~~~~~~~\n"
            "bad.xml:6:4: error: <Action> has no ID attribute\n"
            "  <Action nlbtc_lf=\"nameless\"/>\n"
            "   ^~~~~~\n"
            "bad.xml:7:11: error: duplicate node ID \"Move\" (first declared on line 3)\n"
            "  <Action ID=\"Move\" nlbtc_lf=\"walk\"/>\n"
            "          ^~\n"
            "bad.xml:8:21: error: duplicate LF action name \"move\" (first declared on line 3)\n"
            "  <Action ID=\"Walk\" nlbtc_lf=\"move\"/>\n"
            "                    ^~~~~~~~\n"
            "bad.xml:11:36: error: duplicate port \"words\" in \"Say\"\n"
            "    <input_port type=\"std::string\" name=\"words\"/>\n"
            "                                   ^~~~\n"
            "bad.xml:12:6: error: <output_port> in \"Say\": LF parameters can only be input ports (<input_port>)\n"
            "    <output_port name=\"heard\" type=\"std::string\"/>\n"
            "     ^~~~~~~~~~~\n"
            "bad.xml:13:37: error: default \"2.5\" of \"Say.n\" is not a valid int\n"
            "    <input_port name=\"n\" type=\"int\" default=\"2.5\"/>\n"
            "                                    ^~~~~~~\n"
            "bad.xml:14:17: error: \"ID\" is not a valid BehaviorTree.CPP port name\n"
            "    <input_port name=\"ID\" type=\"int\" nlbtc_required=\"yes\"/>\n"
            "                ^~~~\n"
            "bad.xml:14:38: error: nlbtc_required must be \"true\" or \"false\", got \"yes\"\n"
            "    <input_port name=\"ID\" type=\"int\" nlbtc_required=\"yes\"/>\n"
            "                                     ^~~~~~~~~~~~~~\n"
            "bad.xml:16:11: error: node ID \"Sequence\" is a BehaviorTree.CPP built-in\n"
            "  <Action ID=\"Sequence\"/>\n"
            "          ^~\n"
            "bad.xml:17:4: error: <Decorator> is not supported: LF actions are declared as <Action> or <Condition>\n"
            "  <Decorator ID=\"Twice\"/>\n"
            "   ^~~~~~~~~\n");
}

TEST(Schema, MalformedXmlAndMissingPartsAreErrors) {
  EXPECT_EQ(load_errors("<root>\n<TreeNodesModel>\n</root>\n"),
            "bad.xml:2:1: error: malformed schema XML (XML_ERROR_MISMATCHED_ELEMENT)\n"
            "<TreeNodesModel>\n"
            "^~~~~~~~~~~~~~~~\n");
  EXPECT_EQ(load_errors("<model/>\n"), "bad.xml:1:2: error: schema must start with <root>\n<model/>\n ^~~~~\n");
  EXPECT_EQ(load_errors("<root/>\n"), "bad.xml:1:2: error: schema has no <TreeNodesModel>\n<root/>\n ^~~~\n");
  EXPECT_NE(load_errors(""), "");
}

TEST(Schema, ClosestNameAllowsOneEditForShortNamesAndTwoForLonger) {
  const std::vector<std::string> actions = {"move", "flatten", "say", "clean", "gate", "goal"};
  EXPECT_EQ(closest_name("mvoe", actions), "move");
  EXPECT_EQ(closest_name("flaten", actions), "flatten");
  EXPECT_EQ(closest_name("sya", actions), "say");
  EXPECT_EQ(closest_name("rotate", actions), "");
  EXPECT_EQ(closest_name("w", {"x", "y", "z"}), "");
  EXPECT_EQ(closest_name("gaol", actions), "goal");
}

// ---- Motion: frame, units, axes (issue 10) ----------------------------------

Schema frd_schema() {
  const std::string path = std::string(NLBTC_SOURCE_DIR) + "/examples/schemas/auv-frd.xml";
  SourceFile source(path, testing::read_text(path));
  DiagnosticList diagnostics;
  auto schema = load_schema(source, diagnostics);
  if (!schema) ADD_FAILURE() << render_all(diagnostics, source);
  return schema.value_or(Schema{});
}

TEST(SchemaMotion, DefaultSchemaIsFluWithMetresAndDegreesOnEachAxis) {
  const Schema schema = testing::default_schema();
  EXPECT_EQ(schema.frame(), Frame::FLU);
  const ActionSpec& move = *schema.find_by_lf_name("move");
  const std::pair<const char*, const char*> expected[] = {{"x", "m"},   {"y", "m"},     {"z", "m"},
                                                          {"roll", "deg"}, {"pitch", "deg"}, {"yaw", "deg"}};
  for (const auto& [name, unit] : expected) {
    const PortSpec* port = move.find_port_by_lf_name(name);
    ASSERT_NE(port, nullptr) << name;
    ASSERT_NE(port->unit, nullptr) << name;
    EXPECT_EQ(port->unit->name, unit) << name;
    ASSERT_TRUE(port->axis.has_value()) << name;
    EXPECT_STREQ(to_string(*port->axis), name);
    EXPECT_EQ(move.find_port_on_axis(*port->axis), port) << name;
  }
  // flatten.num keeps the number as given: no unit, no axis.
  const PortSpec& num = schema.find_by_lf_name("flatten")->ports[0];
  EXPECT_EQ(num.unit, nullptr);
  EXPECT_FALSE(num.axis.has_value());
}

TEST(SchemaMotion, FrdExampleDiffersOnlyInFrame) {
  const Schema flu = testing::default_schema();
  const Schema frd = frd_schema();
  EXPECT_EQ(frd.frame(), Frame::FRD);
  ASSERT_EQ(frd.actions().size(), flu.actions().size());
  for (std::size_t i = 0; i < flu.actions().size(); ++i) {
    EXPECT_EQ(frd.actions()[i].lf_param_names(), flu.actions()[i].lf_param_names()) << flu.actions()[i].node_id;
  }
}

TEST(SchemaMotion, ParameterNamesListPortsThenTheDirectionsOfTheirAxes) {
  const Schema schema = testing::default_schema();
  EXPECT_EQ(schema.find_by_lf_name("move")->lf_param_names(),
            (std::vector<std::string>{"x", "y", "z", "roll", "pitch", "yaw", "forward", "back", "left", "right",
                                      "up", "down", "turn_left", "turn_right", "pitch_up", "pitch_down",
                                      "roll_right", "roll_left"}));
  EXPECT_EQ(schema.find_by_lf_name("flatten")->lf_param_names(), std::vector<std::string>{"num"});
  EXPECT_EQ(schema.find_by_lf_name("say")->lf_param_names(), std::vector<std::string>{"words"});
  EXPECT_TRUE(schema.find_by_lf_name("gate")->lf_param_names().empty());
  EXPECT_TRUE(schema.find_by_lf_name("move")->accepts_param("down"));
  EXPECT_TRUE(schema.find_by_lf_name("move")->accepts_param("x"));
  EXPECT_FALSE(schema.find_by_lf_name("move")->accepts_param("words"));
  EXPECT_FALSE(schema.find_by_lf_name("flatten")->accepts_param("down"));
  EXPECT_EQ(schema.find_by_lf_name("move")->param_axis("turn_left"), Axis::Yaw);
  EXPECT_EQ(schema.find_by_lf_name("move")->param_axis("z"), Axis::Z);
  EXPECT_EQ(schema.find_by_lf_name("flatten")->param_axis("num"), std::nullopt);
}

TEST(SchemaMotion, OnlyTheAxesAnActionHasGiveItDirections) {
  SourceFile source("turn.xml",
                    "<root><TreeNodesModel>\n"
                    "  <Action ID=\"Turn\">\n"
                    "    <input_port name=\"heading\" type=\"double\" nlbtc_unit=\"rad\" nlbtc_axis=\"yaw\"/>\n"
                    "  </Action>\n"
                    "</TreeNodesModel></root>\n");
  DiagnosticList diagnostics;
  const auto schema = load_schema(source, diagnostics);
  ASSERT_TRUE(schema) << render_all(diagnostics, source);
  const ActionSpec& turn = *schema->find_by_lf_name("turn");
  EXPECT_EQ(turn.lf_param_names(), (std::vector<std::string>{"heading", "turn_left", "turn_right"}));
  const auto resolved = schema->resolve_direction(turn, "turn_right");
  ASSERT_TRUE(resolved);
  EXPECT_EQ(resolved->port->name, "heading");
  EXPECT_EQ(resolved->sign, -1);
  EXPECT_EQ(resolved->direction->lf_name, "turn_right");
  EXPECT_FALSE(schema->resolve_direction(turn, "forward"));
  EXPECT_FALSE(schema->resolve_direction(turn, "heading"));
}

// Every direction in both frames: the contract's table.
TEST(SchemaMotion, EveryDirectionResolvesToItsAxisWithTheFramesSign) {
  struct Row {
    const char* direction;
    const char* port;
    int flu;
    int frd;
  };
  const Row rows[] = {{"forward", "x", +1, +1},      {"back", "x", -1, -1},          {"left", "y", +1, -1},
                      {"right", "y", -1, +1},        {"up", "z", +1, -1},            {"down", "z", -1, +1},
                      {"turn_left", "yaw", +1, -1},  {"turn_right", "yaw", -1, +1},  {"pitch_up", "pitch", -1, +1},
                      {"pitch_down", "pitch", +1, -1}, {"roll_right", "roll", +1, +1}, {"roll_left", "roll", -1, -1}};
  const Schema flu = testing::default_schema();
  const Schema frd = frd_schema();
  ASSERT_EQ(directions().size(), std::size(rows));
  for (const Row& row : rows) {
    const auto in_flu = flu.resolve_direction(*flu.find_by_lf_name("move"), row.direction);
    const auto in_frd = frd.resolve_direction(*frd.find_by_lf_name("move"), row.direction);
    ASSERT_TRUE(in_flu && in_frd) << row.direction;
    EXPECT_EQ(in_flu->port->name, row.port) << row.direction;
    EXPECT_EQ(in_frd->port->name, row.port) << row.direction;
    EXPECT_EQ(in_flu->sign, row.flu) << row.direction;
    EXPECT_EQ(in_frd->sign, row.frd) << row.direction;
  }
}

TEST(SchemaMotion, UnitTableHasTheCanonicalSpellingsAndFactors) {
  const std::pair<const char*, double> length[] = {{"m", 1.0},     {"cm", 0.01},   {"mm", 0.001},  {"km", 1000.0},
                                                   {"ft", 0.3048}, {"in", 0.0254}, {"yd", 0.9144}};
  for (const auto& [name, factor] : length) {
    const Unit* unit = find_unit(name);
    ASSERT_NE(unit, nullptr) << name;
    EXPECT_EQ(unit->dimension, Dimension::Length) << name;
    EXPECT_DOUBLE_EQ(unit->factor, factor) << name;
  }
  ASSERT_NE(find_unit("deg"), nullptr);
  EXPECT_EQ(find_unit("deg")->dimension, Dimension::Angle);
  ASSERT_NE(find_unit("rad"), nullptr);
  EXPECT_NEAR(convert(1.0, *find_unit("rad"), *find_unit("deg")), 57.29577951308232, 1e-12);
  EXPECT_NEAR(convert(2.0, *find_unit("ft"), *find_unit("m")), 0.6096, 1e-12);
  EXPECT_NEAR(convert(250.0, *find_unit("cm"), *find_unit("ft")), 8.202099737532808, 1e-12);
  EXPECT_EQ(unit_names(), (std::vector<std::string>{"m", "cm", "mm", "km", "ft", "in", "yd", "deg", "rad"}));
  EXPECT_EQ(find_unit("meters"), nullptr);
  EXPECT_EQ(find_unit("M"), nullptr);
}

TEST(SchemaMotion, FrameUnitAndAxisMistakesGiveLocatedErrors) {
  const std::string xml =
      "<root>\n"
      "<TreeNodesModel nlbtc_frame=\"NED\">\n"
      "  <Action ID=\"Move\">\n"
      "    <input_port name=\"x\" type=\"double\" nlbtc_unit=\"meters\"/>\n"
      "    <input_port name=\"y\" type=\"double\" nlbtc_unit=\"furlong\"/>\n"
      "    <input_port name=\"z\" type=\"double\" nlbtc_axis=\"depth\"/>\n"
      "    <input_port name=\"yaw\" type=\"double\" nlbtc_unit=\"m\" nlbtc_axis=\"yaw\"/>\n"
      "    <input_port name=\"a\" type=\"double\" nlbtc_axis=\"x\"/>\n"
      "    <input_port name=\"b\" type=\"double\" nlbtc_axis=\"x\"/>\n"
      "    <input_port name=\"left\" type=\"double\" nlbtc_axis=\"y\"/>\n"
      "    <input_port name=\"words\" type=\"std::string\" nlbtc_unit=\"m\" nlbtc_axis=\"z\"/>\n"
      "  </Action>\n"
      "</TreeNodesModel>\n"
      "</root>\n";
  EXPECT_EQ(load_errors(xml),
            "bad.xml:2:17: error: nlbtc_frame must be \"FLU\" (x forward, y left, z up) or \"FRD\" (x forward, y right, z "
            "down), got \"NED\"\n"
            "<TreeNodesModel nlbtc_frame=\"NED\">\n"
            "                ^~~~~~~~~~~\n"
            "bad.xml:4:40: error: unknown unit \"meters\" for \"Move.x\"; expected one of m cm mm km ft in yd deg rad\n"
            "    <input_port name=\"x\" type=\"double\" nlbtc_unit=\"meters\"/>\n"
            "                                       ^~~~~~~~~~\n"
            "bad.xml:5:40: error: unknown unit \"furlong\" for \"Move.y\"; expected one of m cm mm km ft in yd deg rad\n"
            "    <input_port name=\"y\" type=\"double\" nlbtc_unit=\"furlong\"/>\n"
            "                                       ^~~~~~~~~~\n"
            "bad.xml:6:40: error: unknown axis \"depth\" for \"Move.z\"; expected x, y, z, roll, pitch or yaw\n"
            "    <input_port name=\"z\" type=\"double\" nlbtc_axis=\"depth\"/>\n"
            "                                       ^~~~~~~~~~\n"
            "bad.xml:7:42: error: port \"Move.yaw\" is on axis yaw but its unit \"m\" is length; axis yaw needs an angle unit\n"
            "    <input_port name=\"yaw\" type=\"double\" nlbtc_unit=\"m\" nlbtc_axis=\"yaw\"/>\n"
            "                                         ^~~~~~~~~~\n"
            "bad.xml:9:40: error: ports \"a\" and \"b\" of \"Move\" are both on axis x\n"
            "    <input_port name=\"b\" type=\"double\" nlbtc_axis=\"x\"/>\n"
            "                                       ^~~~~~~~~~\n"
            "bad.xml:11:49: error: nlbtc_unit on \"Move.words\": only a double or int port has a unit\n"
            "    <input_port name=\"words\" type=\"std::string\" nlbtc_unit=\"m\" nlbtc_axis=\"z\"/>\n"
            "                                                ^~~~~~~~~~\n"
            "bad.xml:11:64: error: nlbtc_axis on \"Move.words\": only a double or int port has an axis\n"
            "    <input_port name=\"words\" type=\"std::string\" nlbtc_unit=\"m\" nlbtc_axis=\"z\"/>\n"
            "                                                               ^~~~~~~~~~\n"
            "bad.xml:10:6: error: LF parameter name \"left\" of \"Move.left\" is also a direction of \"Move\"\n"
            "    <input_port name=\"left\" type=\"double\" nlbtc_axis=\"y\"/>\n"
            "     ^~~~~~~~~~\n");
}

TEST(SchemaMotion, UnitTypoGetsDidYouMean) {
  EXPECT_EQ(load_errors("<root><TreeNodesModel>\n"
                        "<Action ID=\"Turn\"><input_port name=\"a\" type=\"double\" nlbtc_unit=\"dg\"/></Action>\n"
                        "</TreeNodesModel></root>\n"),
            "bad.xml:2:54: error: unknown unit \"dg\" for \"Turn.a\"; did you mean \"deg\"?\n"
            "<Action ID=\"Turn\"><input_port name=\"a\" type=\"double\" nlbtc_unit=\"dg\"/></Action>\n"
            "                                                     ^~~~~~~~~~\n");
}

}  // namespace
}  // namespace nlbtc
