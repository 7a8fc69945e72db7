#include "sexpr.hpp"

#include <charconv>
#include <cstddef>

namespace nlbtc::gen::detail {
namespace {

std::vector<std::string_view> tokens_of(std::string_view text) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) tokens.push_back(text.substr(start, i - start));
  }
  return tokens;
}

bool parse_at(const std::vector<std::string_view>& tokens, std::size_t& pos, Sexpr& out, int depth) {
  if (pos >= tokens.size() || depth > 64) return false;
  const std::string_view token = tokens[pos++];
  if (token == ")") return false;
  if (token != "(") {
    if (token.find_first_of("()") != std::string_view::npos) return false;
    out.is_list = false;
    out.atom = std::string(token);
    return true;
  }
  out.is_list = true;
  while (pos < tokens.size() && tokens[pos] != ")") {
    Sexpr child;
    if (!parse_at(tokens, pos, child, depth + 1)) return false;
    out.items.push_back(std::move(child));
  }
  if (pos >= tokens.size()) return false;
  ++pos;  // ")"
  return true;
}

}  // namespace

std::vector<std::string> split_words(std::string_view text) {
  std::vector<std::string> words;
  for (std::string_view token : tokens_of(text)) words.emplace_back(token);
  return words;
}

std::string join_words(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& word : words) {
    if (!out.empty()) out += ' ';
    out += word;
  }
  return out;
}

std::optional<Sexpr> parse_sexpr(std::string_view text) {
  const std::vector<std::string_view> tokens = tokens_of(text);
  std::size_t pos = 0;
  Sexpr root;
  if (!parse_at(tokens, pos, root, 0) || pos != tokens.size()) return std::nullopt;
  return root;
}

int placeholder_index(std::string_view token, char prefix) {
  if (token.size() < 2 || token.front() != prefix) return -1;
  int value = 0;
  const char* begin = token.data() + 1;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || value < 0 || (token.size() > 2 && token[1] == '0')) return -1;
  return value;
}

}  // namespace nlbtc::gen::detail
