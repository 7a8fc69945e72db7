// Source text, locations and diagnostics shared by every pipeline stage.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace nlbtc {

// 1-based line and column; columns count bytes, as GCC does.
struct SourcePosition {
  int line = 1;
  int column = 1;
  friend bool operator==(const SourcePosition&, const SourcePosition&) = default;
};

// Half-open range [begin, end) inside one SourceFile.
struct SourceRange {
  SourcePosition begin;
  SourcePosition end;
  friend bool operator==(const SourceRange&, const SourceRange&) = default;
};

// A named buffer of text. Diagnostics quote its lines, so it must outlive them
// only until they are rendered.
class SourceFile {
 public:
  SourceFile(std::string name, std::string text);

  const std::string& name() const { return name_; }
  const std::string& text() const { return text_; }
  // The text of a 1-based line without its newline; empty when out of range.
  std::string_view line(int line_number) const;

 private:
  std::string name_;
  std::string text_;
  std::vector<std::size_t> line_starts_;
};

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  Severity severity = Severity::Error;
  SourceRange range;
  std::string message;
};

// Collects every diagnostic of a run; stages append and never stop at the first.
class DiagnosticList {
 public:
  void error(SourceRange range, std::string message);
  void warning(SourceRange range, std::string message);
  void note(SourceRange range, std::string message);

  const std::vector<Diagnostic>& all() const { return items_; }
  std::size_t error_count() const;
  bool has_errors() const { return error_count() > 0; }
  void clear() { items_.clear(); }

 private:
  std::vector<Diagnostic> items_;
};

// GCC style: "FILE:LINE:COL: error: MESSAGE", then the source line and a caret
// line ("^~~~" under the range). Each diagnostic ends with '\n'.
std::string render(const Diagnostic& diagnostic, const SourceFile& source);
std::string render_all(const DiagnosticList& diagnostics, const SourceFile& source);

}  // namespace nlbtc
