// Token helpers that recombination and rare-word slots share. Internal header.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nlbtc::nn::detail {

inline std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

// "s0", "co1": an anonymized entity, typed by its letters.
inline std::optional<std::string> entity_type(std::string_view token) {
  std::size_t letters = 0;
  while (letters < token.size() && token[letters] >= 'a' && token[letters] <= 'z') ++letters;
  if (letters == 0 || letters == token.size()) return std::nullopt;
  for (std::size_t i = letters; i < token.size(); ++i)
    if (token[i] < '0' || token[i] > '9') return std::nullopt;
  return std::string(token.substr(0, letters));
}

}  // namespace nlbtc::nn::detail
