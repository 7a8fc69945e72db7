#include "driver.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <span>

#include "scanner.hpp"

namespace nlbtc::lf {

using Kind = Parser::symbol_kind;

Parser::symbol_type Driver::next_token() {
  if (finished_) return Parser::make_END(SourceRange{});
  // Asking for another token means the parser accepted the last one.
  if (list_pending_) open_lists_.push_back(depth_);
  list_pending_ = false;
  if (resync_now_) {
    resync_now_ = false;
    skipping_ = false;
    return Parser::make_RESYNC(SourceRange{});
  }
  for (;;) {
    Parser::symbol_type token = tokens_->next();
    const Kind::symbol_kind_type kind = token.kind();
    const Kind::symbol_kind_type previous = previous_kind_;
    previous_kind_ = kind;
    saw_token_ |= kind != Kind::S_YYEOF;
    switch (kind) {
      case Kind::S_LPAREN:
        ++depth_;
        if (depth_ == 1) errors_before_form_ = error_count_;
        if (depth_ > kMaxNesting && !skipping_) {
          error(token.location, "nesting too deep (more than " + std::to_string(kMaxNesting) +
                                    " levels of parentheses)");
          begin_recovery();
          return Parser::make_YYerror(token.location);
        }
        break;
      case Kind::S_SEQ:
      case Kind::S_FALLBACK:
        list_pending_ = previous == Kind::S_LPAREN && !skipping_;
        break;
      case Kind::S_RPAREN:
        unmatched_close_ = depth_ == 0;
        // Extra ')' after a broken form are its leftovers, already accounted for.
        if (unmatched_close_ && had_syntax_error_ && !skipping_) continue;
        if (!open_lists_.empty() && open_lists_.back() == depth_) open_lists_.pop_back();
        if (depth_ > 0) --depth_;
        if (skipping_ && depth_ == skip_to_depth_) {
          skipping_ = false;
          return Parser::make_RESYNC(token.location);
        }
        break;
      case Kind::S_YYerror:
        // The scanner has reported the problem; a lexical error while skipping
        // needs no second recovery.
        if (skipping_) continue;
        begin_recovery();
        return token;
      case Kind::S_YYEOF:
        return token;
      default:
        break;
    }
    if (!skipping_) return token;
  }
}

void Driver::begin_recovery() {
  if (diagnostics_ == nullptr) {
    // Prefix analysis stops at the first error: nothing after it matters.
    finished_ = true;
    return;
  }
  // The token in error was not accepted, so a list it would have opened was not entered.
  list_pending_ = false;
  skipping_ = true;
  skip_to_depth_ = open_lists_.empty() ? 0 : open_lists_.back();
  resync_now_ = depth_ == skip_to_depth_;
}

void Driver::error(const SourceRange& range, std::string message) {
  ++error_count_;
  if (diagnostics_ != nullptr) diagnostics_->error(range, std::move(message));
}

namespace {

// Literal tokens are quoted, token classes are not: `expected ")" or identifier`.
std::string display_name(Kind::symbol_kind_type kind) {
  switch (kind) {
    case Kind::S_YYEOF: return "end of input";
    case Kind::S_IDENTIFIER: return "identifier";
    case Kind::S_LAMBDA_VAR: return "lambda variable";
    case Kind::S_PLACEHOLDER: return "placeholder";
    case Kind::S_INTEGER: return "integer";
    case Kind::S_DECIMAL: return "decimal number";
    case Kind::S_STRING: return "string";
    default: return std::string("\"") + Parser::symbol_name(kind) + "\"";
  }
}

bool is_token_class(Kind::symbol_kind_type kind) {
  switch (kind) {
    case Kind::S_IDENTIFIER:
    case Kind::S_LAMBDA_VAR:
    case Kind::S_PLACEHOLDER:
    case Kind::S_INTEGER:
    case Kind::S_DECIMAL:
    case Kind::S_STRING:
      return true;
    default:
      return false;
  }
}

}  // namespace

std::string Driver::hint(Kind::symbol_kind_type found, std::span<const Kind::symbol_kind_type> expected) const {
  const auto is_expected = [&](Kind::symbol_kind_type kind) {
    return std::find(expected.begin(), expected.end(), kind) != expected.end();
  };
  if (found == Kind::S_YYEOF && !saw_token_) return " (the input holds no form)";
  if (found == Kind::S_SUBTREE) return " (a subtree can only be defined at top level)";
  if (found == Kind::S_LAMBDA_VAR && !is_expected(found)) return " (a $k only appears in ( NAME lambda ( $k ( VALUE ) ) ))";
  if (found == Kind::S_RPAREN && unmatched_close_) return " (this ')' has no matching '(')";
  if (is_expected(Kind::S_LPAREN) && !is_expected(Kind::S_IDENTIFIER)) {
    if (found == Kind::S_LAMBDA) return " (a parameter is written ( NAME lambda ( $k ( VALUE ) ) ))";
    if (found == Kind::S_IDENTIFIER) return " (an action is written ( " + std::string(tokens_->lexeme()) + " ... ))";
  }
  return {};
}

void Driver::syntax_error(const Parser::context& context) {
  Kind::symbol_kind_type expected[Kind::YYNTOKENS];
  const int count = context.expected_tokens(expected, Kind::YYNTOKENS);
  const Kind::symbol_kind_type found = context.token();

  if (diagnostics_ == nullptr) {
    if (sentinel_expected_ && found == Kind::S_YYUNDEF && !failed()) {
      reached_sentinel_ = true;
      expected_.clear();
      for (int i = 0; i < count; ++i) expected_.push_back(terminal_of(expected[i]));
      std::sort(expected_.begin(), expected_.end());
      expected_.erase(std::unique(expected_.begin(), expected_.end()), expected_.end());
    }
    ++error_count_;
    finished_ = true;
    return;
  }

  std::string message;
  if (count > 0) {
    message = "expected ";
    for (int i = 0; i < count; ++i) {
      if (i > 0) message += (i + 1 == count) ? " or " : ", ";
      message += display_name(expected[i]);
    }
    message += ", found ";
  } else {
    message = "unexpected ";
  }
  if (found == Kind::S_YYEOF) {
    message += "end of input";
  } else if (is_token_class(found)) {
    // A string's spelling brings its own quotes.
    const std::string_view spelling = tokens_->lexeme();
    message += display_name(found);
    message += found == Kind::S_STRING ? " " : " \"";
    message += spelling;
    if (found != Kind::S_STRING) message += '"';
  } else {
    message += display_name(found);
  }
  message += hint(found, std::span(expected, static_cast<std::size_t>(count)));
  had_syntax_error_ = true;
  error(context.location(), std::move(message));
  begin_recovery();
}

void Driver::add_form(std::optional<std::string> subtree_name, SourceRange name_range, ast::NodePtr body,
                      SourceRange range) {
  // A form with a lexical or value error parsed, but is not trustworthy.
  if (program_ == nullptr || error_count_ > errors_before_form_) return;
  program_->forms.push_back(ast::Form{std::move(subtree_name), name_range, std::move(body), range});
}

long long Driver::count(const std::string& spelling, const SourceRange& range) {
  const std::optional<long long> value = parse_count(spelling);
  if (!value) {
    error(range, "count " + quoted(spelling) + " is out of range");
    return 0;
  }
  return *value;
}

ast::Value Driver::number(std::string spelling, const SourceRange& range) {
  std::string_view digits = spelling;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, status] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (status != std::errc{} || end != digits.data() + digits.size() || !std::isfinite(value)) {
    error(range, "number " + quoted(spelling) + " is out of range");
    value = 0.0;
  }
  return ast::Value{ast::Number{value, std::move(spelling)}, range};
}

