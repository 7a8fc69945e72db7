// Code generators on hand-built ASTs: exact output, escaping, defaults,
// placeholders, tree naming, and the structural rules of BT.CPP.
#include <gtest/gtest.h>

#include "ast_builder.hpp"
#include "btcpp_rules.hpp"
#include "nlbtc/codegen.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

using namespace nlbtc::testing;

class Codegen : public ::testing::Test {
 protected:
  Schema schema = default_schema();
};

TEST_F(Codegen, SingleMainFormIsMainTreeWithModelOfUsedActionsOnly) {
  const auto p = program(main_form(seq(action("move", {param("x", number("2.50"))}), action("gate"))));
  EXPECT_EQ(emit_xml(p, schema),
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<root BTCPP_format=\"4\">\n"
            "  <BehaviorTree ID=\"MainTree\">\n"
            "    <Sequence>\n"
            "      <Move x=\"2.50\"/>\n"
            "      <Gate/>\n"
            "    </Sequence>\n"
            "  </BehaviorTree>\n"
            "  <TreeNodesModel>\n"
            "    <Action ID=\"Move\">\n"
            "      <input_port name=\"x\" type=\"double\">metres along x</input_port>\n"
            "      <input_port name=\"y\" type=\"double\">metres along y</input_port>\n"
            "      <input_port name=\"z\" type=\"double\">metres along z (depth)</input_port>\n"
            "      <input_port name=\"roll\" type=\"double\">degrees of roll</input_port>\n"
            "      <input_port name=\"pitch\" type=\"double\">degrees of pitch</input_port>\n"
            "      <input_port name=\"yaw\" type=\"double\">degrees of yaw</input_port>\n"
            "    </Action>\n"
            "    <Action ID=\"Gate\"/>\n"
            "  </TreeNodesModel>\n"
            "</root>\n");
}

TEST_F(Codegen, SingleActionBodyIsTheTreesOnlyChild) {
  const auto p = program(main_form(action("gate")));
  const std::string xml = emit_xml(p, schema, {.format = XmlFormat::V4, .include_nodes_model = false});
  EXPECT_EQ(xml,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<root BTCPP_format=\"4\">\n"
            "  <BehaviorTree ID=\"MainTree\">\n"
            "    <Gate/>\n"
            "  </BehaviorTree>\n"
            "</root>\n");
  EXPECT_TRUE(check_btcpp_rules(xml, {.format = "4", .require_nodes_model = false}).empty());
}

TEST_F(Codegen, AttributesAreEscapedAndFollowSchemaPortOrder) {
  const auto p = program(main_form(seq(action("say", {param("words", text("a \"b\" & <c> 'd'"))}),
                                       action("move", {param("yaw", number("-3")), param("x", number("+0.5"))}))));
  const std::string xml = emit_xml(p, schema);
  EXPECT_NE(xml.find("<Say words=\"a &quot;b&quot; &amp; &lt;c&gt; &apos;d&apos;\"/>"), std::string::npos) << xml;
  // BT.CPP 4.10 parses numbers with std::from_chars, which rejects a leading "+": it is dropped.
  EXPECT_NE(xml.find("<Move x=\"0.5\" yaw=\"-3\"/>"), std::string::npos) << xml;
  const TickResult run = mock_tick(xml);
  EXPECT_TRUE(run.success);
  EXPECT_EQ(run.ticks, (std::vector<std::string>{"Say words=a \"b\" & <c> 'd'", "Move x=0.5 yaw=-3"}));
}

TEST_F(Codegen, UnboundPlaceholderBecomesBlackboardEntry) {
  const auto p = program(main_form(action("grab", {param("val", placeholder(3), 3)})));
  EXPECT_NE(emit_xml(p, schema).find("<Grab val=\"{s3}\"/>"), std::string::npos);
}

TEST_F(Codegen, MissingParameterWithDefaultIsWrittenExplicitly) {
  const auto p = program(main_form(seq(action("clean"), action("clean", {param("obj", text("hull"))}))));
  const std::string xml = emit_xml(p, schema);
  EXPECT_NE(xml.find("<Clean obj=\"area\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Clean obj=\"hull\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<input_port name=\"obj\" type=\"std::string\" default=\"area\">what to clean</input_port>"),
            std::string::npos)
      << xml;
}

TEST_F(Codegen, SeveralMainFormsAreLineTreesCalledInOrder) {
  const auto p = program(main_form(action("gate"), 1), subtree("patrol", action("goal"), 2),
                         main_form(run("patrol"), 4), main_form(action("gate"), 4, 20));
  EXPECT_EQ(main_tree_ids(p), (std::vector<std::string>{"Line1", "Line4_1", "Line4_20"}));
  const std::string xml = emit_xml(p, schema, {.format = XmlFormat::V4, .include_nodes_model = false});
  EXPECT_EQ(xml,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<root BTCPP_format=\"4\" main_tree_to_execute=\"MainTree\">\n"
            "  <BehaviorTree ID=\"MainTree\">\n"
            "    <Sequence>\n"
            "      <SubTree ID=\"Line1\" _autoremap=\"true\"/>\n"
            "      <SubTree ID=\"Line4_1\" _autoremap=\"true\"/>\n"
            "      <SubTree ID=\"Line4_20\" _autoremap=\"true\"/>\n"
            "    </Sequence>\n"
            "  </BehaviorTree>\n"
            "  <BehaviorTree ID=\"Line1\">\n"
            "    <Gate/>\n"
            "  </BehaviorTree>\n"
            "  <BehaviorTree ID=\"Line4_1\">\n"
            "    <SubTree ID=\"patrol\" _autoremap=\"true\"/>\n"
            "  </BehaviorTree>\n"
            "  <BehaviorTree ID=\"Line4_20\">\n"
            "    <Gate/>\n"
            "  </BehaviorTree>\n"
            "  <BehaviorTree ID=\"patrol\">\n"
            "    <Goal/>\n"
            "  </BehaviorTree>\n"
            "</root>\n");
  EXPECT_EQ(mock_tick(xml).ticks, (std::vector<std::string>{"Gate", "Goal", "Gate"}));
}

