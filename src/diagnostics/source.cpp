#include "nlbtc/source.hpp"

#include <algorithm>

namespace nlbtc {

SourceFile::SourceFile(std::string name, std::string text) : name_(std::move(name)), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

std::string_view SourceFile::line(int line_number) const {
  if (line_number < 1 || static_cast<std::size_t>(line_number) > line_starts_.size()) return {};
  const std::size_t begin = line_starts_[static_cast<std::size_t>(line_number - 1)];
  std::size_t end = text_.find('\n', begin);
  if (end == std::string::npos) end = text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;
  return std::string_view(text_).substr(begin, end - begin);
}

void DiagnosticList::error(SourceRange range, std::string message) {
  items_.push_back({Severity::Error, range, std::move(message)});
}
void DiagnosticList::warning(SourceRange range, std::string message) {
  items_.push_back({Severity::Warning, range, std::move(message)});
}
void DiagnosticList::note(SourceRange range, std::string message) {
  items_.push_back({Severity::Note, range, std::move(message)});
}

std::size_t DiagnosticList::error_count() const {
  return static_cast<std::size_t>(std::count_if(items_.begin(), items_.end(),
                                                [](const Diagnostic& d) { return d.severity == Severity::Error; }));
}

namespace {

const char* severity_word(Severity severity) {
  switch (severity) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
  }
  return "error";
}

// The caret line repeats the source line's tabs so the caret stays under the
// right character whatever the terminal's tab width.
std::string caret_line(std::string_view text, const SourceRange& range) {
  std::string caret;
  const auto begin_col = static_cast<std::size_t>(std::max(range.begin.column, 1));
  for (std::size_t i = 1; i < begin_col; ++i) {
    caret += (i - 1 < text.size() && text[i - 1] == '\t') ? '\t' : ' ';
  }
  caret += '^';
  if (range.end.line == range.begin.line && range.end.column > range.begin.column + 1) {
    const auto end_col = std::min(static_cast<std::size_t>(range.end.column), text.size() + 1);
    for (std::size_t i = begin_col + 1; i < end_col; ++i) caret += '~';
  }
  return caret;
}

}  // namespace

std::string render(const Diagnostic& diagnostic, const SourceFile& source) {
  const SourceRange& r = diagnostic.range;
  std::string out = source.name() + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column) +
                    ": " + severity_word(diagnostic.severity) + ": " + diagnostic.message + "\n";
  const std::string_view text = source.line(r.begin.line);
  if (!text.empty()) {
    out.append(text);
    out += '\n';
    out += caret_line(text, r);
    out += '\n';
  }
  return out;
}

std::string render_all(const DiagnosticList& diagnostics, const SourceFile& source) {
  std::string out;
  for (const Diagnostic& d : diagnostics.all()) out += render(d, source);
  return out;
}

}  // namespace nlbtc
