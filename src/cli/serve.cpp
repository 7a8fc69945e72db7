// `nlbtc serve`: flags in, one loaded Compiler, the server until SIGINT/SIGTERM.
#include "serve.hpp"

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "nlbtc/server.hpp"

namespace nlbtc::cli {

void add_serve_command(CLI::App& app, ServeCommand& command) {
  CLI::App* serve = app.add_subcommand(
      "serve", "serve the web page and the JSON API (POST /api/compile, GET /api/schema, GET /healthz)");
  serve->add_option("--host", command.host,
                    "address to listen on (default loopback; 0.0.0.0 lets every machine that can reach this one in)")
      ->capture_default_str();
  serve->add_option("--port", command.port, "TCP port (0: any free port, printed at startup)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  add_decoding_options(*serve, command.decoding);
  serve->add_option("--max-body", command.max_body_bytes, "largest request body in bytes")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{64} << 20));
  serve->add_option("--max-commands", command.max_commands, "most commands (or LF forms) in one request")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{100'000}));
  serve->add_option("--time-limit", command.time_limit_ms, "per-request time limit in milliseconds, queueing included")
      ->capture_default_str()
      ->check(CLI::Range(1, 600'000));
  serve->add_option("--workers", command.workers, "compile workers (0: one per hardware thread)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
}

int run_serve(const ServeCommand& command) {
  // Before any thread exists, so that only the signal watcher takes SIGINT/SIGTERM.
  block_stop_signals();
  const std::optional<Compiler> compiler = load_compiler(compiler_options(command.decoding));
  if (!compiler) return kExitUsage;
  ServerOptions options;
  options.host = command.host;
  options.port = command.port;
  options.max_body_bytes = command.max_body_bytes;
  options.max_commands = command.max_commands;
  options.time_limit = std::chrono::milliseconds(command.time_limit_ms);
  options.compile_workers = command.workers;
  try {
    Server server(*compiler, options);
    std::cout << server.startup_line() << std::endl;
    const int signal = run_until_signalled(server);
    std::cerr << "nlbtc serve: " << (signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "stopped")
              << ", in-flight requests answered; exiting\n";
  } catch (const ServerError& e) {
    report_error(e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace nlbtc::cli
