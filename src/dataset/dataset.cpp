#include "nlbtc/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <set>

namespace nlbtc {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

}  // namespace

// The published files mix double spaces and trailing blanks, and the model
// splits on spaces, so every LF and utterance is squeezed on the way in.
std::string squeeze_whitespace(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (is_space(c)) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

namespace {

std::size_t first_non_space(std::string_view text, std::size_t from) {
  while (from < text.size() && is_space(text[from])) ++from;
  return from;
}

SourceRange line_range(int line, std::size_t begin_col, std::size_t end_col) {
  return {{line, static_cast<int>(begin_col)}, {line, static_cast<int>(end_col)}};
}

// Splits a text into lines without copying; the last line may lack '\n'.
template <typename Fn>
void for_each_line(const std::string& text, Fn&& fn) {
  int line_number = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    fn(++line_number, line);
    begin = end + 1;
  }
}

}  // namespace

Corpus read_corpus(const SourceFile& source, DiagnosticList& diagnostics) {
  Corpus corpus;
  corpus.name = source.name();
  for_each_line(source.text(), [&](int line_number, std::string_view line) {
    if (squeeze_whitespace(line).empty()) return;
    Example example;
    example.line = line_number;
    std::size_t lf_begin = 0;
    std::size_t tab = line.find('\t');
    // Five published lines have their TAB inside the LF ("… degrees ( seq ( say
    // ( words lambda<TAB>( $0 …"): an utterance part that already holds " ("
    // means the LF began before the TAB, so split at the parenthesis instead.
    const bool tab_misplaced = tab != std::string_view::npos && line.substr(0, tab).find(" (") != std::string_view::npos;
    if (tab_misplaced) tab = std::string_view::npos;
    if (tab != std::string_view::npos) {
      example.utterance = squeeze_whitespace(line.substr(0, tab));
      lf_begin = first_non_space(line, tab + 1);
    } else {
      // The published data lost a few TABs; its LFs always start at the
      // first parenthesis that follows a space.
      const std::size_t paren = line.find(" (");
      if (paren == std::string_view::npos) {
        diagnostics.error(line_range(line_number, 1, line.size() + 1),
                          "expected \"utterance<TAB>logical form\", found no TAB and no \"(\" to split at; "
                          "line skipped");
        return;
      }
      example.utterance = squeeze_whitespace(line.substr(0, paren));
      lf_begin = paren + 1;
      example.tab_recovered = true;
      diagnostics.warning(line_range(line_number, lf_begin + 1, lf_begin + 2),
                          tab_misplaced ? "TAB stands inside the logical form; logical form taken to start here"
                                        : "line has no TAB; logical form taken to start here");
    }
    example.logical_form = squeeze_whitespace(line.substr(lf_begin));
    example.lf_column = static_cast<int>(lf_begin) + 1;
    if (example.utterance.empty()) {
      diagnostics.error(line_range(line_number, 1, 2), "empty utterance; line skipped");
      return;
    }
    if (example.logical_form.empty()) {
      diagnostics.error(line_range(line_number, lf_begin + 1, lf_begin + 2), "empty logical form; line skipped");
      return;
    }
    corpus.examples.push_back(std::move(example));
  });
  return corpus;
}

std::vector<Correction> read_corrections(const SourceFile& source, DiagnosticList& diagnostics) {
  std::vector<Correction> corrections;
  std::set<int> seen_lines;
  for_each_line(source.text(), [&](int line_number, std::string_view line) {
    const std::string squeezed = squeeze_whitespace(line);
    if (squeezed.empty() || squeezed.front() == '#') return;
    std::vector<std::string_view> fields;
    std::size_t begin = 0;
    while (true) {
      const std::size_t tab = line.find('\t', begin);
      fields.push_back(line.substr(begin, tab == std::string_view::npos ? std::string_view::npos : tab - begin));
      if (tab == std::string_view::npos) break;
      begin = tab + 1;
    }
    const SourceRange whole = line_range(line_number, 1, line.size() + 1);
    if (fields.size() != 4) {
      diagnostics.error(whole, "expected 4 TAB-separated fields (LINE, PUBLISHED LF, CORRECTED LF, REASON), found " +
                                   std::to_string(fields.size()));
      return;
    }
    Correction correction;
    correction.row_line = line_number;
    const std::string_view number = fields[0];
    const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), correction.line);
    if (ec != std::errc() || end != number.data() + number.size() || correction.line <= 0) {
      diagnostics.error(line_range(line_number, 1, number.size() + 1),
                        "expected a positive line number, found \"" + std::string(number) + "\"");
      return;
    }
    correction.published = squeeze_whitespace(fields[1]);
    correction.corrected = squeeze_whitespace(fields[2]);
    correction.reason = squeeze_whitespace(fields[3]);
    if (correction.reason.empty()) {
      diagnostics.error(whole, "correction of line " + std::to_string(correction.line) + " gives no reason");
      return;
    }
    if (!seen_lines.insert(correction.line).second) {
      diagnostics.error(whole, "line " + std::to_string(correction.line) + " is corrected twice");
      return;
    }
    corrections.push_back(std::move(correction));
  });
  return corrections;
}

int apply_corrections(Corpus& corpus, const std::vector<Correction>& corrections,
                      const SourceFile& corrections_source, DiagnosticList& diagnostics) {
  std::map<int, std::size_t> index_of_line;
  for (std::size_t i = 0; i < corpus.examples.size(); ++i) index_of_line[corpus.examples[i].line] = i;
  std::set<std::size_t> dropped;
  int applied = 0;
  for (const Correction& correction : corrections) {
    const SourceRange where = line_range(correction.row_line, 1, corrections_source.line(correction.row_line).size() + 1);
    const auto found = index_of_line.find(correction.line);
    if (found == index_of_line.end()) {
      diagnostics.error(where, "line " + std::to_string(correction.line) + " of " + corpus.name +
                                   " holds no example to correct");
      continue;
    }
    Example& example = corpus.examples[found->second];
    if (example.logical_form != correction.published) {
      diagnostics.error(where, "published LF of line " + std::to_string(correction.line) + " does not match: file has \"" +
                                   example.logical_form + "\"");
      continue;
    }
    if (correction.corrected == "DROP") {
      dropped.insert(found->second);
    } else {
      example.logical_form = correction.corrected;
    }
    ++applied;
  }
  if (!dropped.empty()) {
    std::vector<Example> kept;
    kept.reserve(corpus.examples.size() - dropped.size());
    for (std::size_t i = 0; i < corpus.examples.size(); ++i) {
      if (!dropped.contains(i)) kept.push_back(std::move(corpus.examples[i]));
    }
    corpus.examples = std::move(kept);
  }
  return applied;
}

}  // namespace nlbtc
