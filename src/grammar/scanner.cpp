#include "scanner.hpp"
#include "token_tables.hpp"

#include <charconv>
#include <cstdio>

#include "lf_scanner.hpp"

YY_DECL;

namespace nlbtc::lf {

FlexTokenSource::FlexTokenSource(std::string_view text, SourcePosition start, Driver& driver)
    : text_(text), driver_(driver), position_(start), range_{start, start}, last_token_end_(start) {
  nlbtc_lf_lex_init_extra(this, &scanner_);
  nlbtc_lf__scan_bytes(text.data(), static_cast<int>(text.size()), scanner_);
}

FlexTokenSource::~FlexTokenSource() { nlbtc_lf_lex_destroy(scanner_); }

Parser::symbol_type FlexTokenSource::next() { return nlbtc_lf_lex(scanner_); }

void FlexTokenSource::advance(std::size_t length) {
  range_.begin = position_;
  position_.column += static_cast<int>(length);
  range_.end = position_;
  token_offset_ = offset_;
  token_length_ = length;
  offset_ += length;
}

void FlexTokenSource::newline() {
  ++position_.line;
  position_.column = 1;
}

Parser::symbol_type FlexTokenSource::note_token_end(Parser::symbol_type symbol) {
  last_token_end_ = range_.end;
  return symbol;
}

Parser::symbol_type FlexTokenSource::token(Parser::symbol_type (*make)(SourceRange)) {
  return note_token_end(make(range_));
}

Parser::symbol_type FlexTokenSource::identifier() {
  if (const auto terminal = keyword(lexeme())) return note_token_end(TokenTables::make(*terminal, range_));
  return note_token_end(Parser::make_IDENTIFIER(std::string(lexeme()), range_));
}

int FlexTokenSource::index_value(std::optional<int> index, std::string_view what) {
  if (!index) {
    driver_.error(range_, std::string(what) + " " + quoted(lexeme()) + " is out of range");
    return 0;
  }
  return *index;
}

Parser::symbol_type FlexTokenSource::placeholder() {
  return note_token_end(Parser::make_PLACEHOLDER(index_value(parse_placeholder(lexeme()), "placeholder"), range_));
}

Parser::symbol_type FlexTokenSource::lambda_var() {
  return note_token_end(Parser::make_LAMBDA_VAR(index_value(parse_lambda_var(lexeme()), "lambda variable"), range_));
}

Parser::symbol_type FlexTokenSource::integer() {
  return note_token_end(Parser::make_INTEGER(std::string(lexeme()), range_));
}

Parser::symbol_type FlexTokenSource::decimal() {
  return note_token_end(Parser::make_DECIMAL(std::string(lexeme()), range_));
}

Parser::symbol_type FlexTokenSource::string_literal() {
  const std::string_view spelling = lexeme();
  std::string text;
  text.reserve(spelling.size());
  for (std::size_t i = 1; i + 1 < spelling.size(); ++i) {
    if (spelling[i] != '\\') {
      text += spelling[i];
      continue;
    }
    const char escaped = spelling[++i];
    if (escaped == '"' || escaped == '\\') {
      text += escaped;
      continue;
    }
    // Strings never span lines, so the escape's column is the string's plus its offset.
    SourcePosition at = range_.begin;
    at.column += static_cast<int>(i - 1);
    const SourceRange escape_range{at, SourcePosition{at.line, at.column + 2}};
    driver_.error(escape_range, std::string("unknown escape sequence '\\") + escaped +
                                    "' in string (only \\\" and \\\\ are allowed)");
    text += escaped;
  }
  return note_token_end(Parser::make_STRING(std::move(text), range_));
}

Parser::symbol_type FlexTokenSource::unterminated_string() {
  driver_.error(SourceRange{range_.begin, SourcePosition{range_.begin.line, range_.begin.column + 1}},
                "unterminated string (missing '\"' before the end of the line)");
  return note_token_end(Parser::make_YYerror(range_));
}

Parser::symbol_type FlexTokenSource::malformed(std::string_view what) {
  driver_.error(range_, std::string(what) + " " + quoted(lexeme()));
  return note_token_end(Parser::make_YYerror(range_));
}

Parser::symbol_type FlexTokenSource::end_of_input() {
  token_offset_ = text_.size();
  token_length_ = 0;
  return Parser::make_END(SourceRange{last_token_end_, last_token_end_});
}

void FlexTokenSource::stray() {
  const std::string_view spelling = lexeme();
  std::string shown;
  const auto byte = static_cast<unsigned char>(spelling.front());
  if (spelling.size() == 1 && (byte < 0x20 || byte == 0x7f || byte >= 0x80)) {
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "\\x%02x", byte);
    shown = buffer;
  } else {
    shown = spelling;
  }
  driver_.error(range_, "stray '" + shown + "' in input");
}

}  // namespace nlbtc::lf

namespace nlbtc {

std::vector<LfToken> lex_lf(const SourceFile& source, DiagnosticList& diagnostics, const ParseOptions& options) {
  lf::Driver driver(&diagnostics, nullptr);
  lf::FlexTokenSource scanner(source.text(), options.start, driver);
  std::vector<LfToken> tokens;
  for (;;) {
    const lf::Parser::symbol_type symbol = scanner.next();
    tokens.push_back(LfToken{lf::terminal_of(symbol.kind()), symbol.location, std::string(scanner.lexeme())});
    if (symbol.kind() == lf::Parser::symbol_kind::S_YYEOF) return tokens;
  }
}

}  // namespace nlbtc
