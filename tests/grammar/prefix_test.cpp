#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "nlbtc/parser.hpp"
#include "test_support.hpp"

namespace nlbtc {
namespace {

using T = Terminal;

PrefixAnalysis analyze(const std::string& prefix) { return analyze_lf_prefix(test::split_whitespace(prefix)); }

const std::vector<T> kNodeHeads{T::Seq, T::Fallback, T::Repeat, T::Retry, T::Run, T::Identifier};

TEST(Prefix, ExpectedSetsAreExact) {
  const struct {
    const char* prefix;
    std::vector<T> expected;
  } cases[] = {
      {"", {T::LParen}},
      {"(", {T::Seq, T::Fallback, T::Repeat, T::Retry, T::SubTree, T::Run, T::Identifier}},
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
      {"( subtree a ( run b ) ) (", {T::Seq, T::Fallback, T::Repeat, T::Retry, T::SubTree, T::Run, T::Identifier}},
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
                             "( move ( x lambda ( $99999999999"}) {
    const PrefixAnalysis analysis = analyze(prefix);
    EXPECT_FALSE(analysis.viable) << prefix;
    EXPECT_TRUE(analysis.expected.empty()) << prefix;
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

}  // namespace
}  // namespace nlbtc
