// Small helpers shared by the grammar tests.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace nlbtc::test {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The decoder's view of an LF: tokens separated by whitespace.
inline std::vector<std::string> split_whitespace(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> tokens;
  for (std::string token; in >> token;) tokens.push_back(token);
  return tokens;
}

}  // namespace nlbtc::test
