// Load on `nlbtc serve` over loopback: C clients (keep-alive connections),
// each sending one-line commands back to back for S seconds, then commands
// per second and latency percentiles of the answers.
//
//   build/bench/server/server_load [--clients 16] [--seconds 10] [--port P]
//
// Without --port it starts the server in this process on a free port (same
// Compiler, same defaults as `nlbtc serve`); with --port it loads a running
// `nlbtc serve --port P`. Commands: the first column of data/eval/typed_commands.tsv.
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "nlbtc/server.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> one_line_commands() {
  std::ifstream in(std::string(NLBTC_SOURCE_DIR) + "/data/eval/typed_commands.tsv");
  std::vector<std::string> commands;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    commands.push_back(line.substr(0, line.find('\t')));
  }
  return commands;
}

double percentile(std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const std::size_t k = std::min(sorted.size() - 1, static_cast<std::size_t>(p / 100.0 * sorted.size()));
  return sorted[k];
}

}  // namespace

int main(int argc, char** argv) {
  int clients = 16, seconds = 10, port = 0;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string flag = argv[k];
    const int value = std::atoi(argv[k + 1]);
    if (flag == "--clients") clients = value;
    else if (flag == "--seconds") seconds = value;
    else if (flag == "--port") port = value;
    else {
      std::cerr << "usage: server_load [--clients N] [--seconds S] [--port P]\n";
      return 2;
    }
  }
  const std::vector<std::string> commands = one_line_commands();
  if (commands.empty()) {
    std::cerr << "server_load: no commands in data/eval/typed_commands.tsv\n";
    return 2;
  }
  std::vector<std::string> bodies;
  for (const std::string& c : commands) bodies.push_back(nlohmann::json({{"text", c}}).dump());

  std::unique_ptr<nlbtc::Server> server;
  std::thread serving;
  if (port == 0) {
    nlbtc::ServerOptions options;
    options.port = 0;
    server = std::make_unique<nlbtc::Server>(nlbtc::Compiler::load(), options);
    port = server->port();
    serving = std::thread([&] { server->run(); });
  }

  std::atomic<bool> measuring{false}, stop{false};
  std::vector<std::vector<double>> latencies(clients);
  std::vector<long> failures(clients, 0);
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      httplib::Client client("127.0.0.1", port);
      client.set_keep_alive(true);
      client.set_tcp_nodelay(true);
      client.set_read_timeout(30, 0);
      std::size_t next = static_cast<std::size_t>(c) * 7;
      while (!stop.load()) {
        const std::string& body = bodies[next++ % bodies.size()];
        const Clock::time_point sent = Clock::now();
        auto res = client.Post("/api/compile", body, "application/json");
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
        if (!measuring.load()) continue;
        if (!res || res->status != 200) {
          if (failures[c]++ == 0)
            std::fprintf(stderr, "client %d: %s\n", c,
                         res ? ("HTTP " + std::to_string(res->status) + " " + res->body).c_str()
                             : httplib::to_string(res.error()).c_str());
        }
        else latencies[c].push_back(ms);
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));  // warm-up: connections open, caches warm
  measuring = true;
  const Clock::time_point begin = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(seconds));
  measuring = false;
  const double elapsed = std::chrono::duration<double>(Clock::now() - begin).count();
  stop = true;
  for (std::thread& t : threads) t.join();
  if (server) {
    server->stop();
    serving.join();
  }

  std::vector<double> all;
  long failed = 0;
  for (int c = 0; c < clients; ++c) {
    all.insert(all.end(), latencies[c].begin(), latencies[c].end());
    failed += failures[c];
  }
  std::sort(all.begin(), all.end());
  std::printf("clients %d, %.1f s, %zu commands answered (%ld failed), %zu distinct one-line commands\n", clients,
              elapsed, all.size(), failed, commands.size());
  std::printf("throughput %.0f commands/s\n", static_cast<double>(all.size()) / elapsed);
  std::printf("latency ms: p50 %.1f  p90 %.1f  p99 %.1f  max %.1f\n", percentile(all, 50), percentile(all, 90),
              percentile(all, 99), all.empty() ? 0.0 : all.back());
  return failed == 0 ? 0 : 1;
}
