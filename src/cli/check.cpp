#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/dataset.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "program_output.hpp"

namespace nlbtc::cli {

void add_check_command(CLI::App& app, CheckCommand& command) {
  CLI::App* check = app.add_subcommand("check", "lint a dataset of utterance<TAB>logical form lines");
  check->add_option("file", command.input, "the dataset (TSV)")->required();
  check->add_option("--schema", command.schema, "action schema (default: the robot schema)");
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

}  // namespace

int run_check(const CheckCommand& command, const std::string& argv0) {
  std::string text;
  std::string corrections_text;
  try {
    text = read_file(command.input);
    if (!command.corrections.empty()) corrections_text = read_file(command.corrections);
  } catch (const IoError& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return kExitUsage;
  }
  const std::optional<Schema> schema = load_schema_file(command.schema, argv0);
  if (!schema) return kExitUsage;

  SourceFile source(command.input, std::move(text));
  DiagnosticList load_diagnostics;
  Corpus corpus = read_corpus(source, load_diagnostics);
  const std::size_t unusable = load_diagnostics.error_count();
  const std::size_t without_tab = load_diagnostics.all().size() - unusable;
  std::cerr << render_all(load_diagnostics, source);

  if (!command.corrections.empty()) {
    SourceFile corrections_source(command.corrections, std::move(corrections_text));
    DiagnosticList correction_diagnostics;
    const auto corrections = read_corrections(corrections_source, correction_diagnostics);
    const int applied = apply_corrections(corpus, corrections, corrections_source, correction_diagnostics);
    std::cerr << render_all(correction_diagnostics, corrections_source);
    if (correction_diagnostics.has_errors()) return kExitInputErrors;
    std::cout << command.corrections << ": " << applied << " correction(s) applied\n";
  }

  std::size_t malformed = 0;
  std::size_t off_schema = 0;
  std::size_t with_warnings = 0;
  for (const Example& example : corpus.examples) {
    // A corrected LF no longer matches the file's text, so its diagnostics can
    // only name the line; a published LF is parsed where it stands in the file.
    const std::string raw_lf(source.line(example.line).substr(static_cast<std::size_t>(example.lf_column - 1)));
    const bool corrected = squeeze_whitespace(raw_lf) != example.logical_form;
    const std::string lf = corrected ? example.logical_form : raw_lf;
    const SourcePosition start = corrected ? SourcePosition{example.line, 1} : SourcePosition{example.line, example.lf_column};

    DiagnosticList diagnostics;
    SourceFile lf_source(command.input, lf);
    if (!corrected) check_whitespace_tokens(example, raw_lf, diagnostics);
    const ast::Program program = parse_lf(lf_source, diagnostics, ParseOptions{start});
    const bool syntax_ok = !diagnostics.has_errors();
    if (syntax_ok) {
      validate(program, *schema, diagnostics);
      if (diagnostics.has_errors()) ++off_schema;
      else if (!diagnostics.all().empty()) ++with_warnings;
    } else {
      ++malformed;
    }
    if (corrected) {
      for (const Diagnostic& d : diagnostics.all()) {
        std::cerr << command.input << ":" << example.line << ": " << (d.severity == Severity::Error ? "error" : "warning")
                  << ": in corrected LF: " << d.message << "\n";
      }
    } else {
      std::cerr << render_all(diagnostics, source);
    }
  }
  std::cout << command.input << ": " << corpus.examples.size() << " example(s); " << malformed << " malformed, "
            << off_schema << " off-schema, " << with_warnings << " with warnings, " << without_tab << " without TAB, " << unusable << " unusable\n";
  return (malformed + off_schema + unusable) > 0 ? kExitInputErrors : kExitOk;
}

}  // namespace nlbtc::cli
