// The structural checker must reject what BT.CPP 4.10 rejects (BTCPP-NOTES.md),
// and the mock ticker must follow BT.CPP's control-flow semantics.
#include <gtest/gtest.h>

#include "btcpp_rules.hpp"

namespace nlbtc::testing {
namespace {

const std::string kModel =
    "<TreeNodesModel><Action ID=\"Move\"><input_port name=\"x\" type=\"double\"/></Action>"
    "<Action ID=\"Gate\"/><Action ID=\"Goal\"/></TreeNodesModel>";

std::string doc(const std::string& body, const std::string& root_attributes = "BTCPP_format=\"4\"") {
  return "<root " + root_attributes + ">" + body + kModel + "</root>";
}

struct BadCase {
  const char* name;
  std::string xml;
  std::string violation;  // expected to appear in one of the messages
};

TEST(BtcppRules, AcceptsAWellFormedFile) {
  const std::string xml = doc(
      "<BehaviorTree ID=\"MainTree\"><Sequence><Move x=\"1\" _note=\"kept\"/><SubTree ID=\"p\" _autoremap=\"true\"/>"
      "</Sequence></BehaviorTree><BehaviorTree ID=\"p\"><Repeat num_cycles=\"2\"><Gate name=\"g\"/></Repeat>"
      "</BehaviorTree>",
      "BTCPP_format=\"4\" main_tree_to_execute=\"MainTree\"");
  EXPECT_EQ(check_btcpp_rules(xml), std::vector<std::string>{});
}

TEST(BtcppRules, RejectsEachBrokenRule) {
  const std::vector<BadCase> cases = {
      {"format", doc("<BehaviorTree ID=\"MainTree\"><Gate/></BehaviorTree>", "BTCPP_format=\"3\""), "BTCPP_format"},
      {"no main tree attribute",
       doc("<BehaviorTree ID=\"A\"><Gate/></BehaviorTree><BehaviorTree ID=\"B\"><Gate/></BehaviorTree>"),
       "no main_tree_to_execute"},
      {"main names nothing",
       doc("<BehaviorTree ID=\"A\"><Gate/></BehaviorTree>", "BTCPP_format=\"4\" main_tree_to_execute=\"X\""),
       "names no tree"},
      {"two children", doc("<BehaviorTree ID=\"A\"><Gate/><Goal/></BehaviorTree>"), "needs exactly 1"},
      {"tree id with space", doc("<BehaviorTree ID=\"A B\"><Gate/></BehaviorTree>"), "whitespace"},
      {"tree id is node", doc("<BehaviorTree ID=\"Move\"><Gate/></BehaviorTree>"), "is a node in the model"},
      {"tree id is builtin", doc("<BehaviorTree ID=\"Sequence\"><Gate/></BehaviorTree>"), "built-in"},
      {"empty control", doc("<BehaviorTree ID=\"A\"><Fallback/></BehaviorTree>"), "1 or more children"},
      {"decorator two children",
       doc("<BehaviorTree ID=\"A\"><Repeat num_cycles=\"2\"><Gate/><Goal/></Repeat></BehaviorTree>"),
       "exactly 1 child"},
      {"repeat not integer",
       doc("<BehaviorTree ID=\"A\"><Repeat num_cycles=\"2.5\"><Gate/></Repeat></BehaviorTree>"), "not an integer"},
      {"retry missing count", doc("<BehaviorTree ID=\"A\"><RetryUntilSuccessful><Gate/></RetryUntilSuccessful></BehaviorTree>"),
       "missing num_attempts"},
      {"builtin with port", doc("<BehaviorTree ID=\"A\"><Fallback retries=\"3\"><Gate/></Fallback></BehaviorTree>"),
       "\"retries\" is not a port"},
      {"undeclared port", doc("<BehaviorTree ID=\"A\"><Move y=\"1\"/></BehaviorTree>"), "\"y\" is not a port"},
      {"compact with ID", doc("<BehaviorTree ID=\"A\"><Move ID=\"Move\" x=\"1\"/></BehaviorTree>"), "must not carry ID"},
      {"explicit in v4", doc("<BehaviorTree ID=\"A\"><Action ID=\"Move\" x=\"1\"/></BehaviorTree>"), "compact leaf"},
      {"unknown node", doc("<BehaviorTree ID=\"A\"><Fly/></BehaviorTree>"), "unknown node \"Fly\""},
      {"missing subtree", doc("<BehaviorTree ID=\"A\"><SubTree ID=\"nope\"/></BehaviorTree>"), "missing tree"},
      {"subtree cycle",
       doc("<BehaviorTree ID=\"A\"><SubTree ID=\"B\"/></BehaviorTree><BehaviorTree ID=\"B\"><SubTree ID=\"A\"/>"
           "</BehaviorTree>",
           "BTCPP_format=\"4\" main_tree_to_execute=\"A\""),
       "cycle"},
      {"two models", doc("<BehaviorTree ID=\"A\"><Gate/></BehaviorTree>" + kModel), "more than one <TreeNodesModel>"},
      {"not xml", "<root BTCPP_format=\"4\"><BehaviorTree>", "not well-formed"},
  };
  for (const BadCase& c : cases) {
    const std::vector<std::string> violations = check_btcpp_rules(c.xml);
    const bool found = std::any_of(violations.begin(), violations.end(),
                                   [&](const std::string& v) { return v.find(c.violation) != std::string::npos; });
    EXPECT_TRUE(found) << c.name << ": expected \"" << c.violation << "\" among " << ::testing::PrintToString(violations);
  }
}

TEST(BtcppRules, MissingModelIsReportedOnlyWhenRequired) {
  const std::string xml = "<root BTCPP_format=\"4\"><BehaviorTree ID=\"A\"><Sequence/></BehaviorTree></root>";
  EXPECT_EQ(check_btcpp_rules(xml, {.format = "4", .require_nodes_model = false}),
            (std::vector<std::string>{"line 1 <Sequence>: control node needs 1 or more children"}));
  EXPECT_EQ(check_btcpp_rules(xml).size(), 2u);
}

const std::string kFlow = doc(
    "<BehaviorTree ID=\"MainTree\"><Sequence>"
    "<Fallback><Move x=\"1\"/><Gate/></Fallback>"
    "<RetryUntilSuccessful num_attempts=\"3\"><Goal/></RetryUntilSuccessful>"
    "<Repeat num_cycles=\"2\"><SubTree ID=\"p\"/></Repeat>"
    "</Sequence></BehaviorTree><BehaviorTree ID=\"p\"><Move x=\"9\"/></BehaviorTree>",
    "BTCPP_format=\"4\" main_tree_to_execute=\"MainTree\"");

TEST(MockTick, AllSucceedTicksFallbackOnlyUntilFirstSuccess) {
  const TickResult r = mock_tick(kFlow);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.error, "");
  EXPECT_EQ(r.ticks, (std::vector<std::string>{"Move x=1", "Goal", "Move x=9", "Move x=9"}));
}

TEST(MockTick, FailuresDriveFallbackAndRetry) {
  const TickResult r = mock_tick(kFlow, {.failures = {{"Move", 1}, {"Goal", 2}}});
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.ticks, (std::vector<std::string>{"Move x=1", "Gate", "Goal", "Goal", "Goal", "Move x=9", "Move x=9"}));
}

TEST(MockTick, RetryGivesUpAndSequenceStops) {
  const TickResult r = mock_tick(kFlow, {.failures = {{"Goal", -1}}});
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.ticks, (std::vector<std::string>{"Move x=1", "Goal", "Goal", "Goal"}));
}

TEST(MockTick, ReportsTreesItCannotRun) {
  EXPECT_EQ(mock_tick("<root><BehaviorTree ID=\"A\"><SubTree ID=\"A\"/></BehaviorTree></root>").error,
            "tree nesting too deep (SubTree cycle?)");
  EXPECT_EQ(mock_tick("<root/>").error, "no main tree to tick");
}

}  // namespace
}  // namespace nlbtc::testing
