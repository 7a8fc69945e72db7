#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nlbtc/parser.hpp"

namespace nlbtc {
namespace {

struct Lexed {
  std::vector<LfToken> tokens;
  std::string diagnostics;
};

Lexed lex(const std::string& text, ParseOptions options = {}) {
  const SourceFile source("t.lf", text);
  DiagnosticList diagnostics;
  Lexed result{lex_lf(source, diagnostics, options), {}};
  result.diagnostics = render_all(diagnostics, source);
  return result;
}

std::vector<Terminal> terminals(const std::vector<LfToken>& tokens) {
  std::vector<Terminal> out;
  for (const LfToken& token : tokens) out.push_back(token.terminal);
  return out;
}

TEST(Lexer, ClassifiesEveryTokenKind) {
  const Lexed lexed = lex("( ) seq fallback repeat retry subtree run lambda move_2 $3 s12 -4 +2.5 .5 \"a b\"");
  using T = Terminal;
  EXPECT_EQ(terminals(lexed.tokens),
            (std::vector<T>{T::LParen, T::RParen, T::Seq, T::Fallback, T::Repeat, T::Retry, T::SubTree, T::Run,
                            T::Lambda, T::Identifier, T::LambdaVar, T::Placeholder, T::Integer, T::Decimal,
                            T::Decimal, T::String, T::EndOfInput}));
  EXPECT_EQ(lexed.diagnostics, "");
}

TEST(Lexer, SplitsOnParenthesesWithoutSpaces) {
  const Lexed lexed = lex("(s0)($1)");
  using T = Terminal;
  EXPECT_EQ(terminals(lexed.tokens),
            (std::vector<T>{T::LParen, T::Placeholder, T::RParen, T::LParen, T::LambdaVar, T::RParen, T::EndOfInput}));
}

TEST(Lexer, KeywordPrefixesAndPlaceholderLookalikesAreIdentifiers) {
  const Lexed lexed = lex("seqs runner s sx s1x lambda_");
  for (std::size_t i = 0; i + 1 < lexed.tokens.size(); ++i) {
    EXPECT_EQ(lexed.tokens[i].terminal, Terminal::Identifier) << lexed.tokens[i].spelling;
  }
}

TEST(Lexer, RangesAreOneBasedEndExclusiveAcrossLinesAndComments) {
  const Lexed lexed = lex("( seq ; comment ( here\n  ( gate ) )");
  ASSERT_EQ(lexed.tokens.size(), 7u);
  EXPECT_EQ(lexed.tokens[1].spelling, "seq");
  EXPECT_EQ(lexed.tokens[1].range, (SourceRange{{1, 3}, {1, 6}}));
  EXPECT_EQ(lexed.tokens[3].spelling, "gate");
  EXPECT_EQ(lexed.tokens[3].range, (SourceRange{{2, 5}, {2, 9}}));
  // End of input is reported just after the last token.
  EXPECT_EQ(lexed.tokens[6].terminal, Terminal::EndOfInput);
  EXPECT_EQ(lexed.tokens[6].range, (SourceRange{{2, 13}, {2, 13}}));
}

TEST(Lexer, HonoursStartPosition) {
  const Lexed lexed = lex("( gate )\n( goal )", ParseOptions{SourcePosition{7, 40}});
  EXPECT_EQ(lexed.tokens[1].range, (SourceRange{{7, 42}, {7, 46}}));
  // A new line inside the text starts at column 1 again.
  EXPECT_EQ(lexed.tokens[4].range, (SourceRange{{8, 3}, {8, 7}}));
}

TEST(Lexer, StringEscapes) {
  const SourceFile source("t.lf", R"("say \"hi\" \\ ok")");
  DiagnosticList diagnostics;
  const auto tokens = lex_lf(source, diagnostics);
  ASSERT_EQ(tokens[0].terminal, Terminal::String);
  EXPECT_EQ(tokens[0].spelling, R"("say \"hi\" \\ ok")");
  EXPECT_FALSE(diagnostics.has_errors());
}

TEST(Lexer, LexicalErrorsQuoteTheCharacterAndItsColumn) {
  const Lexed lexed = lex("( a # { \"x\\n\" 2. 5abc $x \x01 )");
  EXPECT_EQ(lexed.diagnostics,
            "t.lf:1:5: error: stray '#' in input\n"
            "( a # { \"x\\n\" 2. 5abc $x \\x01 )\n"
            "    ^\n"
            "t.lf:1:7: error: stray '{' in input\n"
            "( a # { \"x\\n\" 2. 5abc $x \\x01 )\n"
            "      ^\n"
            "t.lf:1:11: error: unknown escape sequence '\\n' in string (only \\\" and \\\\ are allowed)\n"
            "( a # { \"x\\n\" 2. 5abc $x \\x01 )\n"
            "          ^~\n"
            "t.lf:1:15: error: malformed number \"2.\"\n"
            "( a # { \"x\\n\" 2. 5abc $x \\x01 )\n"
            "              ^~\n"
            "t.lf:1:18: error: malformed number \"5abc\"\n"
            "( a # { \"x\\n\" 2. 5abc $x \\x01 )\n"
            "                 ^~~~\n"
            "t.lf:1:23: error: malformed lambda variable (expected '$' and digits) \"$x\"\n"
            "( a # { \"x\\n\" 2. 5abc $x \\x01 )\n"
            "                      ^~\n"
            "t.lf:1:26: error: stray '\\x01' in input\n"
            "( a # { \"x\\n\" 2. 5abc $x \\x01 )\n"
            "                         ^~~~\n");
}

TEST(Lexer, UnterminatedStringStopsAtEndOfLine) {
  const Lexed lexed = lex("( say \"open\n( gate )");
  EXPECT_EQ(lexed.diagnostics,
            "t.lf:1:7: error: unterminated string (missing '\"' before the end of the line)\n"
            "( say \"open\n"
            "      ^\n");
  using T = Terminal;
  EXPECT_EQ(terminals(lexed.tokens),
            (std::vector<T>{T::LParen, T::Identifier, T::Invalid, T::LParen, T::Identifier, T::RParen,
                            T::EndOfInput}));
}

// classify_lf_token is a second implementation of the scanner rules, for
// single whitespace tokens: both must agree on every token.
TEST(Lexer, ClassifyAgreesWithScanner) {
  const std::vector<std::string> samples{
      "(", ")", "seq", "fallback", "repeat", "retry", "subtree", "run", "lambda", "move", "_x9", "S0", "s",
      "s0", "s42", "s0x", "$0", "$17", "$", "$x", "0", "-3", "+2", "2.5", "-0.75", ".5", "+.5", "2.", "1.2.3",
      "5abc", "-", "+", ".", "\"\"", "\"a b\"", "\"q\\\"\"", "\"bad\\n\"", "\"open", "#", "{", "seq(", "(s0",
      "s0)", "é", ";c"};
  for (const std::string& token : samples) {
    const SourceFile source("t.lf", token);
    DiagnosticList diagnostics;
    const auto tokens = lex_lf(source, diagnostics);
    const Terminal scanned = tokens.size() == 2 && !diagnostics.has_errors() ? tokens[0].terminal : Terminal::Invalid;
    EXPECT_EQ(classify_lf_token(token), scanned) << "token: " << token;
  }
}

}  // namespace
}  // namespace nlbtc
