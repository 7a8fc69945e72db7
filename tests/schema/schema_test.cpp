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
      "  <Condition ID=\"IsReady\"/>\n"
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
            "bad.xml:17:4: error: <Condition> is not supported: LF actions are declared as <Action>\n"
            "  <Condition ID=\"IsReady\"/>\n"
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

}  // namespace
}  // namespace nlbtc
