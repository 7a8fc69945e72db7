// `nlbtc run`: compile (unless given XML), then dry-run in BehaviorTree.CPP.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/io.hpp"
#include "run_command.hpp"
#ifdef NLBTC_HAVE_BTCPP
#include "nlbtc/run.hpp"
#endif

namespace nlbtc::cli {

void add_run_command(CLI::App& app, RunCommand& command) {
  CLI::App* run = app.add_subcommand(
      "run", "dry-run a mission in BehaviorTree.CPP 4.10 on a simulated clock, printing each step");
  run->add_option("file", command.input, "XML nlbtc wrote (*.xml), or a command file (with --lf: logical forms)")
      ->required();
  run->add_flag("--lf", command.lf, "FILE holds logical forms");
  run->add_option("--schema", command.schema, "action schema (default: the shipped data/schema/robot.xml)");
  run->add_option("-m,--model", command.model, "neural model for a command file (default: the shipped one)");
  run->add_option("--fail", command.fail, "actions that fail, by node ID or LF name (Find,grab)")->delimiter(',');
  run->add_option("--fail-at", command.fail_at, "steps that fail: the N-th action or condition started (3,5)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  run->add_option("--action-time", command.action_seconds, "simulated seconds one action takes")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  run->add_option("--max-time", command.max_seconds, "simulated seconds after which a running tree is stopped")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

#ifdef NLBTC_HAVE_BTCPP
namespace {

constexpr int kExitTreeFailed = 1;
constexpr int kExitStillRunning = 3;

bool is_xml(const std::string& path, const std::string& text) {
  return path.ends_with(".xml") || text.starts_with("<?xml") || text.starts_with("<root");
}

}  // namespace

int run_run(const RunCommand& command) {
  const std::optional<std::string> text = read_input(command.input);
  if (!text) return kExitUsage;
  CompilerOptions options = compiler_options(DecodingFlags{command.model, command.schema});
  const bool xml_input = is_xml(command.input, *text);
  options.load_model = !xml_input && !command.lf;
  const std::optional<Compiler> compiler = load_compiler(options);
  if (!compiler) return kExitUsage;

  std::string xml = *text;
  if (!xml_input) {
    const CompileResult result = command.lf ? compiler->compile_lf(*text, display_name(command.input))
                                            : compiler->compile_text(*text, display_name(command.input));
    std::cerr << result.rendered_diagnostics();
    if (!result.ok()) {
      std::cerr << "nlbtc: " << result.diagnostics.error_count() << " error(s); nothing to run\n";
      return kExitUsage;
    }
    xml = result.xml;
  }

  run::DryRunOptions dry;
  dry.fail_ids = command.fail;
  dry.fail_at = command.fail_at;
  dry.action_msec = std::llround(command.action_seconds * 1000.0);
  dry.max_msec = std::llround(command.max_seconds * 1000.0);
  const run::DryRunResult result = run::dry_run(xml, compiler->schema(), dry);
  for (const std::string& line : result.log) std::cout << line << '\n';
  switch (result.outcome) {
    case run::Outcome::Success: return kExitOk;
    case run::Outcome::Failure: return kExitTreeFailed;
    case run::Outcome::StillRunning: return kExitStillRunning;
    case run::Outcome::Error: break;
  }
  report_error("BehaviorTree.CPP could not run " + display_name(command.input) + ": " + result.error);
  return kExitUsage;
}
#else
int run_run(const RunCommand&) {
  report_error("this nlbtc was built without BehaviorTree.CPP, so it cannot dry-run a mission; install "
               "BehaviorTree.CPP 4.10 (README: \"The real BehaviorTree.CPP\") and rebuild");
  return kExitUsage;
}
#endif

}  // namespace nlbtc::cli
