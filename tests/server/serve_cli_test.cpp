// The `nlbtc serve` binary: its startup line, and SIGINT/SIGTERM answer the
// request in flight and exit 0.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace nlbtc {
namespace {

using nlohmann::json;

json text_request(const std::string& text) { return {{"text", text}}; }

struct Child {
  pid_t pid = -1;
  int port = 0;
  std::string first_line;
  // A failed assertion must not leave a server running (it holds the test's stdout).
  ~Child() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
};

void start_binary(Child& child, const std::string& extra = "") {
  int out[2];
  ASSERT_EQ(::pipe(out), 0);
  child.pid = ::fork();
  if (child.pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::close(out[0]);
    ::close(out[1]);
    // Through sh's exec, so the emulator of a cross build (qemu) is the process signalled.
    std::string command = "exec " + std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR + "/nlbtc serve --port 0";
    if (!extra.empty()) command += " " + extra;
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  FILE* stream = ::fdopen(out[0], "r");
  char line[512] = {};
  if (std::fgets(line, sizeof line, stream) != nullptr) child.first_line = line;
  std::fclose(stream);
  const auto scheme = child.first_line.find("://");
  const auto colon = scheme == std::string::npos ? scheme : child.first_line.find(':', scheme + 3);
  if (colon != std::string::npos) child.port = std::atoi(child.first_line.c_str() + colon + 1);
}

int exit_status(Child& child) {
  int status = 0;
  ::waitpid(child.pid, &status, 0);
  child.pid = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class ServerBinary : public ::testing::TestWithParam<int> {};

TEST_P(ServerBinary, AnswersInFlightRequestsThenExitsZero) {
  Child child;
  start_binary(child);
  ASSERT_NE(child.port, 0) << "startup line: " << child.first_line;
  EXPECT_EQ(child.first_line, "nlbtc serve: listening on http://127.0.0.1:" + std::to_string(child.port) +
                                  "/ (loopback only: reachable from this machine alone)\n");
  std::string mission;
  for (int k = 0; k < 60; ++k) mission += "find the red buoy then say \"found " + std::to_string(k) + "\"\n";
  httplib::Client ready("127.0.0.1", child.port);
  auto health = ready.Get("/healthz");
  ASSERT_TRUE(health && health->status == 200);
  int status = 0;
  std::thread request([&] {
    httplib::Client c("127.0.0.1", child.port);
    c.set_read_timeout(60, 0);
    if (auto res = c.Post("/api/compile", text_request(mission).dump(), "application/json")) status = res->status;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // the request is in flight
  ::kill(child.pid, GetParam());
  request.join();
  EXPECT_EQ(status, 200) << "the in-flight request was not answered";
  EXPECT_EQ(exit_status(child), 0);
}

INSTANTIATE_TEST_SUITE_P(Signals, ServerBinary, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM"); });

}  // namespace
}  // namespace nlbtc
