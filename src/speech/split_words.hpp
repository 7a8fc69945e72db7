// Private to nlbtc_speech_model: the whitespace-separated words of a text, shared by the number reader and the
// LM's training text (one definition, so a unity build sees one).
#pragma once

#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace nlbtc::speech::detail {

inline std::vector<std::string> split_words(std::string_view text) {
  std::vector<std::string> out;
  std::istringstream in{std::string(text)};
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace nlbtc::speech::detail
