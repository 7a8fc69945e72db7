// Internal to nlbtc_grammar: the Flex scanner as a TokenSource. The scanner
// rules (grammar/lf.l) call back into this class for positions, values and
// lexical errors, so no scanner state is global.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "driver.hpp"

namespace nlbtc::lf {

class FlexTokenSource final : public TokenSource {
 public:
  FlexTokenSource(std::string_view text, SourcePosition start, Driver& driver);
  ~FlexTokenSource() override;
  FlexTokenSource(const FlexTokenSource&) = delete;
  FlexTokenSource& operator=(const FlexTokenSource&) = delete;

  Parser::symbol_type next() override;
  std::string_view lexeme() const override { return text_.substr(token_offset_, token_length_); }

  // Called by the scanner rules.
  // Moves past a token on the current line (only the newline rule spans lines).
  void advance(std::size_t length);
  void newline();
  Parser::symbol_type token(Parser::symbol_type (*make)(SourceRange));
  Parser::symbol_type identifier();
  Parser::symbol_type placeholder();
  Parser::symbol_type lambda_var();
  Parser::symbol_type integer();
  Parser::symbol_type decimal();
  Parser::symbol_type string_literal();
  Parser::symbol_type unterminated_string();
  Parser::symbol_type malformed(std::string_view what);
  Parser::symbol_type end_of_input();
  void stray();

 private:
  Parser::symbol_type note_token_end(Parser::symbol_type symbol);
  // The index of s<k> or $k; reports an out-of-range index.
  int index_value(std::optional<int> index, std::string_view what);

  std::string_view text_;
  Driver& driver_;
  void* scanner_ = nullptr;
  SourcePosition position_;
  SourceRange range_;               // of the current token
  SourcePosition last_token_end_;  // where "end of input" is reported
  std::size_t offset_ = 0;
  std::size_t token_offset_ = 0;
  std::size_t token_length_ = 0;
};

}  // namespace nlbtc::lf

// The scanner function generated from grammar/lf.l.
#define YY_DECL nlbtc::lf::Parser::symbol_type nlbtc_lf_lex(yyscan_t yyscanner)
