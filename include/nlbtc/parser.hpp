// Stage 1 of the back end: LF text -> typed AST (Flex + Bison, grammar/lf.{l,y}).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/ast.hpp"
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

// Terminal classes of the LF grammar, as the decoder sees them.
enum class Terminal {
  LParen, RParen, Seq, Fallback, Repeat, Retry, SubTree, Run, Lambda,
  Identifier, LambdaVar /* $k */, Placeholder /* s<k> */, Integer, Decimal, String,
  EndOfInput, Invalid
};

// The terminal class of one whitespace-separated LF token, as the lexer
// would classify it ("(" -> LParen, "move" -> Identifier, "$0" -> LambdaVar).
Terminal classify_lf_token(std::string_view token);

// Which terminals may follow a whitespace-tokenized prefix, read from the
// Bison automaton itself (LAC), so the constraint can never drift from the
// grammar. `viable` is false when the prefix already contains an error.
struct PrefixAnalysis {
  bool viable = false;
  std::vector<Terminal> expected;  // sorted, unique; EndOfInput when the prefix is complete
};
PrefixAnalysis analyze_lf_prefix(std::span<const std::string> tokens);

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
