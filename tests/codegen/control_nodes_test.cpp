// The control-node table drives every stage: for each row of kControlNodes a
// sample is built from the row alone (its arguments and its fewest and most
// children) and must parse to that row, validate, round-trip through emit_lf
// and be written with the row's tag and ports. A row added by the README's
// recipe is covered here without a new test; a row without its grammar rule
// (or a rule without its row) fails.
#include <gtest/gtest.h>

#include "btcpp_rules.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/control_nodes.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

// "( parallel -1 1 ( gate ) ( gate ) )", "( sleep ( 2 s ) )", ...
std::string sample(const ControlNodeSpec& spec, int children) {
  std::string lf = "( " + std::string(spec.keyword) + " ";
  for (const ArgSpec& arg : spec.arguments()) lf += arg.kind == ArgKind::Count ? "-1 " : "( 2 s ) ";
  for (int i = 0; i < children; ++i) lf += "( gate ) ";
  return lf + ")";
}

TEST(ControlNodes, TableRowsAreWellFormed) {
  for (const ControlNodeSpec& spec : kControlNodes) {
    SCOPED_TRACE(spec.keyword);
    EXPECT_EQ(classify_lf_token(spec.keyword), lf::control_terminal(spec));
    EXPECT_EQ(lf::control_node(lf::control_terminal(spec)), &spec);
    EXPECT_EQ(lf::spelling(lf::control_terminal(spec)), spec.keyword);
    EXPECT_TRUE(is_builtin_node_id(spec.v4_tag)) << "not a BT.CPP 4 built-in: " << spec.v4_tag;
    EXPECT_GE(spec.min_children, 0);
    EXPECT_TRUE(spec.is_list() || spec.max_children >= spec.min_children);
    for (const ArgSpec& arg : spec.arguments()) {
      EXPECT_FALSE(arg.v4_port.empty());
      EXPECT_EQ(arg.v3_port.empty(), spec.v3_tag.empty());
      // A list's arguments are single tokens before the children (the driver's recovery counts them).
      if (spec.is_list()) {
        EXPECT_EQ(arg.kind, ArgKind::Count);
      }
    }
  }
  EXPECT_LE(kTerminalCount, 64u);
}

TEST(ControlNodes, EveryRowParsesValidatesAndIsWritten) {
  const Schema schema = testing::default_schema();
  for (const ControlNodeSpec& spec : kControlNodes) {
    const int most = spec.is_list() ? spec.min_children + 2 : spec.max_children;
    for (int children = spec.min_children; children <= most; ++children) {
      const std::string lf = sample(spec, children);
      SCOPED_TRACE(lf);
      SourceFile source("sample.lf", lf);
      DiagnosticList diagnostics;
      ast::Program program = parse_lf(source, diagnostics);
      validate_and_resolve(program, schema, diagnostics);
      ASSERT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
      ASSERT_EQ(program.forms.size(), 1u);
      const auto* control = std::get_if<ast::Control>(&program.forms[0].body->data);
      ASSERT_NE(control, nullptr);
      EXPECT_EQ(control->spec, &spec);
      EXPECT_EQ(static_cast<int>(control->children.size()), children);

      EXPECT_EQ(emit_lf(program), lf + "\n");
      const std::string xml = emit_xml(program, schema);
      EXPECT_EQ(testing::check_btcpp_rules(xml), std::vector<std::string>{});
      std::string open = "<" + std::string(spec.v4_tag);
      for (const ArgSpec& arg : spec.arguments()) {
        open += " " + std::string(arg.v4_port) + "=\"" + (arg.kind == ArgKind::Count ? "-1" : "2000") + "\"";
      }
      EXPECT_NE(xml.find(open + (children == 0 ? "/>" : ">")), std::string::npos) << xml;

      DiagnosticList v3_errors;
      check_xml_format(program, XmlFormat::V3, v3_errors);
      EXPECT_EQ(v3_errors.has_errors(), spec.v3_tag.empty());
      if (!spec.v3_tag.empty()) {
        const std::string v3 = emit_xml(program, schema, {.format = XmlFormat::V3});
        EXPECT_NE(v3.find("<" + std::string(spec.v3_tag)), std::string::npos) << v3;
        EXPECT_EQ(testing::check_btcpp_rules(v3, {.format = "3"}), std::vector<std::string>{});
      }
    }
    // One child too few and (for fixed shapes) one too many do not parse.
    for (const int wrong : {spec.min_children - 1, spec.is_list() ? -1 : spec.max_children + 1}) {
      if (wrong < 0) continue;
      const std::string lf = sample(spec, wrong);
      SourceFile source("wrong.lf", lf);
      DiagnosticList diagnostics;
      ast::Program program = parse_lf(source, diagnostics);
      validate(program, schema, diagnostics);
      EXPECT_TRUE(diagnostics.has_errors()) << lf;
    }
  }
}

