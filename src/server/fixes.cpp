// Did-you-mean hints turned into edits the page offers as buttons. The stages
// say their suggestion in the message; this reads it back and finds the
// wrong word on the diagnostic's line, so a fix is offered only where the
// word really is.
#include <cctype>
#include <regex>

#include "server_internal.hpp"

namespace nlbtc::server {
namespace {

bool word_byte(char c) {
  const auto u = static_cast<unsigned char>(c);
  return std::isalnum(u) || c == '_' || u >= 0x80;
}

// Byte offset of `word` on `line` as a whole word, the first at or after
// `from` (else the first anywhere); npos when it is not there.
std::size_t find_word(std::string_view line, std::string_view word, std::size_t from) {
  if (word.empty()) return std::string_view::npos;
  std::size_t first = std::string_view::npos;
  for (std::size_t at = line.find(word); at != std::string_view::npos; at = line.find(word, at + 1)) {
    const bool starts = at == 0 || !word_byte(line[at - 1]);
    const bool ends = at + word.size() == line.size() || !word_byte(line[at + word.size()]);
    if (!starts || !ends) continue;
    if (at >= from) return at;
    if (first == std::string_view::npos) first = at;
  }
  return first;
}

void add_word_fix(std::vector<Fix>& fixes, const Diagnostic& d, std::string_view line, const std::string& wrong,
                  const std::string& right) {
  const std::size_t from = d.range.begin.column > 0 ? static_cast<std::size_t>(d.range.begin.column - 1) : 0;
  const std::size_t at = find_word(line, wrong, from);
  if (at == std::string_view::npos || wrong == right) return;
  fixes.push_back(Fix{d.range.begin.line, static_cast<int>(at) + 1, static_cast<int>(at + wrong.size()) + 1, right,
                      wrong + " \u2192 " + right});
}

}  // namespace

std::vector<Fix> suggested_fixes(const Diagnostic& d, std::string_view line) {
  std::vector<Fix> fixes;
  if (d.range.begin.line <= 0 || line.empty()) return fixes;
  static const std::regex pairs_hint(R"re(did you mean ((?:"[^"]+" -> "[^"]+"(?:, )?)+)\?)re");
  static const std::regex pair(R"re("([^"]+)" -> "([^"]+)")re");
  static const std::regex single_hint(R"re(did you mean "([^"]+)"\?)re");
  static const std::regex read_as(R"re(^read "([^"]+)" as "([^"]+)"$)re");
  std::smatch match;
  if (std::regex_search(d.message, match, pairs_hint)) {
    const std::string list = match[1];
    for (auto it = std::sregex_iterator(list.begin(), list.end(), pair); it != std::sregex_iterator(); ++it)
      add_word_fix(fixes, d, line, (*it)[1], (*it)[2]);
  } else if (std::regex_search(d.message, match, read_as)) {
    add_word_fix(fixes, d, line, match[1], match[2]);
  } else if (std::regex_search(d.message, match, single_hint)) {
    // "unknown action "mvoe"; did you mean "move"?": the range is the wrong word.
    const SourceRange& r = d.range;
    if (r.end.line == r.begin.line && r.end.column > r.begin.column &&
        static_cast<std::size_t>(r.end.column - 1) <= line.size()) {
      const std::string wrong(line.substr(r.begin.column - 1, r.end.column - r.begin.column));
      if (wrong != match[1].str())
        fixes.push_back(Fix{r.begin.line, r.begin.column, r.end.column, match[1], wrong + " \u2192 " + match[1].str()});
    }
  }
  return fixes;
}

}  // namespace nlbtc::server
