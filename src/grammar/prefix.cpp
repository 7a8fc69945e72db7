// The decoder's grammar constraint: which terminals may follow a prefix,
// read from the Bison automaton by feeding it an end-of-prefix sentinel and
// capturing the LAC-checked expected set of the resulting syntax error.
#include <optional>

#include "driver.hpp"
#include "token_tables.hpp"

namespace nlbtc::lf {
namespace {

class TokenListSource final : public TokenSource {
 public:
  TokenListSource(std::span<const std::string> tokens, Driver& driver) : tokens_(tokens), driver_(driver) {}

  Parser::symbol_type next() override {
    // Ranges only tell tokens apart: token i sits at column i + 1.
    const int column = static_cast<int>(next_) + 1;
    const SourceRange range{{1, column}, {1, column + 1}};
    if (next_ == tokens_.size()) {
      ++next_;
      return Parser::make_YYUNDEF(range);
    }
    if (next_ > tokens_.size()) return Parser::make_END(range);
    const std::string& token = tokens_[next_++];
    const Terminal terminal = classify_lf_token(token);
    // A repeat/retry/parallel count is range-checked only when its rule is
    // reduced, after the next token: check it here so the prefix is
    // non-viable as soon as parse_lf would reject the form.
    const int counts_left = counts_left_;
    counts_left_ = counts_after(terminal);
    if (terminal == Terminal::Integer && counts_left > 0) {
      driver_.count(token, range);
      counts_left_ = counts_left - 1;
    }
    switch (terminal) {
      case Terminal::Identifier: return Parser::make_IDENTIFIER(token, range);
      case Terminal::LambdaVar: return Parser::make_LAMBDA_VAR(index(parse_lambda_var(token), range), range);
      case Terminal::Placeholder: return Parser::make_PLACEHOLDER(index(parse_placeholder(token), range), range);
      case Terminal::Integer: return Parser::make_INTEGER(token, range);
      case Terminal::Decimal: return Parser::make_DECIMAL(token, range);
      // The value is never used: prefix analysis builds no program.
      case Terminal::String: return Parser::make_STRING(std::string(), range);
      case Terminal::EndOfInput:
      case Terminal::Invalid: break;
      default:  // "(", ")" and keywords
        return TokenTables::make(terminal, range);
    }
    driver_.error(range, "invalid token");
    return Parser::make_YYerror(range);
  }

  std::string_view lexeme() const override {
    return next_ > 0 && next_ <= tokens_.size() ? std::string_view(tokens_[next_ - 1]) : std::string_view();
  }

 private:
  int index(std::optional<int> k, const SourceRange& range) {
    if (!k) driver_.error(range, "index out of range");
    return k.value_or(0);
  }

  std::span<const std::string> tokens_;
  Driver& driver_;
  std::size_t next_ = 0;
  int counts_left_ = 0;  // count arguments still to come (after "repeat", "parallel", ...)
};

}  // namespace
}  // namespace nlbtc::lf

namespace nlbtc {

PrefixAnalysis analyze_lf_prefix(std::span<const std::string> tokens) {
  lf::Driver driver(nullptr, nullptr);
  lf::TokenListSource source(tokens, driver);
  driver.set_tokens(source);
  driver.expect_sentinel();
  lf::Parser parser(driver);
  parser.parse();

  PrefixAnalysis analysis;
  if (driver.reached_sentinel()) {
    analysis.viable = true;
    analysis.expected = driver.expected_after_prefix();
  }
  return analysis;
}

}  // namespace nlbtc
