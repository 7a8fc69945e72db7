// LfPrefixState: analyze_lf_prefix one token at a time. The LR stack is
// stepped through the tables of the Bison parser itself (Automaton is the
// parser's friend, see the yy_bison_internal_hook in grammar/lf.y), the same
// way its LAC check does, so the answer cannot drift from the grammar; the
// checks the driver and the token list add (token classes, index and count
// ranges, nesting depth) are repeated here in the same order.
#include "driver.hpp"
#include "token_tables.hpp"

namespace nlbtc::lf {

class Automaton {
 public:
  using Kind = Parser::symbol_kind_type;
  static constexpr int kStart = 0;
  static constexpr int kTokenKinds = Parser::YYNTOKENS;

  // Performs the reductions `token` triggers on `stack` (the start state
  // first) and shifts it: Bison's yy_lac_check_, but on the stack itself.
  // False when the token is a syntax error; `stack` is then left half-reduced.
  static bool shift(std::vector<int>& stack, Kind token) {
    for (;;) {
      const int state = stack.back();
      int action = Parser::yypact_[state];
      if (Parser::yy_pact_value_is_default_(action) || (action += token) < 0 || Parser::yylast_ < action ||
          Parser::yycheck_[action] != token) {
        action = Parser::yydefact_[state];  // a rule number; 0 is an error
        if (action == 0) return false;
      } else {
        action = Parser::yytable_[action];
        if (Parser::yy_table_value_is_error_(action)) return false;
        if (action > 0) {
          stack.push_back(action);
          return true;
        }
        action = -action;
      }
      stack.resize(stack.size() - static_cast<std::size_t>(Parser::yyr2_[action]));
      stack.push_back(Parser::yy_lr_goto_state_(static_cast<Parser::state_type>(stack.back()), Parser::yyr1_[action]));
    }
  }

  static Kind kind_of(Terminal terminal) { return TokenTables::symbol_of(terminal); }
};

}  // namespace nlbtc::lf

namespace nlbtc {

using lf::Automaton;

LfPrefixState::LfPrefixState() : stack_{Automaton::kStart} {
  // Empty prefix: exactly what the start state shifts.
  push_expected();
}

void LfPrefixState::fail() {
  viable_ = false;
  expected_ = 0;
  stack_.clear();
}

void LfPrefixState::push(std::string_view token) {
  if (!viable_) return;
  const Terminal terminal = classify_lf_token(token);
  const int counts_left = counts_left_;
  counts_left_ = lf::counts_after(terminal);
  switch (terminal) {
    case Terminal::Invalid:
    case Terminal::EndOfInput:
      return fail();
    case Terminal::LParen:
      if (++depth_ > lf::kMaxNesting) return fail();
      break;
    case Terminal::RParen:
      if (depth_ > 0) --depth_;
      break;
    case Terminal::LambdaVar:
      if (!lf::parse_lambda_var(token)) return fail();
      break;
    case Terminal::Placeholder:
      if (!lf::parse_placeholder(token)) return fail();
      break;
    case Terminal::Integer:
      // parse_lf range-checks a count when it reduces the rule; the prefix
      // is non-viable as soon as that would fail.
      if (counts_left > 0) {
        if (!lf::parse_count(token)) return fail();
        counts_left_ = counts_left - 1;
      }
      break;
    default:
      break;
  }
  if (!Automaton::shift(stack_, Automaton::kind_of(terminal))) return fail();
  push_expected();
}

void LfPrefixState::push_expected() {
  // Bison's expected_tokens under LAC: every token kind but the error and
  // undefined ones that would eventually be shifted.
  expected_ = 0;
  std::vector<int> scratch;
  scratch.reserve(stack_.size() + 8);
  for (int k = 0; k < Automaton::kTokenKinds; ++k) {
    const auto kind = static_cast<Automaton::Kind>(k);
    if (kind == Automaton::Kind::S_YYerror || kind == Automaton::Kind::S_YYUNDEF) continue;
    scratch.assign(stack_.begin(), stack_.end());
    if (Automaton::shift(scratch, kind)) expected_ |= std::uint64_t{1} << static_cast<unsigned>(lf::terminal_of(kind));
  }
}

PrefixAnalysis LfPrefixState::analysis() const {
  PrefixAnalysis analysis;
  analysis.viable = viable_;
  for (unsigned t = 0; t < kTerminalCount; ++t) {
    if (expected_ >> t & 1u) analysis.expected.push_back(static_cast<Terminal>(t));
  }
  return analysis;
}

}  // namespace nlbtc
