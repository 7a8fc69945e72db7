/* Scanner of the LF language. Reentrant: all state lives in the
   FlexTokenSource passed as yyextra (src/grammar/scanner.hpp). */
%{
#include "scanner.hpp"

using nlbtc::lf::Parser;

// Every rule advances the position first, so each action sees its own range.
// Only the newline rule matches a '\n', and it moves to the next line itself.
#define YY_USER_ACTION yyextra->advance(static_cast<std::size_t>(yyleng));
%}

%option reentrant noyywrap nounistd never-interactive batch 8bit nodefault warn
%option noinput nounput noyy_top_state
%option prefix="nlbtc_lf_"
%option extra-type="nlbtc::lf::FlexTokenSource*"

DIGIT     [0-9]
ID_START  [A-Za-z_]
ID_CHAR   [A-Za-z0-9_]
STR_CHAR  ([^"\\\n]|\\[^\n])

%%

[ \t\r\f\v]+      { /* whitespace */ }
\n                { yyextra->newline(); }
";"[^\n]*         { /* comment to end of line */ }

"("               { return yyextra->token(Parser::make_LPAREN); }
")"               { return yyextra->token(Parser::make_RPAREN); }

"s"{DIGIT}+       { return yyextra->placeholder(); }
"$"{DIGIT}+       { return yyextra->lambda_var(); }
  /* A keyword (lf::keyword: kKeywords and kControlNodes) or an identifier. */
{ID_START}{ID_CHAR}* { return yyextra->identifier(); }

[+-]?{DIGIT}+     { return yyextra->integer(); }
[+-]?({DIGIT}+"."{DIGIT}+|"."{DIGIT}+) { return yyextra->decimal(); }
  /* Anything else that starts like a number ("2.", "5abc", "1.2.3"). */
[+-]?({DIGIT}|"."{DIGIT})[A-Za-z0-9_.]* { return yyextra->malformed("malformed number"); }
"$"{ID_CHAR}*     { return yyextra->malformed("malformed lambda variable (expected '$' and digits)"); }

\"{STR_CHAR}*\"   { return yyextra->string_literal(); }
\"{STR_CHAR}*\\?  { return yyextra->unterminated_string(); }

[\xC2-\xF4][\x80-\xBF]+ { yyextra->stray(); }
.                 { yyextra->stray(); }

<<EOF>>           { return yyextra->end_of_input(); }

%%
