#include "driver.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <span>
#include <stdexcept>
#include <utility>

#include "scanner.hpp"
#include "token_tables.hpp"

namespace nlbtc::lf {

using Kind = Parser::symbol_kind;

namespace {

// The keyword a would-be action name stands for: BehaviorTree.CPP's own names
// for the controls, or a keyword with one letter wrong; nullptr otherwise.
const char* keyword_resembled_by(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static constexpr std::pair<std::string_view, const char*> kAliases[] = {
      {"sequence", "seq"}, {"sequencewithmemory", "seq"}, {"selector", "fallback"},
      {"retryuntilsuccessful", "retry"}, {"loop", "repeat"}};
  for (const auto& [alias, keyword] : kAliases) {
    if (lower == alias) return keyword;
  }
  // A control node's BT.CPP name ("( Inverter ..." for "( invert ...").
  for (const ControlNodeSpec& spec : kControlNodes) {
    std::string tag(spec.v4_tag);
    std::transform(tag.begin(), tag.end(), tag.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower == tag && lower != spec.keyword) return spec.keyword.data();
  }
  static constexpr const char* kKeywords[] = {"fallback", "repeat", "retry", "subtree"};
  for (const char* keyword : kKeywords) {
    const std::string_view k = keyword;
    if (lower == k) return nullptr;
    // One letter replaced, added or dropped.
    std::size_t i = 0;
    while (i < lower.size() && i < k.size() && lower[i] == k[i]) ++i;
    const std::string_view a = std::string_view(lower).substr(i), b = k.substr(i);
    if (a.substr(std::min<std::size_t>(1, a.size())) == b.substr(std::min<std::size_t>(1, b.size())) ||
        a.substr(std::min<std::size_t>(1, a.size())) == b || a == b.substr(std::min<std::size_t>(1, b.size()))) {
      return keyword;
    }
  }
  return nullptr;
}

}  // namespace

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
    just_closed_.reset();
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
      case Kind::S_INTEGER:
        // The counts of "( parallel 2 1": the list starts after the last one.
        if (list_countdown_ > 0 && --list_countdown_ == 0) list_pending_ = !skipping_;
        break;
      case Kind::S_RPAREN:
        unmatched_close_ = depth_ == 0;
        // Extra ')' after a broken form are its leftovers, already accounted for.
        if (unmatched_close_ && had_syntax_error_ && !skipping_) continue;
        if (!open_lists_.empty() && open_lists_.back() == depth_) open_lists_.pop_back();
        if (!open_controls_.empty() && open_controls_.back().depth == depth_) {
          just_closed_ = open_controls_.back();
          open_controls_.pop_back();
        }
        if (depth_ > 0) --depth_;
        if (lookalike_ && depth_ < lookalike_->depth) lookalike_.reset();
        if (skipping_ && depth_ == skip_to_depth_) {
          skipping_ = false;
          return Parser::make_RESYNC(token.location);
        }
        break;
      case Kind::S_IDENTIFIER:
        if (diagnostics_ != nullptr && previous == Kind::S_LPAREN && !skipping_) {
          if (const char* keyword = keyword_resembled_by(tokens_->lexeme())) {
            lookalike_ = KeywordLookalike{std::string(tokens_->lexeme()), keyword, token.location, depth_};
          }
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
        if (const ControlNodeSpec* spec = control_node(TokenTables::terminal_of(kind));
            spec != nullptr && previous == Kind::S_LPAREN && !skipping_) {
          open_controls_.push_back(OpenControl{spec, depth_});
          // A list form's children are a `children` list that recovers from
          // a broken child, like seq's; it opens after the count arguments.
          if (spec->is_list()) {
            list_countdown_ = static_cast<int>(spec->arg_count);
            list_pending_ = list_countdown_ == 0;
          }
        }
        break;
    }
    if (kind != Kind::S_INTEGER && !control_node(TokenTables::terminal_of(kind))) list_countdown_ = 0;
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
  // Inside a control node, at its own level: say what shape it has.
  const OpenControl* control = nullptr;
  if (found == Kind::S_RPAREN && just_closed_) {
    control = &*just_closed_;
  } else if (!open_controls_.empty() && open_controls_.back().depth == depth_ - (found == Kind::S_LPAREN ? 1 : 0)) {
    control = &open_controls_.back();
  }
  if (control != nullptr) {
    const ControlNodeSpec& spec = *control->spec;
    return " (" + std::string(spec.keyword) + " is written " + std::string(spec.usage) + ", with " +
           spec.children_text() + ")";
  }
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
    // Where every control-node keyword may come (a node starts), they are
    // one item: the list would otherwise hide what else was possible.
    const auto is_control = [](Kind::symbol_kind_type kind) { return control_node(terminal_of(kind)) != nullptr; };
    const auto controls = std::count_if(expected, expected + count, is_control);
    const bool summarize = controls == static_cast<std::ptrdiff_t>(kControlNodes.size()) && controls > 1;
    std::vector<std::string> names;
    for (int i = 0; i < count; ++i) {
      if (!summarize || !is_control(expected[i])) {
        names.push_back(display_name(expected[i]));
      } else if (i == 0 || !is_control(expected[i - 1])) {
        names.emplace_back("a control-node keyword");
      }
    }
    message = "expected ";
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i > 0) message += (i + 1 == names.size()) ? " or " : ", ";
      message += names[i];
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
  if (lookalike_) {
    diagnostics_->note(lookalike_->range, quoted(lookalike_->spelling) + " is read as an action name; did you mean \"" +
                                              lookalike_->keyword + "\"?");
    lookalike_.reset();
  }
  begin_recovery();
}

void Driver::add_form(std::optional<std::string> subtree_name, SourceRange name_range, ast::NodePtr body,
                      SourceRange range) {
  // A form with a lexical or value error parsed, but is not trustworthy.
  if (program_ == nullptr || error_count_ > errors_before_form_) return;
  program_->forms.push_back(ast::Form{std::move(subtree_name), name_range, std::move(body), range});
}

ast::NodePtr Driver::control(std::string_view keyword, std::vector<ast::Value> args,
                             std::vector<ast::NodePtr> children, const SourceRange& range) {
  const ControlNodeSpec* spec = find_control_node(keyword);
  // A grammar rule naming a keyword without a table row: Grammar.EveryControlRuleHasARow fails.
  if (spec == nullptr) throw std::logic_error("grammar/lf.y names control node \"" + std::string(keyword) +
                                              "\", which kControlNodes lacks");
  return make_node(ast::Control{spec, std::move(args), std::move(children)}, range);
}

ast::Value Driver::count_value(std::string spelling, const SourceRange& range) {
  const long long value = count(spelling, range);
  return ast::Value{ast::Number{static_cast<double>(value), std::move(spelling)}, range};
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

Terminal terminal_of(Parser::symbol_kind_type kind) { return TokenTables::terminal_of(kind); }

int counts_after(Terminal terminal) {
  if (terminal == Terminal::Repeat || terminal == Terminal::Retry) return 1;
  const ControlNodeSpec* spec = control_node(terminal);
  if (spec == nullptr) return 0;
  int counts = 0;
  for (const ArgSpec& arg : spec->arguments()) {
    if (arg.kind != ArgKind::Count) break;
    ++counts;
  }
  return counts;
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
