// `nlbtc score`: the main job measured end to end. Flags in, nlbtc_eval does
// the reading, comparing and reporting; this file only says which compiler is
// under test (nlbtc::Compiler: text stage, model, sema, codegen).
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/eval.hpp"

namespace nlbtc::cli {

void add_score_command(CLI::App& app, ScoreCommand& command) {
  CLI::App* score = app.add_subcommand("score", "score natural-language commands end to end against the trees they mean");
  score->add_option("file", command.input, "[category<TAB>]command<TAB>FLU LF[<TAB>FRD LF], REFUSE: must be refused")
      ->required();
  add_decoding_options(*score, command.decoding);
  score->add_option("--frame", command.frame, "score against the FLU or the FRD column (default: the schema's nlbtc_frame)")
      ->check(CLI::IsMember({"FLU", "FRD"}));
  score->add_flag("--errors", command.errors, "list every command that came out wrong");
}

int run_score(const ScoreCommand& command) {
  std::optional<std::string> text = read_input(command.input);
  if (!text) return kExitUsage;
  const std::optional<Compiler> compiler = load_compiler(compiler_options(command.decoding));
  if (!compiler) return kExitUsage;

  const SourceFile source(command.input, std::move(*text));
  DiagnosticList diagnostics(source);
  const eval::ScoreSet set = eval::read_score_set(source, compiler->schema(), diagnostics);
  std::cerr << render_all(diagnostics);

  const eval::CompileFn compile = [&](const std::string& utterance, const std::string& source_name) {
    const CompileResult result = compiler->compile_text(utterance, source_name);
    eval::Compiled compiled;
    compiled.refused = !result.ok() || !result.has_output();
    for (const Diagnostic& d : result.diagnostics.all()) {
      if (d.severity == Severity::Error) compiled.errors.push_back(d.message);
    }
    if (!compiled.refused) compiled.xml = result.xml;
    return compiled;
  };
  const Frame frame = command.frame.empty()         ? compiler->schema().frame()
                      : command.frame == "FRD" ? Frame::FRD
                                               : Frame::FLU;
  const eval::Report report = eval::score(set, frame, compile);
  std::cout << eval::format_report(report, command.errors);
  return diagnostics.has_errors() ? kExitInputErrors : kExitOk;
}

}  // namespace nlbtc::cli
