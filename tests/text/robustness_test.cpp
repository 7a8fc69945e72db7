// Bad input: unterminated quotes, invalid UTF-8, control bytes, garbage, huge
// lines. Exact errors where there is one, and invariants that hold for any
// input (placeholders numbered in order, ranges inside the text, in order).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "nlbtc/text.hpp"

namespace nlbtc::text {
namespace {

// Concatenation by append: GCC 12 -O3 warns falsely (-Wrestrict) on "literal" + std::string&&.
std::string cat(std::string a, const std::string& b) { return a.append(b); }

std::vector<std::string> messages(const AnonymizeResult& result) {
  std::vector<std::string> out;
  for (const TextError& error : result.errors) out.push_back(cat(cat(std::to_string(error.offset), ": "), error.message));
  return out;
}

// What must hold whatever the input: the k-th placeholder token is s<k>, one
// per value, and value ranges lie inside the text, non-empty, in order.
void expect_consistent(const std::string& text, const AnonymizeResult& result) {
  const Utterance& utterance = result.utterance;
  std::size_t placeholders = 0;
  for (const std::string& token : utterance.tokens) {
    ASSERT_FALSE(token.empty());
    if (token.size() >= 2 && token[0] == 's' && token.find_first_not_of("0123456789", 1) == std::string::npos) {
      ASSERT_EQ(token, cat("s", std::to_string(placeholders)));
      ++placeholders;
    }
  }
  ASSERT_EQ(placeholders, utterance.values.size());
  std::size_t previous_end = 0;
  for (const ExtractedValue& value : utterance.values) {
    ASSERT_LT(value.source.begin, value.source.end);
    ASSERT_LE(value.source.end, text.size());
    ASSERT_GE(value.source.begin, previous_end);
    previous_end = value.source.end;
  }
  for (const TextError& error : result.errors) ASSERT_LE(error.offset, text.size());
}

TEST(Robustness, UnterminatedDoubleQuote) {
  const std::string text = "move 2 then say \"gate passed";
  const AnonymizeResult result = anonymize(text);
  EXPECT_EQ(messages(result), std::vector<std::string>{"16: unterminated quoted string starting at column 17"});
  EXPECT_EQ(result.utterance.joined(), "move s0 in the x direction then say s1");  // best effort: the rest is the string
  ASSERT_EQ(result.utterance.values.size(), 2u);
  EXPECT_EQ(result.utterance.values[1].value, BoundValue(ast::String{"gate passed"}));
  expect_consistent(text, result);
}

TEST(Robustness, UnterminatedSingleQuote) {
  const AnonymizeResult result = anonymize("say 'hello then flatten 2");
  EXPECT_EQ(messages(result), std::vector<std::string>{"4: unterminated quoted string starting at column 5"});
}

TEST(Robustness, TwoErrorsAreBothReported) {
  const std::string text = "say caf\xC3 ok then say \"open";
  const AnonymizeResult result = anonymize(text);
  EXPECT_EQ(messages(result), (std::vector<std::string>{"7: invalid UTF-8 (1 byte) at column 8",
                                                        "21: unterminated quoted string starting at column 22"}));
  expect_consistent(text, result);
}

TEST(Robustness, InvalidUtf8NeverEntersAValue) {
  const std::string text = "say caf\xC3 ok";
  const AnonymizeResult result = anonymize(text);
  EXPECT_EQ(result.utterance.joined(), "say s0");
  ASSERT_EQ(result.utterance.values.size(), 1u);
  EXPECT_EQ(result.utterance.values[0].value, BoundValue(ast::String{"caf ok"}));
}

TEST(Robustness, InvalidUtf8Forms) {
  // overlong '/', a lone surrogate, above U+10FFFF, a stray continuation byte, a truncated sequence
  for (const std::string bad : {"\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\x80", "\xE2\x82"}) {
    const std::string text = cat("flatten 2 ", bad);
    const AnonymizeResult result = anonymize(text);
    ASSERT_EQ(result.errors.size(), 1u) << text;
    EXPECT_EQ(result.errors[0].offset, 10u);
    EXPECT_EQ(result.errors[0].message,
              cat(cat(cat("invalid UTF-8 (", std::to_string(bad.size())), bad.size() == 1 ? " byte" : " bytes"), ") at column 11"));
    EXPECT_EQ(result.utterance.joined(), "flatten s0");
  }
}

TEST(Robustness, TypedPlaceholderLookalikeIsAValue) {
  const AnonymizeResult result = anonymize("move S4 then flatten 2");
  EXPECT_EQ(result.utterance.joined(), "move s0 then flatten s1");
  EXPECT_EQ(result.utterance.bound_values(), (std::vector<BoundValue>{ast::String{"S4"}, ast::Number{2, "2"}}));
}

TEST(Robustness, ValidUtf8IsKept) {
  const AnonymizeResult result = anonymize("say caf\xC3\xA9 ol\xC3\xA9 then find the \xE2\x9C\x93 mark");
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.utterance.joined(), "say s0 then find the s1");
  EXPECT_EQ(result.utterance.bound_values(),
            (std::vector<BoundValue>{ast::String{"caf\xC3\xA9 ol\xC3\xA9"}, ast::String{"\xE2\x9C\x93 mark"}}));
}

TEST(Robustness, ControlCharacters) {
  constexpr char bytes[] = "move 2\x01 feet in the x direction then say a\0b";
  const std::string text(bytes, sizeof bytes - 1);
  const AnonymizeResult result = anonymize(text);
  EXPECT_EQ(messages(result), (std::vector<std::string>{"6: control character 0x01 at column 7",
                                                        "42: control character 0x00 at column 43"}));
  EXPECT_EQ(result.utterance.joined(), "move s0 feet in the x direction then say s1");
  EXPECT_EQ(result.utterance.values[1].value, BoundValue(ast::String{"a b"}));
}

TEST(Robustness, ErrorsBecomeDiagnosticsOnTheirLine) {
  const AnonymizeResult result = anonymize("say \"open");
  DiagnosticList diagnostics;
  report(result.errors, 7, diagnostics, 2);
  ASSERT_EQ(diagnostics.all().size(), 1u);
  const Diagnostic& diagnostic = diagnostics.all()[0];
  EXPECT_EQ(diagnostic.severity, Severity::Error);
  EXPECT_EQ(diagnostic.range.begin, (SourcePosition{7, 7}));
  EXPECT_EQ(diagnostic.message, "unterminated quoted string starting at column 5");
}

std::string garbage(std::size_t size, std::uint32_t seed) {
  std::string out(size, '\0');
  for (char& c : out) {
    seed = seed * 1664525u + 1013904223u;
    c = static_cast<char>(seed >> 24);
  }
  return out;
}

TEST(Robustness, BinaryGarbageGivesBoundedErrors) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const std::string text = garbage(64 * 1024, seed);
    const AnonymizeResult result = anonymize(text);
    EXPECT_FALSE(result.ok());
    EXPECT_LE(result.errors.size(), 21u);  // 20 and "too many errors"
    EXPECT_EQ(result.errors.back().message, "too many errors in this line; the rest are not reported");
    expect_consistent(text, result);
  }
}

