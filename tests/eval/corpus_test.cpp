// nlbtc_eval's corpus side: dataset lint (check), the dev split (train) and a
// model's exact match (eval), each against a controlled input.
#include <gtest/gtest.h>

#include <algorithm>

#include "nlbtc/eval.hpp"
#include "nlbtc/io.hpp"

namespace nlbtc::eval {
namespace {

Schema shipped_schema() {
  const SourceFile source("robot.xml", read_file(std::string(NLBTC_SOURCE_DIR) + "/data/schema/robot.xml"));
  DiagnosticList diagnostics(source);
  std::optional<Schema> schema = load_schema(source, diagnostics);
  if (!schema) throw std::runtime_error(render_all(diagnostics));
  return std::move(*schema);
}

TEST(Lint, CountsAndLocatesEveryProblem) {
  const SourceFile data("d.tsv",
                        "move s0 in the x direction\t( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )\n"
                        "say s0\t( seq ( say ( words lambda ( $0 (s0 ) ) ) ) )\n"
                        "rotate s0 degrees\t( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )\n"
                        "do gate ( seq ( gate ) )\n");
  DiagnosticList diagnostics;
  const LintReport report = lint_corpus(data, nullptr, shipped_schema(), diagnostics);
  EXPECT_EQ(format_lint_summary("d.tsv", report),
            "d.tsv: 4 example(s); 1 malformed, 1 off-schema, 0 with warnings, 1 TAB-damaged line(s) recovered, "
            "0 unusable line(s)\n");
  EXPECT_FALSE(report.clean());
  const std::string rendered = render_all(diagnostics);
  EXPECT_NE(rendered.find("d.tsv:2:40: error: token \"(s0\" is not separated by spaces"), std::string::npos) << rendered;
  EXPECT_NE(rendered.find("d.tsv:3:27: error: unknown action \"rotate\""), std::string::npos) << rendered;
  EXPECT_NE(rendered.find("d.tsv:4:9: warning: line has no TAB"), std::string::npos) << rendered;
}

// A corrected LF is checked where it is written, in its corrections row,
// with a note at the dataset line it replaces.
TEST(Lint, ACorrectedLfIsReportedInTheCorrectionsFile) {
  const SourceFile data("d.tsv", "rotate s0 degrees\t( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )\n");
  const SourceFile fixes("fix.tsv",
                         "1\t( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )\t( seq ( mvoe ( yaw lambda ( $0 ( s0 ) ) ) ) )\t"
                         "axis\n");
  DiagnosticList diagnostics;
  const LintReport report = lint_corpus(data, &fixes, shipped_schema(), diagnostics);
  EXPECT_EQ(report.corrections_applied, 1);
  EXPECT_EQ(report.off_schema, 1u);
  EXPECT_EQ(render_all(diagnostics),
            "fix.tsv:1:57: error: unknown action \"mvoe\"; did you mean \"move\"?\n"
            "1\t( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )\t( seq ( mvoe ( yaw lambda ( $0 ( s0 ) ) ) ) )\taxis\n"
            " \t                                             \t        ^~~~\n"
            "d.tsv:1:19: note: in the correction of this line's logical form\n"
            "rotate s0 degrees\t( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )\n"
            "                 \t^~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~\n");
}

TEST(DevSplit, ReproducibleDisjointAndComplete) {
  const Split a = dev_split(10, 0.3, 1);
  EXPECT_EQ(a.dev.size(), 3u);
  EXPECT_EQ(a.train.size(), 7u);
  std::vector<std::size_t> all = a.dev;
  all.insert(all.end(), a.train.begin(), a.train.end());
  std::sort(all.begin(), all.end());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i], i);
  const Split again = dev_split(10, 0.3, 1);
  EXPECT_EQ(again.dev, a.dev);
  EXPECT_EQ(again.train, a.train);
  EXPECT_NE(dev_split(10, 0.3, 2).dev, a.dev);
  EXPECT_TRUE(dev_split(5, 0, 1).dev.empty());
}

TEST(ExactMatch, ScoresTokensAndBreaksDownByActions) {
  Corpus corpus;
  corpus.name = "c.tsv";
  corpus.examples = {{1, "pass the gate", "( seq ( gate ) )"},
                     {3, "say s0 then pass the gate", "( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( gate ) )"},
                     {4, "surface", "( seq ( surface ) )"}};
  const DecodeFn decode = [&](const std::string& utterance) -> std::string {
    if (utterance == "surface") return "( seq ( gate ) )";  // a miss that still compiles
    for (const Example& e : corpus.examples) {
      if (e.utterance == utterance) return e.logical_form;
    }
    return {};
  };
  const ExactMatchReport report = exact_match(corpus, shipped_schema(), decode, true);
  EXPECT_EQ(format_exact_match(report),
            "c.tsv:4: miss\n"
            "  utterance: surface\n"
            "  gold:      ( seq ( surface ) )\n"
            "  predicted: ( seq ( gate ) )\n"
            "exact match: 2/3 = 66.7%\n"
            "compiles under the schema: 3/3 = 100.0%\n"
            "by number of actions:\n"
            "  1 action:  1/2 = 50.0%\n"
            "  2 actions: 1/1 = 100.0%\n");
  EXPECT_EQ(predictions_by_line(report, 4),
            "( seq ( gate ) )\n\n( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( gate ) )\n( seq ( gate ) )\n");
}

}  // namespace
}  // namespace nlbtc::eval
