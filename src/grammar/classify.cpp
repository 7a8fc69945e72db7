// classify_lf_token mirrors the scanner rules of grammar/lf.l for one
// whitespace-free token; tests/grammar/lexer_test.cpp checks both agree.
#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

#include "nlbtc/parser.hpp"

namespace nlbtc {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_identifier_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_identifier_char(char c) { return is_identifier_start(c) || is_digit(c); }

bool all_digits(std::string_view text) { return !text.empty() && std::all_of(text.begin(), text.end(), is_digit); }

bool is_string_literal(std::string_view token) {
  if (token.size() < 2 || token.front() != '"' || token.back() != '"') return false;
  for (std::size_t i = 1; i + 1 < token.size(); ++i) {
    const char c = token[i];
    if (c == '\n' || c == '"') return false;
    if (c == '\\') {
      const char escaped = token[++i];
      if (i + 1 >= token.size() || (escaped != '"' && escaped != '\\')) return false;
    }
  }
  return true;
}

Terminal classify_number(std::string_view token) {
  if (!token.empty() && (token.front() == '+' || token.front() == '-')) token.remove_prefix(1);
  if (all_digits(token)) return Terminal::Integer;
  const std::size_t dot = token.find('.');
  if (dot == std::string_view::npos) return Terminal::Invalid;
  const std::string_view whole = token.substr(0, dot);
  const std::string_view fraction = token.substr(dot + 1);
  if ((whole.empty() || all_digits(whole)) && all_digits(fraction)) return Terminal::Decimal;
  return Terminal::Invalid;
}

}  // namespace

Terminal classify_lf_token(std::string_view token) {
  static constexpr std::array<std::pair<std::string_view, Terminal>, 9> kFixed{{
      {"(", Terminal::LParen},
      {")", Terminal::RParen},
      {"seq", Terminal::Seq},
      {"fallback", Terminal::Fallback},
      {"repeat", Terminal::Repeat},
      {"retry", Terminal::Retry},
      {"subtree", Terminal::SubTree},
      {"run", Terminal::Run},
      {"lambda", Terminal::Lambda},
  }};
  if (token.empty()) return Terminal::Invalid;
  for (const auto& [spelling, terminal] : kFixed) {
    if (token == spelling) return terminal;
  }
  const char first = token.front();
  if (first == 's' && all_digits(token.substr(1))) return Terminal::Placeholder;
  if (first == '$') return all_digits(token.substr(1)) ? Terminal::LambdaVar : Terminal::Invalid;
  if (is_identifier_start(first)) {
    return std::all_of(token.begin(), token.end(), is_identifier_char) ? Terminal::Identifier : Terminal::Invalid;
  }
  if (first == '"') return is_string_literal(token) ? Terminal::String : Terminal::Invalid;
  return classify_number(token);
}

}  // namespace nlbtc