// Text made of the words the extractor reacts to, in random order: no input
// shape breaks the invariants, and the output is deterministic.
TEST(Robustness, RandomCommandSoup) {
  const std::vector<std::string> pieces = {
      "say ",  "find ", "the ",  "a ",    "then ",   "and ",  "or ",    "else ",  "otherwise ", "if that fails ",
      "2 ",    "-3 ",   ".5 ",   "+4",    "twenty ", "five ", "hundred ", "half ", "point ",    "minus ",
      "'",     "\"",    "don't ", ", ",   ". ",      ": ",    "times ", "twice ", "up to ",     "please ",
      "could you ", "object ", "in the pool ", "up ", "clean ", "this thing ", "x", "\xC3\xA9", "\xFF", "\t",
      "patrol", "s0 ",  "3ft ",  "30\xC2\xB0 ", "to the ", "tell me ", "go grab ", "move ", "feet ", "yaw "};
  std::uint32_t seed = 12345;
  for (int round = 0; round < 3000; ++round) {
    std::string text;
    seed = seed * 1664525u + 1013904223u;
    const int length = static_cast<int>(seed >> 27);
    for (int n = 0; n < length; ++n) {
      seed = seed * 1664525u + 1013904223u;
      text += pieces[(seed >> 8) % pieces.size()];
    }
    SCOPED_TRACE(text);
    const AnonymizeResult first = anonymize(text);
    expect_consistent(text, first);
    const AnonymizeResult second = anonymize(text);
    EXPECT_EQ(first.utterance.tokens, second.utterance.tokens);
    EXPECT_EQ(first.utterance.bound_values(), second.utterance.bound_values());
    if (::testing::Test::HasFatalFailure()) return;
  }
}

std::string repeat(const std::string& piece, std::size_t bytes) {
  std::string out;
  out.reserve(bytes + piece.size());
  while (out.size() < bytes) out += piece;
  return out;
}

constexpr std::size_t megabyte = 1 << 20;

TEST(Robustness, MegabyteOfCommands) {
  const std::string piece = "move 2 feet in the x direction then say hello then ";
  const std::string text = repeat(piece, megabyte);
  const AnonymizeResult result = anonymize(text);
  EXPECT_TRUE(result.ok());
  const std::size_t pieces = text.size() / piece.size();
  ASSERT_EQ(result.utterance.values.size(), 2 * pieces);
  EXPECT_EQ(result.utterance.tokens.size(), pieces * 11);
  EXPECT_EQ(result.utterance.values.back().value, BoundValue(ast::String{"hello"}));
  expect_consistent(text, result);
}

TEST(Robustness, MegabyteOneValue) {
  const std::string text = cat("say ", repeat("word ", megabyte));
  const AnonymizeResult result = anonymize(text);
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.utterance.joined(), "say s0");
  ASSERT_EQ(result.utterance.values.size(), 1u);
  EXPECT_EQ(std::get<ast::String>(result.utterance.values[0].value).text.size(), text.size() - 4 - 1);
}

TEST(Robustness, MegabyteOfPoliteWordsAndQuotes) {
  EXPECT_EQ(anonymize(repeat("please ", megabyte)).utterance.joined(), "");
  EXPECT_EQ(anonymize(cat("say hello ", repeat("please ", megabyte))).utterance.joined(), "say s0");
  const AnonymizeResult quotes = anonymize(repeat("\"\"", megabyte));
  EXPECT_TRUE(quotes.ok());
  EXPECT_EQ(quotes.utterance.values.size(), megabyte / 2);
  const AnonymizeResult open = anonymize(cat("say '", repeat("x", megabyte)));
  EXPECT_EQ(messages(open), std::vector<std::string>{"4: unterminated quoted string starting at column 5"});
}

TEST(Robustness, MegabyteNumber) {
  const AnonymizeResult result = anonymize(cat("flatten ", repeat("9", megabyte)));
  EXPECT_EQ(messages(result), std::vector<std::string>{"8: number out of range at column 9"});
  EXPECT_EQ(result.utterance.joined(), "flatten s0");
}

}  // namespace
}  // namespace nlbtc::text
