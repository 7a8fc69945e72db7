#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/sema.hpp"
#include "program_output.hpp"

namespace nlbtc::cli {

void add_compile_options(CLI::App& app, CompileCommand& command) {
  app.add_option("input", command.input, "utterance file, one command per line ('-' or none: standard input)");
  app.add_option("--lf", command.lf_input, "compile a logical-form file instead of utterances ('-': stdin)");
  app.add_option("--emit", command.emit, "what to write")->check(CLI::IsMember({"xml", "ast", "lf", "dot", "text"}));
  app.add_option("--schema", command.schema, "action schema (BehaviorTree.CPP TreeNodesModel XML)");
  app.add_option("--model", command.model, "neural model file");
  app.add_option("--format", command.format, "BehaviorTree.CPP XML flavour")->check(CLI::IsMember({"v4", "v3"}));
  app.add_option("-o,--output", command.output, "output file, written atomically ('-': stdout)");
  app.add_option("--beam", command.beam, "beam width for decoding")->check(CLI::Range(1, 64));
  app.add_flag("--keep-going", command.keep_going, "write the forms that compiled even if others failed (exit 1)");
  app.add_flag("--unconstrained", command.unconstrained, "decode without the grammar constraint (for comparison)");
}

std::optional<std::string> read_input(const std::string& path) {
  try {
    return read_file(path);
  } catch (const IoError& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return std::nullopt;
  }
}

std::optional<Schema> load_schema_file(const std::string& requested, const std::string& argv0) {
  const std::string path = requested.empty() ? find_resource("schema/robot.xml", argv0) : requested;
  std::optional<std::string> text = read_input(path);
  if (!text) return std::nullopt;
  SourceFile source(path, std::move(*text));
  DiagnosticList diagnostics;
  std::optional<Schema> schema = load_schema(source, diagnostics);
  std::cerr << render_all(diagnostics, source);
  if (diagnostics.has_errors()) return std::nullopt;
  return schema;
}

std::optional<nn::Model> load_model_file(const std::string& requested, const std::string& argv0) {
  const std::string path = requested.empty() ? find_resource("model/robot.nlbtc", argv0) : requested;
  try {
    return nn::Model::load(path);
  } catch (const nn::ModelError& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return std::nullopt;
  }
}

int emit_program(const ast::Program& program, const Schema& schema, const CompileCommand& command) {
  std::string text;
  if (command.emit == "xml") {
    XmlOptions options;
    options.format = command.format == "v3" ? XmlFormat::V3 : XmlFormat::V4;
    text = emit_xml(program, schema, options);
  } else if (command.emit == "ast") {
    text = emit_ast(program, command.lf_input.value_or(command.input));
  } else if (command.emit == "lf") {
    text = emit_lf(program);
  } else if (command.emit == "text") {
    text = emit_text(program, schema);
  } else {
    text = emit_dot(program, schema);
  }
  try {
    write_file_atomically(command.output, text);
  } catch (const IoError& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return kExitUsage;
  }
  return kExitOk;
}

namespace {

bool inside(const SourcePosition& p, const SourceRange& r) {
  const auto before = [](const SourcePosition& a, const SourcePosition& b) {
    return a.line < b.line || (a.line == b.line && a.column < b.column);
  };
  return !before(p, r.begin) && before(p, r.end);
}

// Drops the forms that hold an error, then validates again: dropping a
// subtree can break the forms that call it, which must go too.
void keep_valid_forms(ast::Program& program, const Schema& schema, DiagnosticList diagnostics) {
  while (diagnostics.has_errors() && !program.forms.empty()) {
    const auto erased = std::erase_if(program.forms, [&](const ast::Form& form) {
      for (const Diagnostic& d : diagnostics.all()) {
        if (d.severity == Severity::Error && inside(d.range.begin, form.range)) return true;
      }
      return false;
    });
    // An error outside every form (a whole-file problem) cannot be dropped
    // with a form: nothing can be kept.
    if (erased == 0) {
      program.forms.clear();
      break;
    }
    diagnostics.clear();
    validate(program, schema, diagnostics);
  }
}

int compile_lf(const CompileCommand& command, const std::string& argv0) {
  const std::string& path = *command.lf_input;
  std::optional<std::string> text = read_input(path);
  if (!text) return kExitUsage;
  const std::optional<Schema> schema = load_schema_file(command.schema, argv0);
  if (!schema) return kExitUsage;

  SourceFile source(path == "-" ? "<stdin>" : path, std::move(*text));
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  validate_and_resolve(program, *schema, diagnostics);
  return finish_program(program, *schema, diagnostics, source, command);
}

}  // namespace

int finish_program(ast::Program& program, const Schema& schema, const DiagnosticList& diagnostics,
                   const SourceFile& source, const CompileCommand& command) {
  std::cerr << render_all(diagnostics, source);
  const bool failed = diagnostics.has_errors();
  if (failed && !command.keep_going) {
    std::cerr << "nlbtc: " << diagnostics.error_count() << " error(s); nothing written\n";
    return kExitInputErrors;
  }
  if (failed) keep_valid_forms(program, schema, diagnostics);
  if (program.forms.empty()) {
    std::cerr << "nlbtc: nothing compiled; nothing written\n";
    return kExitInputErrors;
  }
  const int written = emit_program(program, schema, command);
  if (written != kExitOk) return written;
  return failed ? kExitInputErrors : kExitOk;
}

int run_compile(const CompileCommand& command, const std::string& argv0) {
  if (command.lf_input) return compile_lf(command, argv0);
  return compile_utterances(command, argv0);
}

}  // namespace nlbtc::cli
