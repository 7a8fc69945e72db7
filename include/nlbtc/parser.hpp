// Stage 1 of the back end: LF text -> typed AST (Flex + Bison, grammar/lf.{l,y}).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/ast.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc {

struct ParseOptions {
  // Where the text starts inside its file: lets `nlbtc check` parse the LF
  // half of a TSV line and still report the file's own line and column.
  SourcePosition start{};
};

// Parses every top-level form of `source`. Syntax errors are appended to
// `diagnostics` ("expected X or Y, found Z"); the parser recovers at the next
// top-level form, so one bad form does not hide errors in the others. Forms
// that failed to parse are left out of the returned program.
ast::Program parse_lf(const SourceFile& source, DiagnosticList& diagnostics,
                      const ParseOptions& options = {});

// Which terminals may follow a whitespace-tokenized prefix, read from the
// Bison automaton itself (LAC), so the constraint can never drift from the
// grammar. `viable` is false when the prefix already contains an error.
struct PrefixAnalysis {
  bool viable = false;
  std::vector<Terminal> expected;  // sorted, unique; EndOfInput when the prefix is complete
};
PrefixAnalysis analyze_lf_prefix(std::span<const std::string> tokens);

// The same analysis one token at a time, for a decoder that extends many
// prefixes: push() reads one more token, and copying a state branches it. It
// steps through the Bison parser's own LALR tables with the checks of the
// driver (token classes, index and count ranges, nesting depth), and gives
// the answer of analyze_lf_prefix on every prefix (tests/grammar/prefix_test.cpp
// and the fuzz target compare the two).
class LfPrefixState {
 public:
  LfPrefixState();  // the empty prefix

  // Reads one whitespace token. A state that is not viable stays so.
  void push(std::string_view token);

  bool viable() const { return viable_; }
  // Whether `terminal` may come next; never true once not viable.
  bool expects(Terminal terminal) const {
    return static_cast<std::size_t>(terminal) < kTerminalCount && (expected_ >> static_cast<unsigned>(terminal) & 1u) != 0;
  }
  // As analyze_lf_prefix reports it.
  PrefixAnalysis analysis() const;

 private:
  void fail();
  void push_expected();  // recomputes expected_ from the stack

  std::vector<int> stack_;      // LR states, the start state first
  int depth_ = 0;               // open parentheses
  int counts_left_ = 0;         // count arguments still to come (after "repeat", "parallel", ...)
  bool viable_ = true;
  std::uint64_t expected_ = 0;  // bit t: Terminal t may come next
  static_assert(kTerminalCount <= 64, "expected_ has one bit per terminal");
};

// One token as the scanner sees it, for tests and tooling. Lexical errors are
// reported to `diagnostics` and appear as Terminal::Invalid; the list ends
// with EndOfInput.
struct LfToken {
  Terminal terminal = Terminal::Invalid;
  SourceRange range;
  std::string spelling;
};
std::vector<LfToken> lex_lf(const SourceFile& source, DiagnosticList& diagnostics, const ParseOptions& options = {});

}  // namespace nlbtc
