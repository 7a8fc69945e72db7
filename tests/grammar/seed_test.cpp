// Every LF of the published seed data (data/seed) either parses
// into one seq form or is one of the malformed lines verified by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "nlbtc/parser.hpp"
#include "test_support.hpp"

namespace nlbtc {
namespace {

struct SeedLine {
  int line = 0;
  int lf_column = 1;
  std::string lf;
};

// The LF is what follows the TAB or, on the few lines without one, starts at "( seq".
std::vector<SeedLine> seed_lines(const SourceFile& file) {
  std::vector<SeedLine> lines;
  for (int number = 1; !file.line(number).empty() || number < 2; ++number) {
    const std::string_view line = file.line(number);
    std::size_t start = line.find('\t');
    start = start == std::string_view::npos ? line.find("( seq") : start + 1;
    if (start == std::string_view::npos) continue;
    lines.push_back({number, static_cast<int>(start) + 1, std::string(line.substr(start))});
  }
  return lines;
}

void check_seed_file(const std::string& name, std::size_t expected_lines, const std::vector<int>& malformed_lines) {
  const SourceFile file(name, test::read_file(std::string(NLBTC_SOURCE_DIR) + "/data/seed/" + name));
  const std::vector<SeedLine> lines = seed_lines(file);
  ASSERT_EQ(lines.size(), expected_lines);

  std::vector<int> failed;
  for (const SeedLine& seed : lines) {
    const SourceFile lf(name, seed.lf);
    DiagnosticList diagnostics;
    const ast::Program program = parse_lf(lf, diagnostics, ParseOptions{SourcePosition{seed.line, seed.lf_column}});
    if (diagnostics.has_errors()) {
      failed.push_back(seed.line);
      // Located on the seed line itself, inside its LF.
      const Diagnostic& first = diagnostics.all().front();
      EXPECT_EQ(first.range.begin.line, seed.line);
      EXPECT_GE(first.range.begin.column, seed.lf_column);
      EXPECT_EQ(diagnostics.error_count(), 1u) << render_all(diagnostics, file);
      continue;
    }
    ASSERT_EQ(program.forms.size(), 1u) << name << ":" << seed.line;
    EXPECT_TRUE(std::holds_alternative<ast::Sequence>(program.forms[0].body->data)) << name << ":" << seed.line;
    EXPECT_EQ(program.forms[0].range.begin, (SourcePosition{seed.line, seed.lf_column}));

    // The decoder's constraint accepts every step of every valid LF.
    const std::vector<std::string> tokens = test::split_whitespace(seed.lf);
    bool whitespace_tokenizable = true;
    for (const std::string& token : tokens) whitespace_tokenizable &= classify_lf_token(token) != Terminal::Invalid;
    if (!whitespace_tokenizable) continue;  // "(s0" and friends: the dataset check reports them
    for (std::size_t n = 0; n <= tokens.size(); ++n) {
      const PrefixAnalysis analysis = analyze_lf_prefix(std::span(tokens).first(n));
      ASSERT_TRUE(analysis.viable) << name << ":" << seed.line << " prefix " << n;
      const Terminal next = n < tokens.size() ? classify_lf_token(tokens[n]) : Terminal::EndOfInput;
      EXPECT_NE(std::find(analysis.expected.begin(), analysis.expected.end(), next), analysis.expected.end())
          << name << ":" << seed.line << " token " << n;
    }
  }
  EXPECT_EQ(failed, malformed_lines);
}

// Verified by hand: a TAB inside the LF (train 143, 787, 941, 988; test 142),
// a parameter without its "( name" (train 257, 476, 672; test 153), an action
// name without parentheses (train 467: "goal ) )"), a missing "lambda" (train 778).
TEST(Seed, TrainLinesParseExceptTheKnownMalformedOnes) {
  check_seed_file("train_data.txt", 1000, {143, 257, 467, 476, 672, 778, 787, 941, 988});
}

TEST(Seed, TestLinesParseExceptTheKnownMalformedOnes) { check_seed_file("test_data.txt", 250, {142, 153}); }

}  // namespace
}  // namespace nlbtc
