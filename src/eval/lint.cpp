// `nlbtc check`: every LF of a dataset parsed where it stands and validated.
#include <map>

#include "nlbtc/eval.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"

namespace nlbtc::eval {
namespace {

// The model splits LFs on spaces, so "(s0" is one unknown token to it even
// though the compiler's lexer would accept it.
void check_whitespace_tokens(const Example& example, std::string_view raw_lf, DiagnosticList& diagnostics) {
  std::size_t i = 0;
  while (i < raw_lf.size()) {
    while (i < raw_lf.size() && (raw_lf[i] == ' ' || raw_lf[i] == '\t')) ++i;
    std::size_t end = i;
    while (end < raw_lf.size() && raw_lf[end] != ' ' && raw_lf[end] != '\t') ++end;
    const std::string_view token = raw_lf.substr(i, end - i);
    if (token.size() > 1 && token.find_first_of("()") != std::string_view::npos && token.front() != '"') {
      const int column = example.lf_column + static_cast<int>(i);
      diagnostics.error({{example.line, column}, {example.line, column + static_cast<int>(token.size())}},
                        "token \"" + std::string(token) +
                            "\" is not separated by spaces; dataset LFs are split on whitespace");
    }
    i = end;
  }
}

// A logical form and where it stands: the file, and the position of its first character.
struct LfInFile {
  SourceFile file;
  std::string text;
  SourcePosition start;
};

// The corrected LF of `example` as it is written in the CORRECTED LF column
// of its row, so its diagnostics point there with a caret. (When the column
// holds it with other spacing, the normalised LF stands alone.)
LfInFile corrected_lf(const Example& example, const std::map<int, Correction>& correction_of_line,
                      const SourceFile& corrections_source) {
  const auto found = correction_of_line.find(example.line);
  if (found != correction_of_line.end()) {
    const int row = found->second.row_line;
    const std::string_view text = corrections_source.line(row);
    const std::size_t first_tab = text.find('\t');
    const std::size_t second_tab = first_tab == std::string_view::npos ? first_tab : text.find('\t', first_tab + 1);
    if (second_tab != std::string_view::npos) {
      const std::size_t begin = second_tab + 1;
      const std::string_view field = text.substr(begin, text.find('\t', begin) - begin);
      if (squeeze_whitespace(field) == example.logical_form) {
        return {corrections_source, std::string(field), {row, static_cast<int>(begin) + 1}};
      }
    }
  }
  const std::string name = "<corrected logical form of " + corrections_source.name() + ":" +
                           std::to_string(found == correction_of_line.end() ? 0 : found->second.row_line) + ">";
  return {SourceFile(name, example.logical_form), example.logical_form, {1, 1}};
}

}  // namespace

Corpus read_corrected_corpus(const SourceFile& corpus_source, const SourceFile* corrections_source,
                             DiagnosticList& diagnostics, int* applied) {
  DiagnosticList corpus_diagnostics(corpus_source);
  Corpus corpus = read_corpus(corpus_source, corpus_diagnostics);
  diagnostics.append(corpus_diagnostics);
  if (corrections_source != nullptr) {
    DiagnosticList correction_diagnostics(*corrections_source);
    const std::vector<Correction> corrections = read_corrections(*corrections_source, correction_diagnostics);
    const int count = apply_corrections(corpus, corrections, *corrections_source, correction_diagnostics);
    if (applied != nullptr) *applied = count;
    diagnostics.append(correction_diagnostics);
  }
  return corpus;
}

LintReport lint_corpus(const SourceFile& source, const SourceFile* corrections_source, const Schema& schema,
                       DiagnosticList& diagnostics) {
  LintReport report;
  DiagnosticList load(source);
  Corpus corpus = read_corpus(source, load);
  report.unusable = load.error_count();
  report.tab_damaged = load.all().size() - report.unusable;
  diagnostics.append(load);

  std::map<int, Correction> correction_of_line;
  if (corrections_source != nullptr) {
    DiagnosticList correction_diagnostics(*corrections_source);
    const std::vector<Correction> corrections = read_corrections(*corrections_source, correction_diagnostics);
    report.corrections_applied = apply_corrections(corpus, corrections, *corrections_source, correction_diagnostics);
    diagnostics.append(correction_diagnostics);
    if (correction_diagnostics.has_errors()) {
      report.corrections_failed = true;
      return report;
    }
    for (const Correction& correction : corrections) correction_of_line[correction.line] = correction;
  }

  report.examples = corpus.examples.size();
  for (const Example& example : corpus.examples) {
    const std::string_view published = source.line(example.line).substr(static_cast<std::size_t>(example.lf_column - 1));
    const SourceRange published_range{{example.line, example.lf_column},
                                      {example.line, example.lf_column + static_cast<int>(published.size())}};
    // Each LF is parsed where it stands: a published one in the dataset, a
    // corrected one in its row of the corrections file.
    const bool corrected = squeeze_whitespace(published) != example.logical_form;
    const LfInFile lf =
        !corrected            ? LfInFile{source, std::string(published), published_range.begin}
        : corrections_source  ? corrected_lf(example, correction_of_line, *corrections_source)
                              : LfInFile{SourceFile("<logical form of " + source.name() + ":" +
                                                        std::to_string(example.line) + ">",
                                                    example.logical_form),
                                         example.logical_form,
                                         {1, 1}};
    DiagnosticList findings(lf.file);
    if (!corrected) check_whitespace_tokens(example, published, findings);
    const ast::Program program = parse_lf(SourceFile(lf.file.name(), lf.text), findings, ParseOptions{lf.start});
    if (findings.has_errors()) {
      ++report.malformed;
    } else {
      validate(program, schema, findings);
      if (findings.has_errors()) ++report.off_schema;
      else if (!findings.all().empty()) ++report.with_warnings;
    }
    for (const Diagnostic& d : findings.all()) {
      diagnostics.add(d);
      if (corrected && d.severity != Severity::Note) {
        diagnostics.note(source, published_range, "in the correction of this line's logical form");
      }
    }
  }
  return report;
}

std::string format_lint_summary(const std::string& corpus_name, const LintReport& r) {
  return corpus_name + ": " + std::to_string(r.examples) + " example(s); " + std::to_string(r.malformed) +
         " malformed, " + std::to_string(r.off_schema) + " off-schema, " + std::to_string(r.with_warnings) +
         " with warnings, " + std::to_string(r.tab_damaged) + " TAB-damaged line(s) recovered, " +
         std::to_string(r.unusable) + " unusable line(s)\n";
}

}  // namespace nlbtc::eval
