// The LF (logical form) language: S-expressions that describe a behaviour tree.
// See grammar/README.md for how the grammar is organised and how to add a rule.
%skeleton "lalr1.cc"
%require "3.8"
%header
%expect 0

%define api.namespace {nlbtc::lf}
%define api.parser.class {Parser}
%define api.value.type variant
%define api.token.constructor
%define api.token.prefix {TOK_}
%define api.location.type {nlbtc::SourceRange}
// `custom`, not `detailed`: detailed stops after 4 expected tokens, but the
// decoder's prefix constraint needs the full set (see grammar/README.md).
%define parse.error custom
%define parse.lac full
%locations
%param {Driver& driver}

%code requires {
#include <string>
#include <utility>
#include <vector>

#include "nlbtc/ast.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::lf {
class Driver;
}
}

// The incremental prefix analysis (src/grammar/incremental.cpp) walks this
// parser's own LALR tables, which lalr1.cc keeps private; this hook (expanded
// inside the parser class) lets that one class read them. Bison 3.8 has it;
// should a later Bison drop it, the build fails rather than the constraint
// drifting from the grammar.
%code yy_bison_internal_hook {
  friend class Automaton;
}

%code {
#include "driver.hpp"

namespace nlbtc::lf {
// The driver sits between scanner and parser: it tracks nesting depth and
// skips the rest of a broken top-level form during error recovery.
inline Parser::symbol_type yylex(Driver& driver) { return driver.next_token(); }
}  // namespace nlbtc::lf
}

// Token order is the order of "expected ..." lists in diagnostics.
%token END 0 "end of input"
%token LPAREN "(" RPAREN ")"
%token SEQ "seq" FALLBACK "fallback" REPEAT "repeat" RETRY "retry"
%token SUBTREE "subtree" RUN "run" LAMBDA "lambda"
%token <std::string> IDENTIFIER "identifier"
%token <int> LAMBDA_VAR "lambda variable"
%token <int> PLACEHOLDER "placeholder"
%token <std::string> INTEGER "integer"
%token <std::string> DECIMAL "decimal number"
%token <std::string> STRING "string"
// Never produced by the scanner: the driver sends it once it has skipped to
// the end of a broken top-level form, so recovery resumes at a form boundary.
%token RESYNC "end of skipped form"

%type <ast::NodePtr> node child
%type <std::vector<ast::NodePtr>> children
%type <std::vector<ast::Param>> params
%type <ast::Value> value

%%

program:
  forms
;

// Right recursion keeps the start state able to shift `error`, so even a
// file whose first token is wrong recovers and reports later forms.
forms:
  form
| form forms
;

form:
  node
    { driver.add_form({}, {}, std::move($1), @$); }
| "(" "subtree" IDENTIFIER node ")"
    { driver.add_form(std::move($3), @3, std::move($4), @$); }
| error RESYNC
    { yyerrok; }
;

node:
  "(" "seq" children ")"
    { $$ = driver.make_node(ast::Sequence{in_order(std::move($3))}, @$); }
| "(" "fallback" children ")"
    { $$ = driver.make_node(ast::Fallback{in_order(std::move($3))}, @$); }
| "(" "repeat" INTEGER node ")"
    { $$ = driver.make_node(ast::Repeat{driver.count($3, @3), @3, std::move($4)}, @$); }
| "(" "retry" INTEGER node ")"
    { $$ = driver.make_node(ast::Retry{driver.count($3, @3), @3, std::move($4)}, @$); }
| "(" "run" IDENTIFIER ")"
    { $$ = driver.make_node(ast::SubTreeCall{std::move($3), @3}, @$); }
| "(" IDENTIFIER params ")"
    { $$ = driver.make_node(ast::Action{std::move($2), @2, std::move($3)}, @$); }
;

// An empty seq/fallback parses; sema reports it with its location.
// Right recursion makes `error` shiftable right after "( seq", so a broken
// child is skipped (the driver sends RESYNC at its closing parenthesis) and
// its siblings are still checked. The children arrive last first.
children:
  %empty
    {}
| child children
    { $$ = std::move($2); if ($1) $$.push_back(std::move($1)); }
;

child:
  node
    { $$ = std::move($1); }
| error RESYNC
    { yyerrok; }
;

// A parameter is built in place rather than as a `param` value: the largest
// semantic type sets the size of every parser stack slot.
params:
  %empty
    {}
| params "(" IDENTIFIER "lambda" "(" LAMBDA_VAR "(" value ")" ")" ")"
    {
      $$ = std::move($1);
      const SourceRange range{@2.begin, @11.end};
      $$.push_back(ast::Param{std::move($3), @3, $6, @6, std::move($8), range});
    }
;

value:
  PLACEHOLDER
    { $$ = ast::Value{ast::Placeholder{$1}, @1}; }
| INTEGER
    { $$ = driver.number(std::move($1), @1); }
| DECIMAL
    { $$ = driver.number(std::move($1), @1); }
| STRING
    { $$ = ast::Value{ast::String{std::move($1)}, @1}; }
;

%%
