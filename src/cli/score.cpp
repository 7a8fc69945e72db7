// `nlbtc score`: the main job measured end to end. Each line is a command as a
// person types it and the LF (with real values) it means; a command counts as
// right only when its XML equals the XML of that LF, action by action and
// value by value.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/dataset.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/parser.hpp"

namespace nlbtc::cli {

void add_score_command(CLI::App& app, ScoreCommand& command) {
  CLI::App* score = app.add_subcommand("score", "score natural-language commands end to end against the LFs they mean");
  score->add_option("file", command.input, "command<TAB>logical form with real values")->required();
  add_decoding_options(*score, command.decoding);
  score->add_flag("--errors", command.errors, "list every command that came out wrong");
}

int run_score(const ScoreCommand& command) {
  std::optional<std::string> text = read_input(command.input);
  if (!text) return kExitUsage;
  const std::optional<Compiler> compiler = load_compiler(compiler_options(command.decoding));
  if (!compiler) return kExitUsage;
  const Schema& schema = compiler->schema();
  SourceFile source(command.input, std::move(*text));
  DiagnosticList load_diagnostics;
  const Corpus corpus = read_corpus(source, load_diagnostics);
  std::cerr << render_all(load_diagnostics, source);

  int right = 0;
  for (const Example& example : corpus.examples) {
    SourceFile expected_source(command.input, example.logical_form);
    DiagnosticList expected_diagnostics;
    const ast::Program expected = parse_lf(expected_source, expected_diagnostics);
    if (expected_diagnostics.has_errors()) {
      std::cerr << command.input << ":" << example.line << ": error: the expected LF does not parse\n";
      continue;
    }
    const CompileResult got = compiler->compile_text(example.utterance, command.input);
    const std::string want_xml = emit_xml(expected, schema);
    if (got.ok() && got.xml == want_xml) {
      ++right;
    } else if (command.errors) {
      std::cout << command.input << ":" << example.line << ": " << example.utterance << "\n  want: "
                << example.logical_form << "\n  got:  " << (got.has_output() ? got.lf : "(nothing)\n");
      for (const Diagnostic& d : got.diagnostics.all()) std::cout << "  " << d.message << "\n";
    }
  }
  const auto total = corpus.examples.size();
  std::cout << "fully right: " << right << "/" << total << " = "
            << (total ? 100.0 * right / static_cast<double>(total) : 0.0) << "%\n";
  return kExitOk;
}

}  // namespace nlbtc::cli
