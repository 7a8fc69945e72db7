#include "nlbtc/source.hpp"

#include <algorithm>
#include <map>

namespace nlbtc {

struct SourceFile::Contents {
  std::string name;
  std::string text;
  std::vector<std::size_t> line_starts;
};

namespace {

const std::string& empty_string() {
  static const std::string empty;
  return empty;
}

}  // namespace

SourceFile::SourceFile() = default;

SourceFile::SourceFile(std::string name, std::string text) {
  auto contents = std::make_shared<Contents>();
  contents->name = std::move(name);
  contents->text = std::move(text);
  contents->line_starts.push_back(0);
  for (std::size_t i = 0; i < contents->text.size(); ++i) {
    if (contents->text[i] == '\n') contents->line_starts.push_back(i + 1);
  }
  contents_ = std::move(contents);
}

const std::string& SourceFile::name() const { return contents_ ? contents_->name : empty_string(); }
const std::string& SourceFile::text() const { return contents_ ? contents_->text : empty_string(); }

std::string_view SourceFile::line(int line_number) const {
  if (!contents_) return {};
  const std::vector<std::size_t>& starts = contents_->line_starts;
  if (line_number < 1 || static_cast<std::size_t>(line_number) > starts.size()) return {};
  const std::string& text = contents_->text;
  const std::size_t begin = starts[static_cast<std::size_t>(line_number - 1)];
  std::size_t end = text.find('\n', begin);
  if (end == std::string::npos) end = text.size();
  if (end > begin && text[end - 1] == '\r') --end;
  return std::string_view(text).substr(begin, end - begin);
}

void DiagnosticList::error(SourceRange range, std::string message) { error(file_, range, std::move(message)); }
void DiagnosticList::warning(SourceRange range, std::string message) { warning(file_, range, std::move(message)); }
void DiagnosticList::note(SourceRange range, std::string message) { note(file_, range, std::move(message)); }

void DiagnosticList::error(const SourceFile& file, SourceRange range, std::string message) {
  items_.push_back({Severity::Error, range, std::move(message), file});
}
void DiagnosticList::warning(const SourceFile& file, SourceRange range, std::string message) {
  items_.push_back({Severity::Warning, range, std::move(message), file});
}
void DiagnosticList::note(const SourceFile& file, SourceRange range, std::string message) {
  items_.push_back({Severity::Note, range, std::move(message), file});
}

void DiagnosticList::add(Diagnostic diagnostic) {
  if (!diagnostic.file.known()) diagnostic.file = file_;
  items_.push_back(std::move(diagnostic));
}

void DiagnosticList::append(const DiagnosticList& other) {
  for (const Diagnostic& d : other.all()) add(d);
}

void DiagnosticList::order_by_line(std::size_t from) {
  if (from >= items_.size()) return;
  std::vector<std::vector<Diagnostic>> blocks;  // an error or warning, then its notes
  for (std::size_t k = from; k < items_.size(); ++k) {
    if (items_[k].severity != Severity::Note || blocks.empty()) blocks.emplace_back();
    blocks.back().push_back(std::move(items_[k]));
  }
  std::stable_sort(blocks.begin(), blocks.end(), [](const std::vector<Diagnostic>& a, const std::vector<Diagnostic>& b) {
    return a.front().range.begin.line < b.front().range.begin.line;
  });
  items_.resize(from);
  for (std::vector<Diagnostic>& block : blocks)
    for (Diagnostic& d : block) items_.push_back(std::move(d));
}

std::size_t DiagnosticList::error_count() const {
  return static_cast<std::size_t>(std::count_if(items_.begin(), items_.end(),
                                                [](const Diagnostic& d) { return d.severity == Severity::Error; }));
}

namespace {

// Length of the well-formed UTF-8 sequence at text[i] and its code point, or
// 0 when the bytes there are not one (stray continuation, overlong form,
// surrogate, beyond U+10FFFF, truncated).
std::size_t utf8_sequence(std::string_view text, std::size_t i, char32_t& code_point) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  char32_t min = 0;
  if (lead < 0x80) {
    code_point = lead;
    return 1;
  } else if ((lead & 0xE0) == 0xC0) {
    length = 2, min = 0x80, code_point = lead & 0x1F;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, min = 0x800, code_point = lead & 0x0F;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, min = 0x10000, code_point = lead & 0x07;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code_point = (code_point << 6) | (byte(i + k) & 0x3F);
  }
  if (code_point < min || code_point > 0x10FFFF || (code_point >= 0xD800 && code_point <= 0xDFFF)) return 0;
  return length;
}

// Code points a terminal may act on instead of showing: C0 and C1 controls,
// DEL, and the bidirectional overrides that reorder what is displayed.
bool must_escape(char32_t c) {
  return c < 0x20 || (c >= 0x7F && c <= 0x9F) || (c >= 0x202A && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069);
}

std::string escape(char32_t c, bool invalid_byte) {
  static constexpr char kHex[] = "0123456789abcdef";
  if (!invalid_byte) {
    if (c == '\t') return "\\t";
    if (c == '\n') return "\\n";
    if (c == '\r') return "\\r";
  }
  if (invalid_byte || c < 0x80) return {'\\', 'x', kHex[(c >> 4) & 0xF], kHex[c & 0xF]};
  std::string out = "\\u";
  for (int shift = 12; shift >= 0; shift -= 4) out += kHex[(c >> shift) & 0xF];
  return out;
}

// A source line as it is quoted: printable text, which display cells hold a
// tab, and the first cell of each byte, so the caret line can be drawn under
// the right characters whatever was escaped.
struct QuotedLine {
  std::string text;
  std::vector<bool> tab_cell;
  std::vector<std::size_t> cell_of_byte;  // one per byte, plus one for the end of the line
};

// Walks `text` code point by code point; `emit(bytes, shown)` receives each
// piece as it is to be shown.
template <typename Emit>
void for_each_shown(std::string_view text, bool keep_tabs, Emit emit) {
  std::size_t i = 0;
  while (i < text.size()) {
    char32_t c = 0;
    const std::size_t length = utf8_sequence(text, i, c);
    if (length == 0) {
      emit(std::size_t{1}, escape(static_cast<unsigned char>(text[i]), true), false);
      ++i;
      continue;
    }
    const bool tab = keep_tabs && c == '\t';
    if (must_escape(c) && !tab) {
      emit(length, escape(c, false), false);
    } else {
      emit(length, std::string(text.substr(i, length)), tab);
    }
    i += length;
  }
}

QuotedLine quote_line(std::string_view text) {
  QuotedLine line;
  std::size_t cells = 0;
  for_each_shown(text, true, [&](std::size_t bytes, const std::string& shown, bool tab) {
    // A printable code point takes one cell; an escape one per character.
    const std::size_t width = (shown.size() > 1 && shown[0] == '\\') ? shown.size() : 1;
    for (std::size_t b = 0; b < bytes; ++b) line.cell_of_byte.push_back(cells);
    for (std::size_t w = 0; w < width; ++w) line.tab_cell.push_back(tab);
    cells += width;
    line.text += shown;
  });
  line.cell_of_byte.push_back(cells);
  return line;
}

std::string caret_line(const QuotedLine& line, const SourceRange& range) {
  const std::size_t bytes = line.cell_of_byte.size() - 1;
  const auto cell_at = [&](int column) {
    return line.cell_of_byte[std::min(static_cast<std::size_t>(std::max(column, 1) - 1), bytes)];
  };
  const std::size_t begin = cell_at(range.begin.column);
  std::string caret;
  for (std::size_t c = 0; c < begin; ++c) caret += line.tab_cell[c] ? '\t' : ' ';
  caret += '^';
  // Under every cell of the range: an escape shown for one byte is underlined whole.
  if (range.end.line == range.begin.line) {
    const std::size_t end = cell_at(std::max(range.end.column, range.begin.column + 1));
    for (std::size_t c = begin + 1; c < end; ++c) caret += '~';
  }
  return caret;
}

const char* severity_word(Severity severity) {
  switch (severity) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
  }
  return "error";
}

