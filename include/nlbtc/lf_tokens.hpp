// The LF's tokens in one place: their terminal classes, the keywords, the
// indexed spellings s<k> (placeholder), $k (lambda variable) and r<k> (an
// anonymised routine name, an identifier to the grammar), and splitting and
// joining whitespace-separated tokens. The Flex scanner (grammar/lf.l) states
// the same rules for whole files; Lexer.ClassifyAgreesWithScanner keeps the two
// in step. No dependency beyond the standard library, so the text stage and
// the generator can use it without the parser.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/control_nodes.hpp"

namespace nlbtc {

// Terminal classes of the LF grammar, as the decoder sees them. The keywords
// of the control-node table (control_nodes.hpp) have no enumerator of their
// own: row r of kControlNodes is Terminal(FirstControl + r), see
// lf::control_terminal and lf::control_node, so a new row needs no edit here.
enum class Terminal : unsigned {
  LParen, RParen, Seq, Fallback, Repeat, Retry, SubTree, Run, Lambda,
  Identifier, LambdaVar /* $k */, Placeholder /* s<k> */, Integer, Decimal, String,
  EndOfInput, Invalid,
  FirstControl
};
// Every terminal value: the named ones and one per control-node row.
inline constexpr std::size_t kTerminalCount = static_cast<std::size_t>(Terminal::FirstControl) + kControlNodes.size();

// The terminal class of one whitespace-separated LF token, as the lexer
// would classify it ("(" -> LParen, "move" -> Identifier, "$0" -> LambdaVar).
Terminal classify_lf_token(std::string_view token);

namespace lf {

struct Keyword {
  std::string_view spelling;
  Terminal terminal;
};
// Reserved words: never an identifier (so never an action, port or routine name).
inline constexpr std::array<Keyword, 7> kKeywords{{
    {"seq", Terminal::Seq},
    {"fallback", Terminal::Fallback},
    {"repeat", Terminal::Repeat},
    {"retry", Terminal::Retry},
    {"subtree", Terminal::SubTree},
    {"run", Terminal::Run},
    {"lambda", Terminal::Lambda},
}};
// The terminal of a control-node row, and the row of a terminal (nullptr for
// the named terminals).
Terminal control_terminal(const ControlNodeSpec& spec);
const ControlNodeSpec* control_node(Terminal terminal);
// The keyword spelled `token` (kKeywords or a control-node keyword), or nullopt.
std::optional<Terminal> keyword(std::string_view token);
// The spelling of a keyword or parenthesis terminal ("seq" for Terminal::Seq); empty for token classes.
std::string_view spelling(Terminal terminal);

// k of "s<k>", "$k", "r<k>": the letter, then one or more digits whose value
// fits an int. Leading zeros are allowed as the scanner allows them ("s01" is
// placeholder 1). nullopt for anything else.
std::optional<int> parse_placeholder(std::string_view token);
std::optional<int> parse_lambda_var(std::string_view token);
std::optional<int> parse_routine(std::string_view token);
// The canonical spellings: placeholder_token(2) == "s2".
std::string placeholder_token(int k);
std::string lambda_var_token(int k);
std::string routine_token(int k);

// A repeat/retry count as the grammar reads it: an optional sign and digits
// ("+3" is 3, "-1" is -1, range-checked by sema); nullopt when it is not an
// integer or does not fit a long long.
std::optional<long long> parse_count(std::string_view spelling);

// Whitespace-separated tokens (space, tab, newline, CR, FF, VT), as the
// decoder writes an LF; join_lf_tokens puts single spaces between them.
std::vector<std::string> split_lf_tokens(std::string_view text);
std::string join_lf_tokens(std::span<const std::string> tokens);

}  // namespace lf
}  // namespace nlbtc
