// The one entry point for programs that embed nlbtc: load the model and the
// schema once, then compile natural-language commands or logical forms to
// BehaviorTree.CPP XML (and the other views), with every diagnostic.
//
//   const nlbtc::Compiler compiler = nlbtc::Compiler::load();
//   const nlbtc::CompileResult result = compiler.compile_text("find the red buoy then surface", "mission.txt");
//   if (!result.ok()) std::cerr << result.rendered_diagnostics();
//   else write(result.xml);
//
// A Compiler is immutable after load(): compile_text and compile_lf are const
// and may be called from several threads at once. Copies share the loaded
// model and schema.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "nlbtc/ast.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc {

// The model or the schema could not be loaded. what() names the file;
// diagnostics() holds the located errors of a malformed schema (empty otherwise).
class CompilerError : public std::runtime_error {
 public:
  explicit CompilerError(const std::string& message, DiagnosticList diagnostics = {})
      : std::runtime_error(message), diagnostics_(std::move(diagnostics)) {}
  const DiagnosticList& diagnostics() const { return diagnostics_; }

 private:
  DiagnosticList diagnostics_;
};

struct CompilerOptions {
  static constexpr int kMinBeam = 1;
  static constexpr int kMaxBeam = 64;

  std::string model_path;   // empty: the default model (NLBTC_DATA_DIR, then share/nlbtc beside the binary, ...)
  std::string schema_path;  // empty: the default schema, found the same way
  bool load_model = true;   // false: logical forms only (compile_text then throws CompilerError)
  int beam = 5;             // beam width, kMinBeam..kMaxBeam (1: greedy)
  bool constrained = true;  // decode under the LF grammar and schema constraint
  XmlFormat format = XmlFormat::V4;
  // With errors, still produce the outputs of the forms (commands) that
  // compiled, leaving out the ones that failed and any that call them.
  bool keep_going = false;
};

struct CompileResult {
  // No errors (warnings allowed).
  bool ok() const { return !diagnostics.has_errors(); }
  // Whether the outputs below hold a program: ok(), or keep_going and at
  // least one form compiled.
  bool has_output() const { return forms > 0; }

  std::size_t forms = 0;  // top-level forms in the outputs (main trees and routines)
  std::string xml;        // BehaviorTree.CPP XML; empty unless has_output()
  std::string lf;         // canonical LF, one form per line
  std::string ast;        // emit_ast dump
  std::string dot;        // Graphviz
  std::string text;       // plain-English read-back (emit_text)
  std::shared_ptr<const ast::Program> program;  // the program the outputs show; null unless has_output()
  DiagnosticList diagnostics;  // every error, warning and note, each knowing its file

  // What the CLI prints: render_all(diagnostics) (GCC style, capped per file).
  std::string rendered_diagnostics() const;
};

class Compiler {
 public:
  // Loads the schema and (unless !options.load_model) the model; throws
  // CompilerError naming the file on failure. Rejects a beam outside
  // kMinBeam..kMaxBeam with std::invalid_argument.
  static Compiler load(const CompilerOptions& options = {});

  // One command per line (blank lines and '#' comments skipped; "name: command"
  // defines a routine other lines call by name); a file of commands is one mission.
  CompileResult compile_text(std::string_view commands, std::string_view source_name = "<input>") const;
  // Hand-written logical forms, one mission.
  CompileResult compile_lf(std::string_view lf, std::string_view source_name = "<input>") const;

  // The same loaded model and schema under other decoding and output options
  // (beam, constrained, format, keep_going), without loading anything again:
  // how a server honours per-request options. model_path, schema_path and
  // load_model of `options` are ignored (the loaded ones stay). Rejects a
  // beam outside kMinBeam..kMaxBeam with std::invalid_argument.
  Compiler with_options(const CompilerOptions& options) const;

  const Schema& schema() const;
  const CompilerOptions& options() const;
  const std::string& schema_path() const;  // the file the schema was read from
  const std::string& model_path() const;   // the model file ("" when not loaded)

 private:
  struct Resources;
  struct Loaded;
  explicit Compiler(std::shared_ptr<const Loaded> loaded) : loaded_(std::move(loaded)) {}
  std::shared_ptr<const Loaded> loaded_;
};

}  // namespace nlbtc
