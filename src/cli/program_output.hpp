// Pieces shared by the LF and the utterance compile paths.
#pragma once

#include <optional>
#include <string>

#include "commands.hpp"
#include "nlbtc/ast.hpp"
#include "nlbtc/nn.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::cli {

// Reads an input file ("-": stdin); prints the I/O error and returns nullopt on failure.
std::optional<std::string> read_input(const std::string& path);

// Loads --schema (or the default); prints located errors and returns nullopt on failure.
std::optional<Schema> load_schema_file(const std::string& requested, const std::string& argv0);

// Loads --model (or the shipped model); prints the error and returns nullopt on failure.
std::optional<nn::Model> load_model_file(const std::string& requested, const std::string& argv0);

// Writes the program in the --emit form to -o atomically; returns an exit code.
int emit_program(const ast::Program& program, const Schema& schema, const CompileCommand& command);

// Reports `diagnostics`, then writes the program unless it had errors (with
// --keep-going: writes the forms that hold none and still exits 1).
int finish_program(ast::Program& program, const Schema& schema, const DiagnosticList& diagnostics,
                   const SourceFile& source, const CompileCommand& command);

int compile_utterances(const CompileCommand& command, const std::string& argv0);

}  // namespace nlbtc::cli
