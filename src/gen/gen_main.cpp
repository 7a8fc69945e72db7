// nlbtc-gen-tool gen ...: the same subcommand as `nlbtc gen`, for use before the
// main executable links it.
#include <CLI/CLI.hpp>

#include "gen_command.hpp"

int main(int argc, char** argv) {
  CLI::App app("nlbtc training-data generator");
  app.require_subcommand(1);
  nlbtc::cli::GenCommand command;
  nlbtc::cli::add_gen_command(app, command);
  CLI11_PARSE(app, argc, argv);
  return nlbtc::cli::run_gen(command);
}
