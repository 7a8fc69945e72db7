// `nlbtc check`: flags in; nlbtc_eval lints the dataset.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/eval.hpp"

namespace nlbtc::cli {

void add_check_command(CLI::App& app, CheckCommand& command) {
  CLI::App* check = app.add_subcommand("check", "lint a dataset of utterance<TAB>logical form lines");
  check->add_option("file", command.input, "the dataset (TSV)")->required();
  add_schema_option(*check, command.schema);
  check->add_option("--corrections", command.corrections, "apply a corrections file before checking");
}

int run_check(const CheckCommand& command) {
  const std::optional<std::string> text = read_input(command.input);
  if (!text) return kExitUsage;
  std::optional<SourceFile> corrections;
  if (!command.corrections.empty()) {
    std::optional<std::string> corrections_text = read_input(command.corrections);
    if (!corrections_text) return kExitUsage;
    corrections.emplace(command.corrections, std::move(*corrections_text));
  }
  CompilerOptions options;
  options.schema_path = command.schema;
  options.load_model = false;
  const std::optional<Compiler> compiler = load_compiler(options);
  if (!compiler) return kExitUsage;

  DiagnosticList diagnostics;
  const eval::LintReport report = eval::lint_corpus(SourceFile(command.input, *text),
                                                    corrections ? &*corrections : nullptr, compiler->schema(),
                                                    diagnostics);
  std::cerr << render_all(diagnostics);
  if (report.corrections_failed) return kExitInputErrors;
  if (corrections) std::cout << command.corrections << ": " << report.corrections_applied << " correction(s) applied\n";
  std::cout << eval::format_lint_summary(command.input, report);
  return report.clean() ? kExitOk : kExitInputErrors;
}

}  // namespace nlbtc::cli