TEST_F(Codegen, OneMainFormAndASubtreeNeedMainTreeToExecute) {
  const auto p = program(subtree("patrol", action("goal"), 1), main_form(repeat(2, run("patrol")), 2));
  const std::string xml = emit_xml(p, schema);
  EXPECT_NE(xml.find("<root BTCPP_format=\"4\" main_tree_to_execute=\"MainTree\">"), std::string::npos) << xml;
  EXPECT_TRUE(check_btcpp_rules(xml).empty());
  EXPECT_EQ(mock_tick(xml).ticks, (std::vector<std::string>{"Goal", "Goal"}));
}

TEST_F(Codegen, V3UsesExplicitLeavesAndSharedBlackboardSubtrees) {
  const auto p = program(subtree("patrol", action("move", {param("z", number("1"))}), 1),
                         main_form(retry(4, fallback(action("find", {param("val", placeholder(0))}), run("patrol"))), 2));
  const std::string xml = emit_xml(p, schema, {.format = XmlFormat::V3, .include_nodes_model = false});
  EXPECT_EQ(xml,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<root BTCPP_format=\"3\" main_tree_to_execute=\"MainTree\">\n"
            "  <BehaviorTree ID=\"MainTree\">\n"
            "    <RetryUntilSuccessful num_attempts=\"4\">\n"
            "      <Fallback>\n"
            "        <Action ID=\"Find\" val=\"{s0}\"/>\n"
            "        <SubTree ID=\"patrol\" __shared_blackboard=\"true\"/>\n"
            "      </Fallback>\n"
            "    </RetryUntilSuccessful>\n"
            "  </BehaviorTree>\n"
            "  <BehaviorTree ID=\"patrol\">\n"
            "    <Action ID=\"Move\" z=\"1\"/>\n"
            "  </BehaviorTree>\n"
            "</root>\n");
  EXPECT_TRUE(check_btcpp_rules(emit_xml(p, schema, {.format = XmlFormat::V3}), {.format = "3"}).empty());
  const TickResult run = mock_tick(xml, {.failures = {{"Find", -1}}});
  EXPECT_EQ(run.ticks, (std::vector<std::string>{"Find val={s0}", "Move z=1"}));
}

TEST_F(Codegen, OutputIsDeterministic) {
  const auto p = program(main_form(seq(action("say", {param("words", text("x"))}), action("clean"))),
                         main_form(fallback(action("gate"), action("goal")), 2));
  EXPECT_EQ(emit_xml(p, schema), emit_xml(p, schema));
  EXPECT_EQ(emit_dot(p, schema), emit_dot(p, schema));
}

TEST_F(Codegen, LfIsCanonicalSingleLinePerForm) {
  const auto p = program(
      main_form(seq(action("move", {param("x", placeholder(0), 0)}), action("say", {param("words", text("a\"b\\c"), 1)}))),
      subtree("p", repeat(3, retry(2, fallback(action("gate"), run("q")))), 2));
  EXPECT_EQ(emit_lf(p),
            "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( say ( words lambda ( $1 ( \"a\\\"b\\\\c\" ) ) ) ) )\n"
            "( subtree p ( repeat 3 ( retry 2 ( fallback ( gate ) ( run q ) ) ) ) )\n");
}

TEST_F(Codegen, AstDumpShowsEveryNodeWithItsRange) {
  auto p = program(main_form(seq(action("move", {param("x", number("2.5"), 1)}))), subtree("s", run("s"), 2));
  p.forms[0].body->range = {{1, 1}, {1, 44}};
  EXPECT_EQ(emit_ast(p, "in.lf"),
            "Program in.lf\n"
            "  Main @1:1-1:2\n"
            "    Sequence @1:1-1:44\n"
            "      Action move @1:1-1:1\n"
            "        Param x $1 = number 2.5 @1:1-1:1\n"
            "  Subtree s @2:1-2:2\n"
            "    Run s @1:1-1:1\n");
}

TEST_F(Codegen, DotNamesNodesInPreOrderAndLinksSubtreeCalls) {
  const auto p = program(main_form(seq(action("flatten", {param("num", number("3"))}), run("p"))),
                         subtree("p", action("say", {param("words", text("hi \"you\""))}), 2));
  EXPECT_EQ(emit_dot(p, schema),
            "digraph nlbtc {\n"
            "  node [fontname=\"Helvetica\"];\n"
            "  n0 [label=\"BehaviorTree\\nMainTree\", shape=doubleoctagon];\n"
            "  n1 [label=\"Sequence\", shape=box];\n"
            "  n2 [label=\"Flatten\\nnum=3\", shape=ellipse];\n"
            "  n1 -> n2;\n"
            "  n3 [label=\"SubTree\\np\", shape=component];\n"
            "  n1 -> n3;\n"
            "  n0 -> n1;\n"
            "  n4 [label=\"BehaviorTree\\np\", shape=doubleoctagon];\n"
            "  n5 [label=\"Say\\nwords=hi \\\"you\\\"\", shape=ellipse];\n"
            "  n4 -> n5;\n"
            "  n3 -> n4 [style=dashed];\n"
            "}\n");
}

}  // namespace
}  // namespace nlbtc
