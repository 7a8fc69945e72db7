// The CLI's subcommands; main.cpp only parses flags and dispatches here.
#pragma once

#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace nlbtc::cli {

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInputErrors = 1;  // some input had errors (all were reported)
inline constexpr int kExitUsage = 2;        // bad flags, unreadable files, I/O failures

struct CompileCommand {
  std::string input = "-";              // utterance file, or LF file with --lf
  std::optional<std::string> lf_input;  // --lf FILE|-
  std::string emit = "xml";             // xml | ast | lf | dot
  std::string schema;                   // empty: the default schema
  std::string model;                    // empty: the default model
  std::string format = "v4";            // v4 | v3
  std::string output = "-";
  int beam = 5;
  bool keep_going = false;
  bool unconstrained = false;
};

struct CheckCommand {
  std::string input;
  std::string schema;
  std::string corrections;
};

struct ScoreCommand {
  std::string input;
  std::string model;
  std::string schema;
  int beam = 5;
  bool unconstrained = false;
  bool errors = false;
  std::string frame = "FLU";  // FLU | FRD: which expected column (until the schema declares its frame)
};

void add_compile_options(CLI::App& app, CompileCommand& command);
void add_check_command(CLI::App& app, CheckCommand& command);
void add_score_command(CLI::App& app, ScoreCommand& command);

int run_compile(const CompileCommand& command, const std::string& argv0);
int run_check(const CheckCommand& command, const std::string& argv0);
int run_score(const ScoreCommand& command, const std::string& argv0);

// Finds a shipped file ("schema/robot.xml", "model/robot.nlbtc") beside the
// executable or in the source tree, so nlbtc works from any directory.
std::string find_resource(const std::string& relative, const std::string& argv0);

}  // namespace nlbtc::cli
