// `nlbtc score`: the main job measured end to end. Each line is a command as a
// person types it and the LF (with real values) it means; a command counts as
// right only when its XML equals the XML of that LF, action by action and
// value by value.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/dataset.hpp"
#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/parser.hpp"
#include "program_output.hpp"

namespace nlbtc::cli {

void add_score_command(CLI::App& app, ScoreCommand& command) {
  CLI::App* score = app.add_subcommand("score", "score natural-language commands end to end against the LFs they mean");
  score->add_option("file", command.input, "command<TAB>logical form with real values")->required();
  score->add_option("--model", command.model, "neural model file");
  score->add_option("--schema", command.schema, "action schema");
  score->add_option("--beam", command.beam, "beam width")->check(CLI::Range(1, 64));
  score->add_flag("--unconstrained", command.unconstrained, "decode without the grammar constraint");
  score->add_flag("--errors", command.errors, "list every command that came out wrong");
}

int run_score(const ScoreCommand& command, const std::string& argv0) {
  std::optional<std::string> text = read_input(command.input);
  if (!text) return kExitUsage;
  const std::optional<Schema> schema = load_schema_file(command.schema, argv0);
  if (!schema) return kExitUsage;
  const std::optional<nn::Model> model = load_model_file(command.model, argv0);
  if (!model) return kExitUsage;
  SourceFile source(command.input, std::move(*text));
  DiagnosticList load_diagnostics;
  const Corpus corpus = read_corpus(source, load_diagnostics);
  std::cerr << render_all(load_diagnostics, source);

  frontend::Options options;
  options.beam = command.beam;
  options.constrained = !command.unconstrained;
  int right = 0;
  for (const Example& example : corpus.examples) {
    SourceFile expected_source(command.input, example.logical_form);
    DiagnosticList expected_diagnostics;
    const ast::Program expected = parse_lf(expected_source, expected_diagnostics);
    if (expected_diagnostics.has_errors()) {
      std::cerr << command.input << ":" << example.line << ": error: the expected LF does not parse\n";
      continue;
    }
    SourceFile one_command(command.input, example.utterance);
    DiagnosticList diagnostics;
    const ast::Program got = frontend::compile_commands(one_command, *model, *schema, options, diagnostics);
    const std::string want_xml = emit_xml(expected, *schema);
    const std::string got_xml = diagnostics.has_errors() ? std::string() : emit_xml(got, *schema);
    if (got_xml == want_xml) {
      ++right;
    } else if (command.errors) {
      std::cout << command.input << ":" << example.line << ": " << example.utterance << "\n  want: "
                << example.logical_form << "\n  got:  " << (got.forms.empty() ? "(nothing)" : emit_lf(got));
      if (got.forms.empty()) std::cout << "\n";
      for (const Diagnostic& d : diagnostics.all()) std::cout << "  " << d.message << "\n";
    }
  }
  const auto total = corpus.examples.size();
  std::cout << "fully right: " << right << "/" << total << " = "
            << (total ? 100.0 * right / static_cast<double>(total) : 0.0) << "%\n";
  return kExitOk;
}

}  // namespace nlbtc::cli