std::string render_in(const Diagnostic& diagnostic, const SourceFile& source) {
  const SourceRange& r = diagnostic.range;
  const std::string name = source.known() ? printable(source.name()) : "<unknown>";
  const std::string what = std::string(severity_word(diagnostic.severity)) + ": " + printable(diagnostic.message) + "\n";
  if (r.begin.line <= 0) return name + ": " + what;  // about the whole file
  std::string out = name + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column) + ": " + what;
  const std::string_view text = source.line(r.begin.line);
  if (!text.empty()) {
    const QuotedLine line = quote_line(text);
    out += line.text;
    out += '\n';
    out += caret_line(line, r);
    out += '\n';
  }
  return out;
}

const SourceFile& file_of(const Diagnostic& diagnostic, const SourceFile& fallback) {
  return diagnostic.file.known() ? diagnostic.file : fallback;
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for_each_shown(text, false, [&](std::size_t, const std::string& shown, bool) { out += shown; });
  return out;
}

std::string render(const Diagnostic& diagnostic) { return render_in(diagnostic, diagnostic.file); }

std::string render(const Diagnostic& diagnostic, const SourceFile& source) {
  return render_in(diagnostic, file_of(diagnostic, source));
}

std::string render_all(const DiagnosticList& diagnostics, const RenderOptions& options) {
  return render_all(diagnostics, SourceFile(), options);
}

std::string render_all(const DiagnosticList& diagnostics, const SourceFile& source, const RenderOptions& options) {
  // Per file name (what the reader sees), in order of first appearance.
  struct Tally {
    std::size_t shown_errors = 0;
    std::size_t hidden_errors = 0;
    std::size_t hidden_warnings = 0;
  };
  std::vector<std::string> order;
  std::map<std::string, Tally> tallies;
  std::string out;
  bool parent_hidden = false;  // a note follows the error or warning it explains
  for (const Diagnostic& d : diagnostics.all()) {
    const SourceFile& file = file_of(d, source);
    if (d.severity == Severity::Note) {
      if (!parent_hidden) out += render_in(d, file);
      continue;
    }
    const auto [it, inserted] = tallies.try_emplace(file.name());
    if (inserted) order.push_back(file.name());
    Tally& tally = it->second;
    const bool full = options.max_errors_per_file != 0 && tally.shown_errors >= options.max_errors_per_file;
    parent_hidden = full;
    if (full) {
      ++(d.severity == Severity::Error ? tally.hidden_errors : tally.hidden_warnings);
      continue;
    }
    if (d.severity == Severity::Error) ++tally.shown_errors;
    out += render_in(d, file);
  }
  for (const std::string& name : order) {
    const Tally& tally = tallies[name];
    if (tally.hidden_errors == 0 && tally.hidden_warnings == 0) continue;
    out += "\u2026 and " + std::to_string(tally.hidden_errors) + " more error" + (tally.hidden_errors == 1 ? "" : "s");
    if (tally.hidden_warnings > 0) {
      out += " and " + std::to_string(tally.hidden_warnings) + " warning" + (tally.hidden_warnings == 1 ? "" : "s");
    }
    out += " in " + printable(name.empty() ? "<unknown>" : name) + "\n";
  }
  return out;
}

}  // namespace nlbtc
