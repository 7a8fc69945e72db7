#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/control_nodes.hpp"
#include "nlbtc/parser.hpp"
#include "test_support.hpp"

namespace nlbtc {
namespace {

using T = Terminal;

PrefixAnalysis analyze(const std::string& prefix) { return analyze_lf_prefix(test::split_whitespace(prefix)); }

// The given terminals and every control-node keyword, in Terminal order.
std::vector<T> with_controls(std::vector<T> terminals) {
  for (const ControlNodeSpec& spec : kControlNodes) terminals.push_back(lf::control_terminal(spec));
  std::sort(terminals.begin(), terminals.end());
  return terminals;
}

const std::vector<T> kNodeHeads = with_controls({T::Seq, T::Fallback, T::Repeat, T::Retry, T::Run, T::Identifier});
const std::vector<T> kFormHeads =
    with_controls({T::Seq, T::Fallback, T::Repeat, T::Retry, T::SubTree, T::Run, T::Identifier});

TEST(Prefix, ExpectedSetsAreExact) {
  const struct {
    const char* prefix;
    std::vector<T> expected;
  } cases[] = {
      {"", {T::LParen}},
      {"(", kFormHeads},
      {"( seq", {T::LParen, T::RParen}},
      {"( seq (", kNodeHeads},
      {"( seq ( move", {T::LParen, T::RParen}},
      {"( seq ( move (", {T::Identifier}},
      {"( seq ( move ( x", {T::Lambda}},
      {"( seq ( move ( x lambda", {T::LParen}},
      {"( seq ( move ( x lambda (", {T::LambdaVar}},
      {"( seq ( move ( x lambda ( $0", {T::LParen}},
      {"( seq ( move ( x lambda ( $0 (", {T::Placeholder, T::Integer, T::Decimal, T::String}},
      {"( seq ( move ( x lambda ( $0 ( s0", {T::RParen}},
      {"( seq ( move ( x lambda ( $0 ( s0 ) ) )", {T::LParen, T::RParen}},
      {"( seq ( move ( x lambda ( $0 ( s0 ) ) ) )", {T::LParen, T::RParen}},
      {"( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )", {T::LParen, T::EndOfInput}},
      {"( gate )", {T::LParen, T::EndOfInput}},
      {"( repeat", {T::Integer}},
      {"( repeat -3", {T::LParen}},
      {"( repeat 3 (", kNodeHeads},
      {"( retry 2 ( gate )", {T::RParen}},
      {"( subtree", {T::Identifier}},
      {"( subtree a", {T::LParen}},
      {"( subtree a ( run", {T::Identifier}},
      {"( subtree a ( run b", {T::RParen}},
      {"( subtree a ( run b )", {T::RParen}},
      {"( subtree a ( run b ) ) (", kFormHeads},
      // Control nodes: the LR tables know each form's exact shape.
      {"( if", {T::LParen}},
      {"( if (", kNodeHeads},
      {"( if ( gate )", {T::LParen}},
      {"( if ( gate ) ( gate )", {T::LParen, T::RParen}},
      {"( if ( gate ) ( gate ) ( gate )", {T::RParen}},
      {"( while ( gate ) ( gate )", {T::LParen, T::RParen}},
      {"( reactive_seq", {T::LParen, T::RParen}},
      {"( reactive_fallback ( gate )", {T::LParen, T::RParen}},
      {"( parallel", {T::Integer}},
      {"( parallel -1", {T::Integer}},
      {"( parallel -1 1", {T::LParen, T::RParen}},
      {"( timeout", {T::LParen}},
      {"( timeout (", {T::Placeholder, T::Integer, T::Decimal, T::String}},
      {"( timeout ( 5", {T::RParen, T::Identifier}},
      {"( timeout ( 5 s", {T::RParen}},
      {"( timeout ( s0 )", {T::LParen}},
      {"( timeout ( s0 ) ( gate )", {T::RParen}},
      {"( delay ( 1.5 min ) ( gate )", {T::RParen}},
      {"( sleep ( 5 s )", {T::RParen}},
      {"( sleep ( 5 s ) )", {T::LParen, T::EndOfInput}},
      {"( invert", {T::LParen}},
      {"( force_success ( gate )", {T::RParen}},
      {"( seq ( once ( gate ) )", {T::LParen, T::RParen}},
      {"( seq ( until_failure (", kNodeHeads},
      {"( force_failure ( invert ( gate )", {T::RParen}},
  };
  for (const auto& c : cases) {
    const PrefixAnalysis analysis = analyze(c.prefix);
    EXPECT_TRUE(analysis.viable) << c.prefix;
    EXPECT_EQ(analysis.expected, c.expected) << "prefix: \"" << c.prefix << "\"";
  }
}

TEST(Prefix, ErrorsInsideThePrefixAreNotViable) {
  for (const char* prefix : {")", "( )", "( seq ( x lambda", "( seq (s0", "( seq # )", "( repeat 2.5",
                             "( seq ( subtree", "( gate ) )", "( repeat 99999999999999999999 ( gate ) )",
                             "( repeat 999999999999999999999 ( gate )", "( retry 99999999999999999999",
                             "( move ( x lambda ( $99999999999", "( parallel 99999999999999999999",
                             "( parallel 1 99999999999999999999", "( if ( gate ) )", "( invert ( gate ) ( gate )",
                             "( sleep 5", "( sleep ( 5 ) ( gate )", "( timeout ( 5 ) )", "( seq ( if ) )"}) {
    const PrefixAnalysis analysis = analyze(prefix);
    EXPECT_FALSE(analysis.viable) << prefix;
    EXPECT_TRUE(analysis.expected.empty()) << prefix;
    LfPrefixState state;
    for (const std::string& token : test::split_whitespace(prefix)) state.push(token);
    EXPECT_FALSE(state.viable()) << prefix;
  }
}

TEST(Prefix, DeepNestingIsNotViable) {
  std::string prefix;
  for (int i = 0; i < 201; ++i) prefix += "( seq ";
  EXPECT_FALSE(analyze(prefix).viable);
  prefix.clear();
  for (int i = 0; i < 200; ++i) prefix += "( seq ";
  EXPECT_TRUE(analyze(prefix).viable);
}

// The incremental state must answer as the Bison-driven analysis does after
// every token: same viability, same expected set.
void expect_incremental_agrees(const std::vector<std::string>& tokens, const std::string& what) {
  LfPrefixState state;
  for (std::size_t n = 0;; ++n) {
    const PrefixAnalysis full = analyze_lf_prefix(std::span(tokens).first(n));
    const PrefixAnalysis incremental = state.analysis();
    ASSERT_EQ(incremental.viable, full.viable) << what << ", after " << n << " tokens";
    ASSERT_EQ(incremental.expected, full.expected) << what << ", after " << n << " tokens";
    for (int t = 0; t <= static_cast<int>(T::Invalid); ++t) {
      const bool listed = std::find(full.expected.begin(), full.expected.end(), static_cast<T>(t)) != full.expected.end();
      ASSERT_EQ(state.expects(static_cast<T>(t)), listed) << what << ", after " << n << " tokens, terminal " << t;
    }
    if (n == tokens.size()) break;
    state.push(tokens[n]);
  }
}

TEST(IncrementalPrefix, AgreesWithFullAnalysisOnEveryPrefixOfEverySeedLf) {
  std::size_t lines = 0;
  for (const char* name : {"train_data.txt", "test_data.txt"}) {
    const std::string path = std::string(NLBTC_SOURCE_DIR) + "/data/seed/" + name;
    std::istringstream in(test::read_file(path));
    std::size_t number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      // Utterance and LF both: the utterance words are ungrammatical prefixes.
      const std::size_t tab = line.find('\t');
      expect_incremental_agrees(test::split_whitespace(tab == std::string::npos ? line : line.substr(tab + 1)),
                                path + ":" + std::to_string(number));
      expect_incremental_agrees(test::split_whitespace(line), path + ":" + std::to_string(number) + " (whole line)");
      ++lines;
    }
  }
  EXPECT_EQ(lines, 1250u);  // the seed files are in the repository: missing input fails
}

TEST(IncrementalPrefix, AgreesWithFullAnalysisOnRandomTokenStrings) {
  // Grammatical pieces, near misses and every range edge the analysis checks.
  const std::vector<std::string> pool{
      "(", "(", "(", ")", ")", ")", "seq", "fallback", "repeat", "retry", "subtree", "run", "lambda",
      "move", "x", "gate", "r0", "$0", "$1", "$01", "$99999999999", "s0", "s1", "s01", "s99999999999",
      "3", "-2", "+4", "0", "99999999999999999999", "1.5", ".5", "2.", "\"red buoy\"", "\"bad", "(s0", "s0)",
      "#", "$x", "seqq", "SEQ"};
  std::mt19937 random(20261216);
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  std::uniform_int_distribution<int> length(0, 40);
  for (int i = 0; i < 3000; ++i) {
    std::vector<std::string> tokens;
    for (int n = length(random); n > 0; --n) tokens.push_back(pool[pick(random)]);
    expect_incremental_agrees(tokens, "random string " + std::to_string(i));
  }
}

TEST(IncrementalPrefix, AgreesWithFullAnalysisOnGrammaticalRandomPrefixes) {
  // Random walks that only take tokens the full analysis expects, so the
  // comparison reaches deep into long grammatical prefixes.
  // Out-of-range spellings of a class end a walk the way they end a decode.
  const std::vector<std::pair<T, std::string>> samples{
      {T::LParen, "("}, {T::LParen, "("}, {T::RParen, ")"}, {T::Seq, "seq"}, {T::Fallback, "fallback"},
      {T::Repeat, "repeat"}, {T::Retry, "retry"}, {T::SubTree, "subtree"}, {T::Run, "run"}, {T::Lambda, "lambda"},
      {T::Identifier, "move"}, {T::LambdaVar, "$2"}, {T::LambdaVar, "$99999999999"}, {T::Placeholder, "s1"},
      {T::Placeholder, "s99999999999"}, {T::Integer, "3"}, {T::Integer, "99999999999999999999"},
      {T::Decimal, "0.5"}, {T::String, "\"at depth\""}};
  std::mt19937 random(7);
  for (int i = 0; i < 300; ++i) {
    std::vector<std::string> tokens;
    for (int n = 0; n < 80; ++n) {
      const PrefixAnalysis full = analyze_lf_prefix(tokens);
      std::vector<std::string> choices;
      for (const auto& [terminal, spelling] : samples) {
        if (std::find(full.expected.begin(), full.expected.end(), terminal) != full.expected.end()) choices.push_back(spelling);
      }
      if (choices.empty()) break;
      tokens.push_back(choices[std::uniform_int_distribution<std::size_t>(0, choices.size() - 1)(random)]);
    }
    expect_incremental_agrees(tokens, "walk " + std::to_string(i));
  }
}

TEST(IncrementalPrefix, DeepNestingIsNotViable) {
  LfPrefixState state;
  for (int i = 0; i < 200; ++i) {
    state.push("(");
    state.push("seq");
  }
  EXPECT_TRUE(state.viable());
  LfPrefixState branch = state;  // copying branches: the copy goes on alone
  branch.push("(");
  EXPECT_FALSE(branch.viable());
  EXPECT_TRUE(branch.analysis().expected.empty());
  EXPECT_TRUE(state.viable());
  EXPECT_EQ(state.analysis().expected, (std::vector<T>{T::LParen, T::RParen}));
}

}  // namespace
}  // namespace nlbtc