TEST(ControlNodes, V3WritesParallelThresholdsAndAllAsTheChildCount) {
  const Schema schema = testing::default_schema();
  SourceFile source("p.lf", "( parallel -1 1 ( gate ) ( goal ) ( gate ) )");
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  validate_and_resolve(program, schema, diagnostics);
  ASSERT_FALSE(diagnostics.has_errors());
  EXPECT_NE(emit_xml(program, schema).find("<Parallel success_count=\"-1\" failure_count=\"1\">"), std::string::npos);
  EXPECT_NE(emit_xml(program, schema, {.format = XmlFormat::V3})
                .find("<Parallel success_threshold=\"3\" failure_threshold=\"1\">"),
            std::string::npos);
}

// A schema <Condition> is used like an action and written as a condition.
TEST(ControlNodes, SchemaConditionsAreWrittenAsConditions) {
  SourceFile schema_source("conditions.xml",
                           "<root><TreeNodesModel>\n"
                           "  <Condition ID=\"IsVisible\" nlbtc_lf=\"is_visible\">\n"
                           "    <input_port name=\"val\" type=\"std::string\" nlbtc_required=\"true\">object</input_port>\n"
                           "  </Condition>\n"
                           "  <Action ID=\"Grab\" nlbtc_lf=\"grab\"/>\n"
                           "</TreeNodesModel></root>\n");
  DiagnosticList schema_errors;
  const auto schema = load_schema(schema_source, schema_errors);
  ASSERT_TRUE(schema && !schema_errors.has_errors()) << render_all(schema_errors, schema_source);
  ASSERT_TRUE(schema->find_by_lf_name("is_visible")->is_condition);
  EXPECT_FALSE(schema->find_by_lf_name("grab")->is_condition);

  SourceFile source("c.lf", "( if ( is_visible ( val lambda ( $0 ( \"buoy\" ) ) ) ) ( grab ) )");
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  validate_and_resolve(program, *schema, diagnostics);
  ASSERT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
  const std::string v4 = emit_xml(program, *schema);
  const std::string v3 = emit_xml(program, *schema, {.format = XmlFormat::V3});
  EXPECT_NE(v4.find("<IsVisible val=\"buoy\"/>"), std::string::npos) << v4;
  EXPECT_NE(v4.find("<Condition ID=\"IsVisible\">"), std::string::npos) << v4;  // the model
  EXPECT_NE(v4.find("<Action ID=\"Grab\"/>"), std::string::npos) << v4;
  EXPECT_NE(v3.find("<Condition ID=\"IsVisible\" val=\"buoy\"/>"), std::string::npos) << v3;
  EXPECT_NE(v3.find("<Action ID=\"Grab\"/>"), std::string::npos) << v3;
  EXPECT_EQ(testing::check_btcpp_rules(v4), std::vector<std::string>{});
  EXPECT_EQ(testing::check_btcpp_rules(v3, {.format = "3"}), std::vector<std::string>{});
}

TEST(ControlNodes, ASchemaActionCannotBeNamedLikeAKeyword) {
  SourceFile source("k.xml", "<root><TreeNodesModel><Action ID=\"Snooze\" nlbtc_lf=\"sleep\"/></TreeNodesModel></root>\n");
  DiagnosticList diagnostics;
  load_schema(source, diagnostics);
  EXPECT_EQ(render_all(diagnostics, source),
            "k.xml:1:24: error: LF action name \"sleep\" is an LF keyword; give the action another nlbtc_lf\n"
            "<root><TreeNodesModel><Action ID=\"Snooze\" nlbtc_lf=\"sleep\"/></TreeNodesModel></root>\n"
            "                       ^~~~~~\n");
}

}  // namespace
}  // namespace nlbtc