std::string quoted(std::string_view spelling) {
  constexpr std::size_t kShown = 24;
  std::string out = "\"";
  out += spelling.substr(0, kShown);
  if (spelling.size() > kShown) out += "...";
  out += '"';
  return out;
}

Terminal terminal_of(Parser::symbol_kind_type kind) {
  switch (kind) {
    case Kind::S_LPAREN: return Terminal::LParen;
    case Kind::S_RPAREN: return Terminal::RParen;
    case Kind::S_SEQ: return Terminal::Seq;
    case Kind::S_FALLBACK: return Terminal::Fallback;
    case Kind::S_REPEAT: return Terminal::Repeat;
    case Kind::S_RETRY: return Terminal::Retry;
    case Kind::S_SUBTREE: return Terminal::SubTree;
    case Kind::S_RUN: return Terminal::Run;
    case Kind::S_LAMBDA: return Terminal::Lambda;
    case Kind::S_IDENTIFIER: return Terminal::Identifier;
    case Kind::S_LAMBDA_VAR: return Terminal::LambdaVar;
    case Kind::S_PLACEHOLDER: return Terminal::Placeholder;
    case Kind::S_INTEGER: return Terminal::Integer;
    case Kind::S_DECIMAL: return Terminal::Decimal;
    case Kind::S_STRING: return Terminal::String;
    case Kind::S_YYEOF: return Terminal::EndOfInput;
    default: return Terminal::Invalid;
  }
}

void Parser::report_syntax_error(const context& context) const { driver.syntax_error(context); }

// Only reached through a syntax_error exception thrown by a grammar action;
// none does, but Bison requires the member.
void Parser::error(const location_type& location, const std::string& message) { driver.error(location, message); }

}  // namespace nlbtc::lf

namespace nlbtc {

ast::Program parse_lf(const SourceFile& source, DiagnosticList& diagnostics, const ParseOptions& options) {
  ast::Program program;
  lf::Driver driver(&diagnostics, &program);
  lf::FlexTokenSource scanner(source.text(), options.start, driver);
  driver.set_tokens(scanner);
  lf::Parser parser(driver);
  parser.parse();
  return program;
}

}  // namespace nlbtc
