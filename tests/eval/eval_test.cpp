// nlbtc_eval on hand-made scoring files, compiled by a controlled fake: each
// utterance maps to a fixed LF (or is refused), so no model is involved and
// every count in the report is known in advance.
#include "nlbtc/eval.hpp"

#include <gtest/gtest.h>

#include <map>

#include "nlbtc/codegen.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"

namespace {

using nlbtc::DiagnosticList;
using nlbtc::Schema;
using nlbtc::SourceFile;
namespace eval = nlbtc::eval;

Schema robot_schema() {
  const std::string path = std::string(NLBTC_SOURCE_DIR) + "/data/schema/robot.xml";
  SourceFile source(path, nlbtc::read_file(path));  // throws (test fails) when the schema is missing
  DiagnosticList diagnostics;
  std::optional<Schema> schema = nlbtc::load_schema(source, diagnostics);
  if (!schema) throw std::runtime_error("cannot load " + path);
  return std::move(*schema);
}

// A compiler whose answer to each utterance is fixed: the LF it "decodes", or
// no entry at all, which it refuses.
eval::CompileFn fake_compiler(const Schema& schema, std::map<std::string, std::string> answers) {
  return [&schema, answers = std::move(answers)](const std::string& utterance, const std::string& source_name) {
    eval::Compiled compiled;
    const auto it = answers.find(utterance);
    if (it == answers.end()) {
      compiled.refused = true;
      compiled.errors.push_back("cannot place \"" + utterance + "\"");
      return compiled;
    }
    SourceFile lf(source_name, it->second);
    DiagnosticList diagnostics;
    const nlbtc::ast::Program program = nlbtc::parse_lf(lf, diagnostics);
    nlbtc::validate(program, schema, diagnostics);
    if (diagnostics.has_errors()) throw std::logic_error("the fake's own LF is wrong: " + it->second);
    compiled.xml = nlbtc::emit_xml(program, schema);  // with its <TreeNodesModel>, which same_tree skips
    return compiled;
  };
}

std::string all_messages(const DiagnosticList& diagnostics, const SourceFile& source) {
  return nlbtc::render_all(diagnostics, source);
}

const char* kSet =
    "# category, utterance, FLU, FRD\n"
    "directions\tgo forward 3 meters\t( seq ( move ( x lambda ( $0 ( 3 ) ) ) ) )\t=\n"
    "directions\tgo left 2 meters\t( seq ( move ( y lambda ( $0 ( 2 ) ) ) ) )\t( seq ( move ( y lambda ( $0 ( -2 ) ) ) ) )\n"
    "\n"
    "units\tmove forward 2 feet\t( seq ( move ( x lambda ( $0 ( 0.6096 ) ) ) ) )\t=\n"
    "pronouns\tfind the red buoy then grab it\t( seq ( find ( val lambda ( $0 ( \"red buoy\" ) ) ) ) ( grab ( val "
    "lambda ( $1 ( \"red buoy\" ) ) ) ) )\t=\n"
    "refuse\tmake me a sandwich\tREFUSE\tREFUSE\n"
    "refuse\topen the claw\tREFUSE\t=\n"
    "turns\tturn around\t( seq ( move ( yaw lambda ( $0 ( 180 ) ) ) ) )\t=\n";

const std::map<std::string, std::string> kAnswers = {
    {"go forward 3 meters", "( seq ( move ( x lambda ( $0 ( 3 ) ) ) ) )"},
    {"go left 2 meters", "( seq ( move ( y lambda ( $0 ( 2 ) ) ) ) )"},             // right under FLU only
    {"move forward 2 feet", "( seq ( move ( x lambda ( $0 ( 0.6097 ) ) ) ) )"},     // 0.016% off: right
    {"find the red buoy then grab it", "( seq ( find ( val lambda ( $0 ( \"red buoy\" ) ) ) ) ( gate ) )"},
    {"open the claw", "( seq ( gate ) )"},                                          // wrongly accepted
};  // "make me a sandwich" (rightly) and "turn around" (wrongly) are refused

class Eval : public ::testing::Test {
 protected:
  Schema schema_ = robot_schema();
  SourceFile source_{"set.tsv", kSet};
  DiagnosticList diagnostics_;
  eval::ScoreSet set_ = eval::read_score_set(source_, schema_, diagnostics_);
};

TEST_F(Eval, ReadsCategoriesBothFramesAndRefusals) {
  EXPECT_EQ(all_messages(diagnostics_, source_), "");
  ASSERT_EQ(set_.rows.size(), 7u);
  EXPECT_EQ(set_.rows_left_out, 0);
  EXPECT_EQ(set_.rows[0].line, 2);
  EXPECT_EQ(set_.rows[0].category, "directions");
  EXPECT_EQ(set_.rows[0].utterance, "go forward 3 meters");
  EXPECT_EQ(set_.rows[0].expected_xml[0], set_.rows[0].expected_xml[1]);  // "="
  EXPECT_NE(set_.rows[1].expected_xml[0], set_.rows[1].expected_xml[1]);
  EXPECT_EQ(set_.rows[2].line, 5);  // the blank line is skipped, not renumbered
  EXPECT_TRUE(set_.rows[4].must_refuse());
  EXPECT_TRUE(set_.rows[5].must_refuse());
  EXPECT_FALSE(set_.rows[6].must_refuse());
}

TEST_F(Eval, ExactReportUnderFlu) {
  const eval::Report report = eval::score(set_, eval::Frame::FLU, fake_compiler(schema_, kAnswers));
  EXPECT_EQ(eval::format_report(report, false),
            "fully right: 4/7 = 57.1% (FLU trees)\n"
            "  directions  2/2 = 100.0%\n"
            "  units       1/1 = 100.0%\n"
            "  pronouns    0/1 = 0.0%\n"
            "  refuse      1/2 = 50.0%\n"
            "  turns       0/1 = 0.0%\n"
            "out-of-scope commands refused: 1/2 = 50.0%\n"
            "in-scope commands wrongly refused: 1/5 = 20.0%\n");
}

TEST_F(Eval, FrdUsesTheFrdColumn) {
  const eval::Report report = eval::score(set_, eval::Frame::FRD, fake_compiler(schema_, kAnswers));
  EXPECT_EQ(report.overall.right, 3);
  EXPECT_EQ(report.categories[0].category, "directions");
  EXPECT_EQ(report.categories[0].right, 1);
  EXPECT_FALSE(report.results[1].right);  // y=2 is left under FLU, right under FRD
  EXPECT_TRUE(report.results[0].right);   // "=": the FLU tree
}

TEST_F(Eval, ListsEveryMissWithWantGotAndReason) {
  const eval::Report report = eval::score(set_, eval::Frame::FRD, fake_compiler(schema_, kAnswers));
  const std::string text = eval::format_report(report, true);
  EXPECT_EQ(text.substr(0, text.find("fully right")),
            "set.tsv:3: [directions] go left 2 meters\n"
            "  want: Sequence[ Move(y=-2) ]\n"
            "  got:  Sequence[ Move(y=2) ]\n"
            "set.tsv:6: [pronouns] find the red buoy then grab it\n"
            "  want: Sequence[ Find(val=\"red buoy\") Grab(val=\"red buoy\") ]\n"
            "  got:  Sequence[ Find(val=\"red buoy\") Gate ]\n"
            "set.tsv:8: [refuse] open the claw\n"
            "  want: refused\n"
            "  got:  Sequence[ Gate ]\n"
            "set.tsv:9: [turns] turn around\n"
            "  want: Sequence[ Move(yaw=180) ]\n"
            "  got:  refused\n"
            "  error: cannot place \"turn around\"\n");
  EXPECT_NE(text.find("fully right: 3/7 = 42.9% (FRD trees)\n"), std::string::npos) << text;
}

TEST_F(Eval, RefuseRowsAreRightOnlyWhenRefused) {
  const eval::Report report = eval::score(set_, eval::Frame::FLU, fake_compiler(schema_, kAnswers));
  EXPECT_TRUE(report.results[4].refused);
  EXPECT_TRUE(report.results[4].right);  // make me a sandwich: refused
  EXPECT_FALSE(report.results[5].refused);
  EXPECT_FALSE(report.results[5].right);  // open the claw: a tree, so wrong
  EXPECT_TRUE(report.results[6].refused);
  EXPECT_FALSE(report.results[6].right);  // turn around: in scope, refused
  EXPECT_EQ(report.out_of_scope.right, 1);
  EXPECT_EQ(report.out_of_scope.total, 2);
  EXPECT_EQ(report.in_scope_refused.right, 1);
  EXPECT_EQ(report.in_scope_refused.total, 5);
  // A compiler that refuses everything gets every refusal and nothing else.
  const eval::Report refuse_all = eval::score(set_, eval::Frame::FLU, fake_compiler(schema_, {}));
  EXPECT_EQ(refuse_all.overall.right, 2);
  EXPECT_EQ(refuse_all.in_scope_refused.right, 5);
}

TEST(EvalTolerance, NumbersToOneTenthOfAPercent) {
  const auto move_x = [](const char* x) {
    return std::string("<root><BehaviorTree ID=\"MainTree\"><Move x=\"") + x + "\"/></BehaviorTree></root>";
  };
  EXPECT_TRUE(eval::same_tree(move_x("0.6096"), move_x("0.6096")));
  EXPECT_TRUE(eval::same_tree(move_x("2"), move_x("2.0")));
  EXPECT_TRUE(eval::same_tree(move_x("1000"), move_x("1000.9")));   // 0.09%
  EXPECT_FALSE(eval::same_tree(move_x("1000"), move_x("1001.1")));  // 0.11%
  EXPECT_TRUE(eval::same_tree(move_x("-57.2958"), move_x("-57.29578")));
  EXPECT_FALSE(eval::same_tree(move_x("2"), move_x("-2")));
  EXPECT_TRUE(eval::same_tree(move_x("0"), move_x("0.0")));
  EXPECT_FALSE(eval::same_tree(move_x("0"), move_x("0.0001")));
  EXPECT_FALSE(eval::same_tree(move_x("red buoy"), move_x("red  buoy")));  // strings exactly
  EXPECT_FALSE(eval::same_tree(move_x("1"), "<root><BehaviorTree ID=\"MainTree\"><Move y=\"1\"/></BehaviorTree></root>"));
  EXPECT_FALSE(eval::same_tree(move_x("1"), "<root><BehaviorTree ID=\"MainTree\"><Move x=\"1\" y=\"1\"/></BehaviorTree></root>"));
  EXPECT_FALSE(eval::same_tree(move_x("1"), "not xml"));
  // The nodes model only restates the actions used; another tree is a difference.
  EXPECT_TRUE(eval::same_tree(move_x("1"), "<root><BehaviorTree ID=\"MainTree\"><Move x=\"1\"/></BehaviorTree>"
                                           "<TreeNodesModel><Action ID=\"Move\"/></TreeNodesModel></root>"));
  EXPECT_FALSE(eval::same_tree(move_x("1"), "<root><BehaviorTree ID=\"MainTree\"><Move x=\"1\"/></BehaviorTree>"
                                            "<BehaviorTree ID=\"patrol\"><Gate/></BehaviorTree></root>"));
}

TEST(EvalTolerance, AppliesToScoredRows) {
  const Schema schema = robot_schema();
  SourceFile source("t.tsv",
                    "a\t( seq ( move ( x lambda ( $0 ( 0.6096 ) ) ) ) )\n"
                    "b\t( seq ( move ( x lambda ( $0 ( 0.6096 ) ) ) ) )\n"
                    "c\t( seq ( say ( words lambda ( $0 ( \"two\" ) ) ) ) )\n");
  DiagnosticList diagnostics;
  const eval::ScoreSet set = eval::read_score_set(source, schema, diagnostics);
  ASSERT_EQ(set.rows.size(), 3u);
  const eval::Report report = eval::score(set, eval::Frame::FLU,
                                          fake_compiler(schema, {{"a", "( seq ( move ( x lambda ( $0 ( 0.61 ) ) ) ) )"},
                                                                 {"b", "( seq ( move ( x lambda ( $0 ( 0.611 ) ) ) ) )"},
                                                                 {"c", "( seq ( say ( words lambda ( $0 ( 2 ) ) ) ) )"}}));
  EXPECT_TRUE(report.results[0].right);   // 0.066% off
  EXPECT_FALSE(report.results[1].right);  // 0.23% off
  EXPECT_FALSE(report.results[2].right);  // "two" is not 2
  EXPECT_TRUE(report.categories.empty());  // no category column
  EXPECT_EQ(eval::format_report(report, false),
            "fully right: 1/3 = 33.3% (FLU trees)\n"
            "out-of-scope commands refused: 0/0 = -\n"
            "in-scope commands wrongly refused: 0/3 = 0.0%\n");
}

TEST(EvalRead, MalformedRowsAreLocatedErrorsAndLeftOut) {
  const Schema schema = robot_schema();
  SourceFile source("bad.tsv",
                    "cat\tno lf here\n"
                    "a\tb\tc\t( gate )\n"
                    "cat\tgo\t( seq ( gate ) )\t=\textra\n"
                    "refuse\thello\tREFUSE\t( seq ( gate ) )\n"
                    "cat\tgo\t( seq ( gate ) )\tREFUSE\n"
                    "cat\tgo\t( seq ( gate )\n"
                    "cat\tgo\t( seq ( fly ) )\t=\n"
                    "cat\tgo\t( seq ( gate ) )\t( seq ( move ) )\n"
                    "\tgo\t( seq ( gate ) )\n"
                    "cat\tgo\t( seq ( goal ) )\t=\n");
  DiagnosticList diagnostics;
  const eval::ScoreSet set = eval::read_score_set(source, schema, diagnostics);
  ASSERT_EQ(set.rows.size(), 1u);
  EXPECT_EQ(set.rows[0].line, 10);
  EXPECT_EQ(set.rows_left_out, 9);
  std::string messages;
  for (const nlbtc::Diagnostic& d : diagnostics.all()) {
    messages += std::to_string(d.range.begin.line) + ":" + std::to_string(d.range.begin.column) + ": " + d.message + "\n";
  }
  EXPECT_EQ(messages,
            "1:5: expected [category<TAB>]utterance<TAB>LF[<TAB>FRD LF], found no LF column (one that starts with '(' "
            "or is REFUSE)\n"
            "2:5: expected at most a category and an utterance before the LF, found 3 columns\n"
            "3:27: expected at most one column (the FRD LF) after the FLU LF, found 2\n"
            "4:21: a command refused under FLU is refused under FRD too: expected REFUSE or =, found \"( seq ( gate ) )\"\n"
            "5:25: a command with a tree under FLU has one under FRD too: expected an LF or =, found REFUSE\n"
            "6:22: in the expected tree: expected \"(\" or \")\", found end of input\n"
            "7:16: in the expected tree: unknown action \"fly\"; known actions: move, flatten, say, clean, bring, find, "
            "grab, goal, gate\n"
            "8:33: in the expected tree: action \"move\" needs at least 1 parameter of: x, y, z, roll, pitch, yaw\n"
            "9:1: expected a category, found an empty column\n");
}

}  // namespace
