#include "nlbtc/compiler.hpp"

#include <optional>

#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/nn.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "nlbtc/resources.hpp"

namespace nlbtc {

// What load() read, shared by every Compiler with_options() derives.
struct Compiler::Resources {
  std::string schema_path;
  std::string model_path;
  Schema schema;
  std::optional<nn::Model> model;
};

struct Compiler::Loaded {
  CompilerOptions options;
  std::shared_ptr<const Resources> resources;
};

namespace {

// A diagnostic on line 0 is about the whole file (render prints "FILE: error: ...").
constexpr SourceRange kWholeFile{{0, 0}, {0, 0}};

Schema read_schema(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const IoError& e) {
    throw CompilerError(e.what());
  }
  const SourceFile source(path, std::move(text));
  DiagnosticList diagnostics(source);
  std::optional<Schema> schema = load_schema(source, diagnostics);
  if (!schema || diagnostics.has_errors()) {
    throw CompilerError(path + ": not a usable action schema (" + std::to_string(diagnostics.error_count()) +
                            " error(s))",
                        std::move(diagnostics));
  }
  return std::move(*schema);
}

// `explicit_path`, or the shipped file found by nlbtc_resources; a missing
// one is this API's own error type, naming every place looked.
std::string shipped_or(std::string_view relative, const std::string& explicit_path) {
  try {
    return find_resource(relative, explicit_path);
  } catch (const ResourceError& e) {
    throw CompilerError(e.what());
  }
}

bool before(const SourcePosition& a, const SourcePosition& b) {
  return a.line < b.line || (a.line == b.line && a.column < b.column);
}

bool inside(const SourcePosition& p, const SourceRange& r) { return !before(p, r.begin) && before(p, r.end); }

// Drops every form that holds one of the errors; returns how many it dropped.
std::size_t drop_forms_with_errors(ast::Program& program, const DiagnosticList& diagnostics) {
  return std::erase_if(program.forms, [&](const ast::Form& form) {
    for (const Diagnostic& d : diagnostics.all()) {
      if (d.severity == Severity::Error && inside(d.range.begin, form.range)) return true;
    }
    return false;
  });
}

// --keep-going: what is left once the failing forms are gone. An error in
// no form is about a form that never reached the program (a syntax error, a
// command that could not be read), so it drops nothing. Dropping a form can
// break the forms that call it, so what is left is validated again until it
// holds; an error that then lies in no form is about the whole program
// (nothing can be kept).
void keep_valid_forms(ast::Program& program, const Schema& schema, const DiagnosticList& reported) {
  drop_forms_with_errors(program, reported);
  while (!program.forms.empty()) {
    DiagnosticList again;
    validate(program, schema, again);
    if (!again.has_errors()) return;
    if (drop_forms_with_errors(program, again) == 0) program.forms.clear();
  }
}

}  // namespace

std::string CompileResult::rendered_diagnostics() const { return render_all(diagnostics); }

namespace {

void check_beam(int beam) {
  if (beam < CompilerOptions::kMinBeam || beam > CompilerOptions::kMaxBeam) {
    throw std::invalid_argument("beam width " + std::to_string(beam) + " is not in " +
                                std::to_string(CompilerOptions::kMinBeam) + ".." +
                                std::to_string(CompilerOptions::kMaxBeam));
  }
}

}  // namespace

Compiler Compiler::load(const CompilerOptions& options) {
  check_beam(options.beam);
  auto resources = std::make_shared<Resources>();
  resources->schema_path = shipped_or(kDefaultSchema, options.schema_path);
  resources->schema = read_schema(resources->schema_path);
  if (options.load_model) {
    resources->model_path = shipped_or(kDefaultModel, options.model_path);
    try {
      resources->model.emplace(nn::Model::load(resources->model_path));
    } catch (const nn::ModelError& e) {
      throw CompilerError(e.what());
    }
  }
  auto loaded = std::make_shared<Loaded>();
  loaded->options = options;
  loaded->resources = std::move(resources);
  return Compiler(std::move(loaded));
}

Compiler Compiler::with_options(const CompilerOptions& options) const {
  check_beam(options.beam);
  auto loaded = std::make_shared<Loaded>();
  loaded->options = options;
  loaded->options.model_path = loaded_->options.model_path;
  loaded->options.schema_path = loaded_->options.schema_path;
  loaded->options.load_model = loaded_->options.load_model;
  loaded->resources = loaded_->resources;
  return Compiler(std::move(loaded));
}

const Schema& Compiler::schema() const { return loaded_->resources->schema; }
const CompilerOptions& Compiler::options() const { return loaded_->options; }
const std::string& Compiler::schema_path() const { return loaded_->resources->schema_path; }
const std::string& Compiler::model_path() const { return loaded_->resources->model_path; }

namespace {

// Reported diagnostics in, outputs out: nothing when there are errors, unless
// keep_going, then the forms that hold none.
void finish(ast::Program& program, const Schema& schema, const CompilerOptions& options,
            const std::string& source_name, CompileResult& result) {
  // A node the chosen XML format lacks (v3: Sleep, RunOnce) is an error of its form.
  check_xml_format(program, options.format, result.diagnostics);
  if (result.diagnostics.has_errors()) {
    if (!options.keep_going) return;
    keep_valid_forms(program, schema, result.diagnostics);
  }
  if (program.forms.empty()) return;
  result.forms = program.forms.size();
  XmlOptions xml;
  xml.format = options.format;
  result.xml = emit_xml(program, schema, xml);
  result.lf = emit_lf(program);
  result.ast = emit_ast(program, source_name);
  result.dot = emit_dot(program, schema);
  result.text = emit_text(program, schema);
  result.program = std::make_shared<const ast::Program>(std::move(program));
}

}  // namespace

CompileResult Compiler::compile_text(std::string_view commands, std::string_view source_name) const {
  const Resources& loaded = *loaded_->resources;
  if (!loaded.model) {
    throw CompilerError("compile_text needs a model, and this compiler was loaded without one (load_model = false)");
  }
  const SourceFile source{std::string(source_name), std::string(commands)};
  CompileResult result;
  result.diagnostics.set_file(source);
  frontend::Options decoding;
  decoding.beam = loaded_->options.beam;
  decoding.constrained = loaded_->options.constrained;
  ast::Program program =
      frontend::compile_commands(source, *loaded.model, loaded.schema, decoding, result.diagnostics);
  if (program.forms.empty() && !result.diagnostics.has_errors()) {
    result.diagnostics.error(kWholeFile, "no commands: the input is empty or holds only blank lines and # comments");
  }
  finish(program, loaded.schema, loaded_->options, source.name(), result);
  return result;
}

CompileResult Compiler::compile_lf(std::string_view lf, std::string_view source_name) const {
  const SourceFile source{std::string(source_name), std::string(lf)};
  CompileResult result;
  result.diagnostics.set_file(source);
  ast::Program program = parse_lf(source, result.diagnostics);
  const bool syntax_failed = result.diagnostics.has_errors();
  // The parser itself reports a file without forms ("the input holds no form").
  if (!program.forms.empty()) {
    DiagnosticList findings(source);
    validate_and_resolve(program, schema(), findings);
    for (const Diagnostic& d : findings.all()) {
      // A form that failed to parse is left out of the program; when it was
      // the main one, "no main tree" would only repeat the syntax error.
      if (syntax_failed && d.message.starts_with("no main tree")) continue;
      result.diagnostics.add(d);
    }
  }
  finish(program, schema(), loaded_->options, source.name(), result);
  return result;
}

}  // namespace nlbtc
