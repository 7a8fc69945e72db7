// The main job: a file of natural-language commands -> one mission.
#include <unistd.h>

#include <iostream>

#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/sema.hpp"
#include "program_output.hpp"

namespace nlbtc::cli {
namespace {

frontend::Options frontend_options(const CompileCommand& command) {
  frontend::Options options;
  options.beam = command.beam;
  options.constrained = !command.unconstrained;
  return options;
}

// At a terminal, stdin is a conversation: each command is compiled and shown
// at once, and a bad one is explained without ending the session.
int interactive(const CompileCommand& command, const nn::Model& model, const Schema& schema) {
  std::cerr << "nlbtc: type a command (Ctrl-D to quit)\n";
  std::string line;
  int number = 0;
  while (std::cerr << "> " << std::flush, std::getline(std::cin, line)) {
    SourceFile source("<stdin:" + std::to_string(++number) + ">", line);
    DiagnosticList diagnostics;
    const ast::Program program = frontend::compile_commands(source, model, schema, frontend_options(command), diagnostics);
    std::cerr << render_all(diagnostics, source);
    if (diagnostics.has_errors() || program.forms.empty()) continue;
    CompileCommand to_stdout = command;
    to_stdout.output = "-";
    emit_program(program, schema, to_stdout);
  }
  std::cerr << "\n";
  return kExitOk;
}

}  // namespace

int compile_utterances(const CompileCommand& command, const std::string& argv0) {
  const std::optional<Schema> schema = load_schema_file(command.schema, argv0);
  if (!schema) return kExitUsage;
  const std::optional<nn::Model> model = load_model_file(command.model, argv0);
  if (!model) return kExitUsage;
  if (command.input == "-" && ::isatty(STDIN_FILENO)) return interactive(command, *model, *schema);

  std::optional<std::string> text = read_input(command.input);
  if (!text) return kExitUsage;
  SourceFile source(command.input == "-" ? "<stdin>" : command.input, std::move(*text));
  DiagnosticList diagnostics;
  ast::Program program = frontend::compile_commands(source, *model, *schema, frontend_options(command), diagnostics);
  return finish_program(program, *schema, diagnostics, source, command);
}

}  // namespace nlbtc::cli
