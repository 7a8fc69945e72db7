// nlbtc: natural-language robot commands -> BehaviorTree.CPP XML.
// Only flag parsing and dispatch live here; each stage is its own library.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "gen_command.hpp"
#include "serve.hpp"
#include "listen.hpp"
#include "run_command.hpp"
#include "train_eval.hpp"

int main(int argc, char** argv) {
  using namespace nlbtc::cli;
  CLI::App app{"nlbtc: compile robot commands (natural language or logical forms) to BehaviorTree.CPP XML"};
  app.set_version_flag("--version", "nlbtc 0.1.0");
  app.require_subcommand(0, 1);

  CompileCommand compile;
  add_compile_options(app, compile);
  CheckCommand check;
  add_check_command(app, check);
  ScoreCommand score;
  add_score_command(app, score);
  nlbtc::TrainCommand train;
  nlbtc::add_train_command(app, train);
  nlbtc::EvalCommand eval;
  nlbtc::add_eval_command(app, eval);
  nlbtc::TuneCommand tune;
  nlbtc::add_tune_command(app, tune);
  GenCommand gen;
  add_gen_command(app, gen);
  ServeCommand serve;
  add_serve_command(app, serve);
  SpeechCommands speech;  // listen, speech-model (listen.cpp)
  add_speech_commands(app, speech);
  RunCommand run;
  add_run_command(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  try {
    if (app.got_subcommand("check")) return run_check(check);
    if (app.got_subcommand("score")) return run_score(score);
    if (app.got_subcommand("train")) return nlbtc::run_train(train);
    if (app.got_subcommand("eval")) return nlbtc::run_eval(eval);
    if (app.got_subcommand("tune")) return nlbtc::run_tune(tune);
    if (app.got_subcommand("gen")) return run_gen(gen);
    if (app.got_subcommand("serve")) return run_serve(serve);
    if (const std::optional<int> status = run_speech_command(speech)) return *status;
    if (app.got_subcommand("run")) return run_run(run);
    return run_compile(compile);
  } catch (const std::exception& e) {
    // Stages report input problems as diagnostics; reaching here means an
    // environment failure (out of memory, unwritable output), not bad input.
    report_error(e.what());
    return kExitUsage;
  }
}
