// The one home of the LF's token spellings (include/nlbtc/lf_tokens.hpp).
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/parser.hpp"

namespace nlbtc::lf {
namespace {

TEST(LfTokens, IndexedSpellingsReadAsTheScannerReadsThem) {
  EXPECT_EQ(parse_placeholder("s0"), 0);
  EXPECT_EQ(parse_placeholder("s01"), 1);  // leading zeros: the grammar accepts them, so everyone does
  EXPECT_EQ(parse_placeholder("s12"), 12);
  EXPECT_EQ(parse_lambda_var("$3"), 3);
  EXPECT_EQ(parse_routine("r2"), 2);
  for (const char* not_placeholder : {"s", "s-1", "s+1", "s1x", "S1", "$1", "r1", "s99999999999", ""}) {
    EXPECT_EQ(parse_placeholder(not_placeholder), std::nullopt) << not_placeholder;
  }
  EXPECT_EQ(parse_lambda_var("$"), std::nullopt);
  EXPECT_EQ(parse_lambda_var("$99999999999"), std::nullopt);
  EXPECT_EQ(parse_routine("run"), std::nullopt);
}

TEST(LfTokens, PrintedSpellingsReadBack) {
  EXPECT_EQ(placeholder_token(4), "s4");
  EXPECT_EQ(lambda_var_token(0), "$0");
  EXPECT_EQ(routine_token(11), "r11");
  for (int k : {0, 7, 123}) {
    EXPECT_EQ(parse_placeholder(placeholder_token(k)), k);
    EXPECT_EQ(parse_lambda_var(lambda_var_token(k)), k);
    EXPECT_EQ(parse_routine(routine_token(k)), k);
    EXPECT_EQ(classify_lf_token(placeholder_token(k)), Terminal::Placeholder);
    EXPECT_EQ(classify_lf_token(lambda_var_token(k)), Terminal::LambdaVar);
    EXPECT_EQ(classify_lf_token(routine_token(k)), Terminal::Identifier);  // a routine name to the grammar
  }
}

TEST(LfTokens, KeywordTableIsTheGrammarsKeywords) {
  for (const Keyword& k : kKeywords) {
    EXPECT_EQ(classify_lf_token(k.spelling), k.terminal) << k.spelling;
    EXPECT_EQ(keyword(k.spelling), k.terminal);
    EXPECT_EQ(spelling(k.terminal), k.spelling);
  }
  EXPECT_EQ(kKeywords.size(), 7u);
  EXPECT_EQ(keyword("sequence"), std::nullopt);
  EXPECT_EQ(keyword("move"), std::nullopt);
  EXPECT_EQ(spelling(Terminal::LParen), "(");
  EXPECT_EQ(spelling(Terminal::Identifier), "");
}

TEST(LfTokens, CountsReadAsTheGrammarRangeChecksThem) {
  EXPECT_EQ(parse_count("3"), 3);
  EXPECT_EQ(parse_count("+3"), 3);
  EXPECT_EQ(parse_count("-2"), -2);
  EXPECT_EQ(parse_count("99999999999999999999"), std::nullopt);
  EXPECT_EQ(parse_count("2.5"), std::nullopt);
  EXPECT_EQ(parse_count(""), std::nullopt);
}

TEST(LfTokens, SplitOnAnyWhitespaceAndJoinWithSingleSpaces) {
  const std::vector<std::string> tokens = split_lf_tokens("  ( seq\t( gate )\r\n)\f\v");
  EXPECT_EQ(tokens, (std::vector<std::string>{"(", "seq", "(", "gate", ")", ")"}));
  EXPECT_EQ(join_lf_tokens(tokens), "( seq ( gate ) )");
  EXPECT_TRUE(split_lf_tokens(" \t ").empty());
  EXPECT_EQ(join_lf_tokens({}), "");
}

}  // namespace
}  // namespace nlbtc::lf
