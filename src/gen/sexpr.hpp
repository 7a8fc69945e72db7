// Word helpers and a minimal reader for the whitespace-tokenised s-expressions of LFs. The
// generator only needs to take seed LFs apart and count combinations; it must
// not depend on the full Bison grammar, which validates the output instead.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nlbtc::gen::detail {

struct Sexpr {
  bool is_list = false;
  std::string atom;          // when !is_list
  std::vector<Sexpr> items;  // when is_list

  bool is_atom(std::string_view text) const { return !is_list && atom == text; }
};

// nullopt unless `text` is exactly one well-formed expression whose parentheses
// are separate tokens ("(s0" is rejected, as the seed noise needs).
std::optional<Sexpr> parse_sexpr(std::string_view text);

// Words of a space-separated text (utterances and LFs are squeezed already).
std::vector<std::string> split_words(std::string_view text);
std::string join_words(const std::vector<std::string>& words);

// k of "$k" (prefix '$') or "s<k>" (prefix 's') as the grammar reads it
// (lf_tokens.hpp: "s01" is 1); -1 for anything else.
int placeholder_index(std::string_view token, char prefix);

}  // namespace nlbtc::gen::detail
