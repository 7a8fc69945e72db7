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
  friend class TokenTablesBuilder;
}

%code {
#include "driver.hpp"

namespace nlbtc::lf {
// The driver sits between scanner and parser: it tracks nesting depth and
// skips the rest of a broken top-level form during error recovery.
inline Parser::symbol_type yylex(Driver& driver) { return driver.next_token(); }

inline ast::Value with_unit(ast::Value number, std::string unit, const SourceRange& unit_range,
                            const SourceRange& range) {
  std::get<ast::Number>(number.data).unit = std::move(unit);
  number.unit_range = unit_range;
  number.range = range;
  return number;
}
}  // namespace nlbtc::lf
}

// Token order is the order of "expected ..." lists in diagnostics.
%token END 0 "end of input"
%token LPAREN "(" RPAREN ")"
%token SEQ "seq" FALLBACK "fallback" REPEAT "repeat" RETRY "retry"
%token SUBTREE "subtree" RUN "run" LAMBDA "lambda"
// Control-node keywords: each spelling is a row of kControlNodes
// (include/nlbtc/control_nodes.hpp); keyword tokens go between ")" and
// IDENTIFIER (Lexer.KeywordsMatchGrammarTokens checks both).
%token IF "if" WHILE "while" REACTIVE_SEQ "reactive_seq" REACTIVE_FALLBACK "reactive_fallback"
%token PARALLEL "parallel" TIMEOUT "timeout" DELAY "delay" SLEEP "sleep" INVERT "invert"
%token FORCE_SUCCESS "force_success" FORCE_FAILURE "force_failure" UNTIL_FAILURE "until_failure"
%token ONCE "once"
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
%type <ast::Value> value count duration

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
// Control nodes of kControlNodes: one rule per form, so the LR tables (and the
// decoder's constraint) know each node's exact shape; driver.control() builds
// the node from the table row its keyword names. Lists use `children` (an
// empty one parses and sema reports it).
| "(" "if" node node ")"
    { $$ = driver.control("if", {}, nodes($3, $4), @$); }
| "(" "if" node node node ")"
    { $$ = driver.control("if", {}, nodes($3, $4, $5), @$); }
| "(" "while" node node ")"
    { $$ = driver.control("while", {}, nodes($3, $4), @$); }
| "(" "while" node node node ")"
    { $$ = driver.control("while", {}, nodes($3, $4, $5), @$); }
| "(" "reactive_seq" children ")"
    { $$ = driver.control("reactive_seq", {}, in_order(std::move($3)), @$); }
| "(" "reactive_fallback" children ")"
    { $$ = driver.control("reactive_fallback", {}, in_order(std::move($3)), @$); }
| "(" "parallel" count count children ")"
    { $$ = driver.control("parallel", values($3, $4), in_order(std::move($5)), @$); }
| "(" "timeout" duration node ")"
    { $$ = driver.control("timeout", values($3), nodes($4), @$); }
| "(" "delay" duration node ")"
    { $$ = driver.control("delay", values($3), nodes($4), @$); }
| "(" "sleep" duration ")"
    { $$ = driver.control("sleep", values($3), {}, @$); }
| "(" "invert" node ")"
    { $$ = driver.control("invert", {}, nodes($3), @$); }
| "(" "force_success" node ")"
    { $$ = driver.control("force_success", {}, nodes($3), @$); }
| "(" "force_failure" node ")"
    { $$ = driver.control("force_failure", {}, nodes($3), @$); }
| "(" "until_failure" node ")"
    { $$ = driver.control("until_failure", {}, nodes($3), @$); }
| "(" "once" node ")"
    { $$ = driver.control("once", {}, nodes($3), @$); }
;

// A count argument ("( parallel 2 1 ...)"); sema checks its range.
count:
  INTEGER
    { $$ = driver.count_value(std::move($1), @1); }
;

// A duration argument: ( VALUE ), a number with an optional time unit or a placeholder.
duration:
  "(" value ")"
    { $$ = std::move($2); }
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
// "2 ft": the unit is any identifier here; sema checks it against the unit table.
| INTEGER IDENTIFIER
    { $$ = with_unit(driver.number(std::move($1), @1), std::move($2), @2, @$); }
| DECIMAL IDENTIFIER
    { $$ = with_unit(driver.number(std::move($1), @1), std::move($2), @2, @$); }
| STRING
    { $$ = ast::Value{ast::String{std::move($1)}, @1}; }
;

%%
