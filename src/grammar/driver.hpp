// Internal to nlbtc_grammar: the state of one parse, shared by the Bison
// parser (through yylex and the grammar actions) and the token sources.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lf_parser.hpp"
#include "nlbtc/ast.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::lf {

// Deeper input is rejected: the AST, sema and codegen all recurse.
inline constexpr int kMaxNesting = 200;

// Where the parser's tokens come from: the Flex scanner for files, a token
// list for the decoder's prefix analysis.
class TokenSource {
 public:
  virtual ~TokenSource() = default;
  virtual Parser::symbol_type next() = 0;
  // Spelling of the token last returned by next().
  virtual std::string_view lexeme() const = 0;
};

Terminal terminal_of(Parser::symbol_kind_type kind);

// How many count arguments (INTEGER tokens range-checked as counts) follow
// the keyword `terminal`: 1 after repeat/retry, a control node's leading
// Count arguments, else 0. The prefix analyses check them token by token.
int counts_after(Terminal terminal);

// The grammar collects a list's children last first (right recursion).
inline std::vector<ast::NodePtr> in_order(std::vector<ast::NodePtr> children) {
  std::reverse(children.begin(), children.end());
  return children;
}

template <typename... Nodes>
std::vector<ast::NodePtr> nodes(Nodes&... node) {
  std::vector<ast::NodePtr> out;
  (out.push_back(std::move(node)), ...);
  return out;
}
template <typename... Values>
std::vector<ast::Value> values(Values&... value) {
  std::vector<ast::Value> out;
  (out.push_back(std::move(value)), ...);
  return out;
}

// A token's spelling in double quotes for a message, shortened when long.
std::string quoted(std::string_view spelling);

class Driver {
 public:
  // With `diagnostics` set, errors are reported there and forms collected in
  // `program`. Without, the driver only records that an error happened
  // (prefix analysis: no messages are built).
  Driver(DiagnosticList* diagnostics, ast::Program* program) : diagnostics_(diagnostics), program_(program) {}

  void set_tokens(TokenSource& tokens) { tokens_ = &tokens; }

  // The parser's yylex.
  Parser::symbol_type next_token();

  void error(const SourceRange& range, std::string message);
  bool failed() const { return error_count_ > 0; }

  // Called for the first syntax error of a form (Parser::report_syntax_error).
  void syntax_error(const Parser::context& context);

  // Grammar actions.
  void add_form(std::optional<std::string> subtree_name, SourceRange name_range, ast::NodePtr body,
                SourceRange range);
  template <typename Kind>
  ast::NodePtr make_node(Kind&& kind, const SourceRange& range) {
    return std::make_unique<ast::Node>(ast::Node{std::forward<Kind>(kind), range});
  }
  long long count(const std::string& spelling, const SourceRange& range);
  // A control node of kControlNodes, by its keyword.
  ast::NodePtr control(std::string_view keyword, std::vector<ast::Value> args, std::vector<ast::NodePtr> children,
                       const SourceRange& range);
  // A count argument: range-checked like a repeat count, kept as a number with its spelling.
  ast::Value count_value(std::string spelling, const SourceRange& range);
  ast::Value number(std::string spelling, const SourceRange& range);

  // Prefix analysis: the parse has consumed the given number of tokens and
  // the next one is the end-of-prefix sentinel.
  void expect_sentinel() { sentinel_expected_ = true; }
  const std::vector<Terminal>& expected_after_prefix() const { return expected_; }
  bool reached_sentinel() const { return reached_sentinel_; }

 private:
  // Skip to the end of the broken child of the innermost open seq/fallback
  // (or of the broken top-level form); the parser then gets RESYNC.
  void begin_recovery();
  // A clause explaining the usual cause of a syntax error, or "".
  std::string hint(Parser::symbol_kind_type found, std::span<const Parser::symbol_kind_type> expected) const;

  DiagnosticList* diagnostics_;
  ast::Program* program_;
  TokenSource* tokens_ = nullptr;
  int depth_ = 0;
  // Depths of the seq/fallback lists the parser has entered; the innermost
  // is where bison's error recovery will resume, so the driver skips to it.
  std::vector<int> open_lists_;
  bool list_pending_ = false;  // "( seq" just sent; entered once the parser asks for more
  int list_countdown_ = 0;     // count tokens still to come before a control list opens
  // Control nodes open around the current token, innermost last: for hints.
  struct OpenControl {
    const ControlNodeSpec* spec = nullptr;
    int depth = 0;
  };
  std::vector<OpenControl> open_controls_;
  std::optional<OpenControl> just_closed_;  // closed by the last token, a ")"
  Parser::symbol_kind_type previous_kind_ = Parser::symbol_kind::S_YYEOF;
  int skip_to_depth_ = 0;
  std::size_t error_count_ = 0;
  std::size_t errors_before_form_ = 0;
  bool skipping_ = false;
  bool resync_now_ = false;
  bool sentinel_expected_ = false;
  bool reached_sentinel_ = false;
  bool finished_ = false;
  bool had_syntax_error_ = false;
  bool saw_token_ = false;
  bool unmatched_close_ = false;  // the last ')' closed nothing
  // An action name that looks like a keyword ("( sequence ..."): a syntax
  // error inside that action gets a note asking whether the keyword was meant.
  struct KeywordLookalike {
    std::string spelling;
    std::string keyword;
    SourceRange range;
    int depth = 0;
  };
  std::optional<KeywordLookalike> lookalike_;
  std::vector<Terminal> expected_;
};

}  // namespace nlbtc::lf
