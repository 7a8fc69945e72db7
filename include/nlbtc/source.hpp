// Source text, locations and diagnostics shared by every pipeline stage.
#pragma once

#include <cstddef>
#include <memory>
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

// A named, immutable buffer of text. Copies share the text (a copy costs one
// reference count), so every diagnostic can keep the file it points into and
// be rendered long after the stage that found it has returned.
class SourceFile {
 public:
  SourceFile();  // no file: what a diagnostic reported without one carries
  SourceFile(std::string name, std::string text);

  const std::string& name() const;
  const std::string& text() const;
  // The text of a 1-based line without its newline; empty when out of range.
  std::string_view line(int line_number) const;
  // False only for a default-constructed SourceFile.
  bool known() const { return contents_ != nullptr; }

 private:
  struct Contents;
  std::shared_ptr<const Contents> contents_;
};

enum class Severity { Error, Warning, Note };

// A note belongs to the error or warning before it in its list and may point
// into another file than that diagnostic (e.g. into the logical form decoded
// from a command).
struct Diagnostic {
  Severity severity = Severity::Error;
  SourceRange range;
  std::string message;
  SourceFile file{};  // where `range` points; known() is false if the reporter named none
};

// Collects every diagnostic of a run; stages append and never stop at the first.
//
// Each diagnostic knows its file. The two-argument error/warning/note put it in
// the list's file -- the one given to the constructor or set_file(), which is
// how a caller says "this stage is reading FILE" once instead of at every
// report; the three-argument forms name the file explicitly.
class DiagnosticList {
 public:
  DiagnosticList() = default;
  explicit DiagnosticList(SourceFile file) : file_(std::move(file)) {}

  const SourceFile& file() const { return file_; }
  void set_file(SourceFile file) { file_ = std::move(file); }

  void error(SourceRange range, std::string message);
  void warning(SourceRange range, std::string message);
  void note(SourceRange range, std::string message);
  void error(const SourceFile& file, SourceRange range, std::string message);
  void warning(const SourceFile& file, SourceRange range, std::string message);
  void note(const SourceFile& file, SourceRange range, std::string message);
  // Appends `diagnostic`; one without a file gets this list's file.
  void add(Diagnostic diagnostic);
  // Appends every diagnostic of `other` in order (see add()).
  void append(const DiagnosticList& other);

  // Puts the diagnostics from index `from` on in order of the line they are
  // about (stable: one line's keep the order they were reported in), each note
  // staying after the error or warning it belongs to. A stage that reports in
  // passes over a whole file uses it so the reader sees line 1's errors first.
  void order_by_line(std::size_t from = 0);

  const std::vector<Diagnostic>& all() const { return items_; }
  std::size_t error_count() const;
  bool has_errors() const { return error_count() > 0; }
  void clear() { items_.clear(); }

 private:
  SourceFile file_;
  std::vector<Diagnostic> items_;
};

// `text` with every control character (and invalid UTF-8 byte) written as an
// escape -- \t \n \r \x07 \x1b \u0085 ... -- so echoing user input can never
// drive the terminal. Backslashes and printable UTF-8 are left as they are.
std::string printable(std::string_view text);

struct RenderOptions {
  // Errors shown per file; the rest are counted in one closing line
  // ("… and N more errors in FILE"). 0: no limit.
  std::size_t max_errors_per_file = 20;
};

// GCC style: "FILE:LINE:COL: error: MESSAGE", then the source line and a caret
// line ("^~~~" under the range); notes print as "FILE:LINE:COL: note: ..." at
// their own location; a range on line 0 is about the whole file ("FILE: error:
// MESSAGE", nothing quoted). Messages and quoted lines are printable() (tabs in a
// quoted line stay, so the caret line can repeat them and stay aligned). Each
// diagnostic ends with '\n'.
std::string render(const Diagnostic& diagnostic);
std::string render_all(const DiagnosticList& diagnostics, const RenderOptions& options = {});

// The same, for diagnostics that do not know their file: they are taken to be
// in `source` (diagnostics that know theirs still use it).
std::string render(const Diagnostic& diagnostic, const SourceFile& source);
std::string render_all(const DiagnosticList& diagnostics, const SourceFile& source, const RenderOptions& options = {});

}  // namespace nlbtc
