// The main job: a file of natural-language commands (or, with --lf, of
// logical forms) -> one mission, written atomically.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/io.hpp"

namespace nlbtc::cli {

void add_compile_options(CLI::App& app, CompileCommand& command) {
  app.add_option("input", command.input, "utterance file, one command per line ('-' or none: standard input)");
  app.add_option("--lf", command.lf_input, "compile a logical-form file instead of utterances ('-': stdin)");
  app.add_option("--emit", command.emit, "what to write")
      ->capture_default_str()
      ->check(CLI::IsMember({"xml", "ast", "lf", "dot", "text"}));
  app.add_option("--format", command.format, "BehaviorTree.CPP XML flavour")
      ->capture_default_str()
      ->check(CLI::IsMember({"v4", "v3"}));
  app.add_option("-o,--output", command.output, "output file, written atomically ('-': stdout)")->capture_default_str();
  add_decoding_options(app, command.decoding);
  app.add_flag("--keep-going", command.keep_going, "write the commands/forms that compiled even if others failed (exit 1)");
  app.add_flag("--interactive", command.interactive,
               "the interactive prompt even when stdin is not a terminal (no line editing; for scripts)");
}

namespace {

namespace fs = std::filesystem;

bool same_file(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-" || a.empty() || b.empty()) return false;
  std::error_code ec;
  if (fs::equivalent(a, b, ec)) return true;
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec) && !ec;
}

// -o must never replace a file this run reads: the mission would be gone.
bool output_overwrites_an_input(const CompileCommand& command, const std::string& input) {
  for (const std::string& read : {input, command.decoding.schema, command.decoding.model}) {
    if (same_file(command.output, read)) {
      report_error("-o " + command.output + " names the input file " + read +
                   "; writing there would destroy it (choose another output)");
      return true;
    }
  }
  return false;
}

}  // namespace

const std::string& chosen_output(const CompileResult& result, const std::string& emit) {
  if (emit == "ast") return result.ast;
  if (emit == "lf") return result.lf;
  if (emit == "dot") return result.dot;
  if (emit == "text") return result.text;
  return result.xml;
}

int run_compile(const CompileCommand& command) {
  if (command.lf_input && command.input) {
    report_error("--lf " + *command.lf_input + " reads logical forms; the utterance file " + *command.input +
                 " cannot be compiled in the same run");
    return kExitUsage;
  }
  const bool lf = command.lf_input.has_value();
  const std::string input = lf ? *command.lf_input : command.input.value_or("-");
  if (output_overwrites_an_input(command, input)) return kExitUsage;

  CompilerOptions options = compiler_options(command.decoding);
  options.load_model = !lf;
  options.keep_going = command.keep_going;
  options.format = command.format == "v3" ? XmlFormat::V3 : XmlFormat::V4;
  const bool terminal = ::isatty(STDIN_FILENO) == 1;
  if (command.interactive && (lf || input != "-")) {
    report_error("--interactive reads commands from stdin; it takes no input file and no --lf");
    return kExitUsage;
  }
  const bool prompt = command.interactive || (!lf && input == "-" && terminal);
  std::optional<std::string> text;
  if (!prompt) {
    text = read_input(input);
    if (!text) return kExitUsage;
  }
  const std::optional<Compiler> compiler = load_compiler(options);
  if (!compiler) return kExitUsage;
  if (prompt) return run_prompt(*compiler, terminal);

  const CompileResult result =
      lf ? compiler->compile_lf(*text, display_name(input)) : compiler->compile_text(*text, display_name(input));
  return report_and_write(result, command.output, command.emit, command.keep_going);
}

int report_and_write(const CompileResult& result, const std::string& output, const std::string& emit,
                     bool keep_going) {
  std::cerr << result.rendered_diagnostics();
  if (!result.ok() && !keep_going) {
    std::cerr << "nlbtc: " << result.diagnostics.error_count() << " error(s); nothing written\n";
    return kExitInputErrors;
  }
  if (!result.has_output()) {
    std::cerr << "nlbtc: nothing compiled; nothing written\n";
    return kExitInputErrors;
  }
  try {
    write_file_atomically(output, chosen_output(result, emit));
  } catch (const IoError& e) {
    report_error(e.what());
    return kExitUsage;
  }
  return result.ok() ? kExitOk : kExitInputErrors;
}

}  // namespace nlbtc::cli
