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
  // The time limit is not what this test is about: a loaded CI machine once took
  // over the default 10 s for this mission and answered 503.
  start_binary(child, "--time-limit 300000");
  ASSERT_NE(child.port, 0) << "startup line: " << child.first_line;
  EXPECT_EQ(child.first_line, "nlbtc serve: listening on http://127.0.0.1:" + std::to_string(child.port) +
                                  "/ (loopback only: reachable from this machine alone)\n");
  std::string mission;
  for (int k = 0; k < 150; ++k) mission += "find the red buoy then say \"found " + std::to_string(k) + "\"\n";
  // One keep-alive connection: after /healthz the server's worker is waiting on
  // it, so the mission sent next is read from it even once the listener has
  // stopped; the signal then comes while that request is in flight.
  httplib::Client c("127.0.0.1", child.port);
  c.set_keep_alive(true);
  c.set_read_timeout(300, 0);
  auto health = c.Get("/healthz");
  ASSERT_TRUE(health && health->status == 200);
  int status = 0;
  std::string body;
  std::thread request([&] {
    if (auto res = c.Post("/api/compile", text_request(mission).dump(), "application/json")) {
      status = res->status;
      body = res->body;
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the request is sent and being compiled
  ::kill(child.pid, GetParam());
  request.join();
  EXPECT_EQ(status, 200) << "the in-flight request was not answered: " << body.substr(0, 300);
  EXPECT_EQ(exit_status(child), 0);
}

INSTANTIATE_TEST_SUITE_P(Signals, ServerBinary, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM"); });

}  // namespace
}  // namespace nlbtc
