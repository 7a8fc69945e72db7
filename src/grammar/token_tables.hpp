// Internal to nlbtc_grammar: the one mapping between the LF's Terminal classes
// (include/nlbtc/lf_tokens.hpp) and the Bison parser's symbols. Keywords are
// matched by spelling: a keyword row (lf::kKeywords or kControlNodes) and a
// `%token NAME "spelling"` in grammar/lf.y with the same spelling are the same
// terminal, so adding a keyword needs no case in any switch.
// Lexer.KeywordsMatchGrammarTokens checks that every keyword has its token.
#pragma once

#include "lf_parser.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::lf {

// A friend of Parser (the yy_bison_internal_hook in grammar/lf.y): it reads the
// private token translation table to build keyword tokens.
class TokenTables {
 public:
  using Kind = Parser::symbol_kind_type;
  // The parser symbol of a terminal; S_YYerror for Invalid and values with no symbol.
  static Kind symbol_of(Terminal terminal);
  // The terminal of a parser symbol; Invalid for error, undefined and RESYNC.
  static Terminal terminal_of(Kind kind);
  // A token without semantic value ("(", ")", a keyword) for `terminal`.
  static Parser::symbol_type make(Terminal terminal, const SourceRange& range);
};

}  // namespace nlbtc::lf
