// `nlbtc score`: the main job measured end to end. Flags in, nlbtc_eval does
// the reading, comparing and reporting; this file only says which compiler is
// under test (the shipped front end: text stage, model, sema).
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/eval.hpp"
#include "nlbtc/frontend.hpp"
#include "program_output.hpp"

namespace nlbtc::cli {

void add_score_command(CLI::App& app, ScoreCommand& command) {
  CLI::App* score = app.add_subcommand("score", "score natural-language commands end to end against the trees they mean");
  score->add_option("file", command.input, "[category<TAB>]command<TAB>FLU LF[<TAB>FRD LF], REFUSE: must be refused")
      ->required();
  score->add_option("--model", command.model, "neural model file");
  score->add_option("--schema", command.schema, "action schema");
  score->add_option("--beam", command.beam, "beam width")->check(CLI::Range(1, 64));
  score->add_option("--frame", command.frame, "score against the FLU or the FRD column")
      ->check(CLI::IsMember({"FLU", "FRD"}));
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

  const SourceFile source(command.input, std::move(*text));
  DiagnosticList diagnostics;
  const eval::ScoreSet set = eval::read_score_set(source, *schema, diagnostics);
  std::cerr << render_all(diagnostics, source);

  frontend::Options options;
  options.beam = command.beam;
  options.constrained = !command.unconstrained;
  const eval::CompileFn compile = [&](const std::string& utterance, const std::string& source_name) {
    const SourceFile one_command(source_name, utterance);
    DiagnosticList compile_diagnostics;
    const ast::Program program = frontend::compile_commands(one_command, *model, *schema, options, compile_diagnostics);
    eval::Compiled compiled;
    compiled.refused = compile_diagnostics.has_errors() || program.forms.empty();
    for (const Diagnostic& d : compile_diagnostics.all()) {
      if (d.severity == Severity::Error) compiled.errors.push_back(d.message);
    }
    if (!compiled.refused) compiled.xml = emit_xml(program, *schema);
    return compiled;
  };
  // The schema does not declare its body frame yet (helper motion adds
  // nlbtc_frame); until it does, --frame picks the expected column.
  const eval::Frame frame = command.frame == "FRD" ? eval::Frame::FRD : eval::Frame::FLU;
  const eval::Report report = eval::score(set, frame, compile);
  std::cout << eval::format_report(report, command.errors);
  return diagnostics.has_errors() ? kExitInputErrors : kExitOk;
}

}  // namespace nlbtc::cli
