// classify_lf_token mirrors the scanner rules of grammar/lf.l for one
// whitespace-free token; tests/grammar/lexer_test.cpp checks both agree.
#include "nlbtc/lf_tokens.hpp"

#include <algorithm>
#include <charconv>

namespace nlbtc {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_identifier_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_identifier_char(char c) { return is_identifier_start(c) || is_digit(c); }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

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

std::optional<int> indexed(std::string_view token, char letter) {
  if (token.size() < 2 || token.front() != letter || !all_digits(token.substr(1))) return std::nullopt;
  int k = 0;
  const auto [end, status] = std::from_chars(token.data() + 1, token.data() + token.size(), k);
  if (status != std::errc{} || end != token.data() + token.size()) return std::nullopt;
  return k;
}

std::string indexed_token(char letter, int k) { return std::string(1, letter) + std::to_string(k); }

}  // namespace

Terminal classify_lf_token(std::string_view token) {
  if (token.empty()) return Terminal::Invalid;
  if (token == "(") return Terminal::LParen;
  if (token == ")") return Terminal::RParen;
  if (const auto terminal = lf::keyword(token)) return *terminal;
  const char first = token.front();
  if (first == 's' && all_digits(token.substr(1))) return Terminal::Placeholder;
  if (first == '$') return all_digits(token.substr(1)) ? Terminal::LambdaVar : Terminal::Invalid;
  if (is_identifier_start(first)) {
    return std::all_of(token.begin(), token.end(), is_identifier_char) ? Terminal::Identifier : Terminal::Invalid;
  }
  if (first == '"') return is_string_literal(token) ? Terminal::String : Terminal::Invalid;
  return classify_number(token);
}

namespace lf {

Terminal control_terminal(const ControlNodeSpec& spec) {
  return static_cast<Terminal>(static_cast<std::size_t>(Terminal::FirstControl) +
                               static_cast<std::size_t>(&spec - kControlNodes.data()));
}

const ControlNodeSpec* control_node(Terminal terminal) {
  const auto t = static_cast<std::size_t>(terminal);
  const auto first = static_cast<std::size_t>(Terminal::FirstControl);
  return t >= first && t < kTerminalCount ? &kControlNodes[t - first] : nullptr;
}

std::optional<Terminal> keyword(std::string_view token) {
  for (const Keyword& k : kKeywords) {
    if (token == k.spelling) return k.terminal;
  }
  if (const ControlNodeSpec* spec = find_control_node(token)) return control_terminal(*spec);
  return std::nullopt;
}

std::string_view spelling(Terminal terminal) {
  if (terminal == Terminal::LParen) return "(";
  if (terminal == Terminal::RParen) return ")";
  if (const ControlNodeSpec* spec = control_node(terminal)) return spec->keyword;
  for (const Keyword& k : kKeywords) {
    if (k.terminal == terminal) return k.spelling;
  }
  return {};
}

std::optional<int> parse_placeholder(std::string_view token) { return indexed(token, 's'); }
std::optional<int> parse_lambda_var(std::string_view token) { return indexed(token, '$'); }
std::optional<int> parse_routine(std::string_view token) { return indexed(token, 'r'); }
std::string placeholder_token(int k) { return indexed_token('s', k); }
std::string lambda_var_token(int k) { return indexed_token('$', k); }
std::string routine_token(int k) { return indexed_token('r', k); }

std::optional<long long> parse_count(std::string_view spelling) {
  if (!spelling.empty() && spelling.front() == '+') spelling.remove_prefix(1);
  long long value = 0;
  const auto [end, status] = std::from_chars(spelling.data(), spelling.data() + spelling.size(), value);
  if (status != std::errc{} || end != spelling.data() + spelling.size()) return std::nullopt;
  return value;
}

std::vector<std::string> split_lf_tokens(std::string_view text) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !is_space(text[i])) ++i;
    if (i > start) tokens.emplace_back(text.substr(start, i - start));
  }
  return tokens;
}

std::string join_lf_tokens(std::span<const std::string> tokens) {
  std::string out;
  for (const std::string& token : tokens) {
    if (!out.empty()) out += ' ';
    out += token;
  }
  return out;
}

}  // namespace lf
}  // namespace nlbtc
