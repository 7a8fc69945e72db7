// `nlbtc run FILE`: a dry run of a mission in the real BehaviorTree.CPP 4.10
// (include/nlbtc/run.hpp), on a simulated clock. Built with or without
// BehaviorTree.CPP; without it the subcommand says so and exits 2.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace nlbtc::cli {

struct RunCommand {
  std::string input;          // XML nlbtc wrote (*.xml), else commands (or LF with --lf) compiled first
  bool lf = false;            // the input is logical forms
  std::string schema;         // empty: the shipped schema
  std::string model;          // empty: the shipped model (commands only)
  std::vector<std::string> fail;  // --fail ID[,ID]
  std::vector<int> fail_at;       // --fail-at N[,N]
  double action_seconds = 1.0;
  double max_seconds = 3600.0;
};

void add_run_command(CLI::App& app, RunCommand& command);
// Exit status: 0 the tree succeeded, 1 it failed, 2 nothing could be run
// (unreadable input, compile or load errors, no BehaviorTree.CPP), 3 still
// running when the simulated time ran out.
int run_run(const RunCommand& command);

}  // namespace nlbtc::cli
