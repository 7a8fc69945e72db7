// The CLI's subcommands; main.cpp only parses flags and dispatches here.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "nlbtc/compiler.hpp"

namespace CLI {
class App;
}

namespace nlbtc::cli {

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInputErrors = 1;  // some input had errors (all were reported)
inline constexpr int kExitUsage = 2;        // bad flags, unreadable files, I/O failures

// The flags of every subcommand that decodes (the main command, eval, score):
// one spelling, one range and one default for each.
struct DecodingFlags {
  std::string model;   // empty: the default model
  std::string schema;  // empty: the default schema
  int beam = 5;
  bool constrained = true;
};
void add_decoding_options(CLI::App& app, DecodingFlags& flags);
// --schema alone, for subcommands that read no model (check).
void add_schema_option(CLI::App& app, std::string& schema);
CompilerOptions compiler_options(const DecodingFlags& flags);

// Loads a Compiler, printing why it cannot be loaded (the schema's located
// errors, or the file and reason); nullopt then, and the caller exits 2.
std::optional<Compiler> load_compiler(const CompilerOptions& options);

struct CompileCommand {
  std::optional<std::string> input;     // utterance file (none or "-": stdin)
  std::optional<std::string> lf_input;  // --lf FILE|-
  std::string emit = "xml";             // xml | ast | lf | dot
  std::string format = "v4";            // v4 | v3
  std::string output = "-";
  DecodingFlags decoding;
  bool keep_going = false;
  bool interactive = false;  // the prompt even when stdin is not a terminal
};

struct CheckCommand {
  std::string input;
  std::string schema;
  std::string corrections;
};

struct ScoreCommand {
  std::string input;
  DecodingFlags decoding;
  bool errors = false;
  std::string frame;  // FLU | FRD: which expected column; empty: the schema's frame
};

void add_compile_options(CLI::App& app, CompileCommand& command);
void add_check_command(CLI::App& app, CheckCommand& command);
void add_score_command(CLI::App& app, ScoreCommand& command);

int run_compile(const CompileCommand& command);
int run_check(const CheckCommand& command);
int run_score(const ScoreCommand& command);

// The interactive prompt on stdin: with line editing and history at a
// terminal, line by line without them otherwise (scripts, tests).
int run_prompt(const Compiler& compiler, bool terminal);

// The output --emit names (xml, ast, lf, dot, text) of a compile result.
const std::string& chosen_output(const CompileResult& result, const std::string& emit);
// The end of every command that compiles: print the diagnostics, then write the
// chosen output atomically to `output` ("-": stdout) unless an error stops it
// (with `keep_going`, what compiled is written and the exit status is still 1).
int report_and_write(const CompileResult& result, const std::string& output, const std::string& emit,
                     bool keep_going);
// Reads an input file ("-": stdin); prints the I/O error and returns nullopt on failure.
std::optional<std::string> read_input(const std::string& path);
// Prints "nlbtc: error: MESSAGE" to stderr, each line of MESSAGE printable()
// (it may echo a file name or input).
void report_error(std::string_view message);
// The name diagnostics give a file: "<stdin>" for "-".
std::string display_name(const std::string& path);

}  // namespace nlbtc::cli
