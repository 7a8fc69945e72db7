#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "commands.hpp"
#include "nlbtc/dataset.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"

namespace nlbtc::cli {

void add_check_command(CLI::App& app, CheckCommand& command) {
  CLI::App* check = app.add_subcommand("check", "lint a dataset of utterance<TAB>logical form lines");
  check->add_option("file", command.input, "the dataset (TSV)")->required();
  add_schema_option(*check, command.schema);
  check->add_option("--corrections", command.corrections, "apply a corrections file before checking");
}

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

int run_check(const CheckCommand& command) {
  std::string text;
  std::string corrections_text;
  try {
    text = read_file(command.input);
    if (!command.corrections.empty()) corrections_text = read_file(command.corrections);
  } catch (const IoError& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return kExitUsage;
  }
  CompilerOptions options;
  options.schema_path = command.schema;
  options.load_model = false;
  const std::optional<Compiler> compiler = load_compiler(options);
  if (!compiler) return kExitUsage;
  const Schema& schema = compiler->schema();

  const SourceFile source(command.input, std::move(text));
  DiagnosticList diagnostics(source);  // every finding, printed once at the end
  Corpus corpus = read_corpus(source, diagnostics);
  const std::size_t unusable = diagnostics.error_count();
  const std::size_t tab_damaged = diagnostics.all().size() - unusable;

  const SourceFile corrections_source(command.corrections, std::move(corrections_text));
  std::map<int, Correction> correction_of_line;
  if (!command.corrections.empty()) {
    DiagnosticList correction_diagnostics(corrections_source);
    const std::vector<Correction> corrections = read_corrections(corrections_source, correction_diagnostics);
    const int applied = apply_corrections(corpus, corrections, corrections_source, correction_diagnostics);
    diagnostics.append(correction_diagnostics);
    if (correction_diagnostics.has_errors()) {
      std::cerr << render_all(diagnostics);
      return kExitInputErrors;
    }
    for (const Correction& correction : corrections) correction_of_line[correction.line] = correction;
    std::cout << command.corrections << ": " << applied << " correction(s) applied\n";
  }

  std::size_t malformed = 0;
  std::size_t off_schema = 0;
  std::size_t with_warnings = 0;
  for (const Example& example : corpus.examples) {
    const std::string_view published = source.line(example.line).substr(static_cast<std::size_t>(example.lf_column - 1));
    const SourceRange published_range{{example.line, example.lf_column},
                                      {example.line, example.lf_column + static_cast<int>(published.size())}};
    // Each LF is parsed where it stands: a published one in the dataset, a
    // corrected one in its row of the corrections file.
    const bool corrected = squeeze_whitespace(published) != example.logical_form;
    const LfInFile lf = corrected ? corrected_lf(example, correction_of_line, corrections_source)
                                  : LfInFile{source, std::string(published), published_range.begin};
    DiagnosticList findings(lf.file);
    if (!corrected) check_whitespace_tokens(example, published, findings);
    const ast::Program program = parse_lf(SourceFile(lf.file.name(), lf.text), findings, ParseOptions{lf.start});
    if (findings.has_errors()) {
      ++malformed;
    } else {
      validate(program, schema, findings);
      if (findings.has_errors()) ++off_schema;
      else if (!findings.all().empty()) ++with_warnings;
    }
    for (const Diagnostic& d : findings.all()) {
      diagnostics.add(d);
      if (corrected && d.severity != Severity::Note) {
        diagnostics.note(source, published_range, "in the correction of this line's logical form");
      }
    }
  }
  std::cerr << render_all(diagnostics);
  std::cout << command.input << ": " << corpus.examples.size() << " example(s); " << malformed << " malformed, "
            << off_schema << " off-schema, " << with_warnings << " with warnings, " << tab_damaged
            << " TAB-damaged line(s) recovered, " << unusable << " unusable line(s)\n";
  return (malformed + off_schema + unusable) > 0 ? kExitInputErrors : kExitOk;
}

}  // namespace nlbtc::cli
