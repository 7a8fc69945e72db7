#include "sexpr.hpp"

#include <cstddef>

#include "nlbtc/lf_tokens.hpp"

namespace nlbtc::gen::detail {
namespace {

bool parse_at(const std::vector<std::string>& tokens, std::size_t& pos, Sexpr& out, int depth) {
  if (pos >= tokens.size() || depth > 64) return false;
  const std::string& token = tokens[pos++];
  if (token == ")") return false;
  if (token != "(") {
    if (token.find_first_of("()") != std::string::npos) return false;
    out.is_list = false;
    out.atom = token;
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

std::vector<std::string> split_words(std::string_view text) { return lf::split_lf_tokens(text); }

std::string join_words(const std::vector<std::string>& words) { return lf::join_lf_tokens(words); }

std::optional<Sexpr> parse_sexpr(std::string_view text) {
  const std::vector<std::string> tokens = lf::split_lf_tokens(text);
  std::size_t pos = 0;
  Sexpr root;
  if (!parse_at(tokens, pos, root, 0) || pos != tokens.size()) return std::nullopt;
  return root;
}

int placeholder_index(std::string_view token, char prefix) {
  // The grammar's own reading, so "s01" is placeholder 1 here as in the parser.
  if (prefix == '$') return lf::parse_lambda_var(token).value_or(-1);
  if (prefix == 's') return lf::parse_placeholder(token).value_or(-1);
  return -1;
}

}  // namespace nlbtc::gen::detail
