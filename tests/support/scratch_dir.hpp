// A test fixture with its own scratch folder, and the one way the CLI tests run
// a program: a shell command line with stdout and stderr captured to files in
// that folder (the tests that run nlbtc, listen, or the tools that make audio).
// Header-only; the suites include it by relative path.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "nlbtc/io.hpp"

namespace nlbtc::test {

struct RunResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out;
  std::string err;
};

class ScratchDirTest : public ::testing::Test {
 protected:
  // `prefix` names the suite in the folder's name (nlbtc-<prefix>-<pid>-<test>).
  explicit ScratchDirTest(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("nlbtc-" + prefix_ + "-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& dir() const { return dir_; }

  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }

  // Runs a helper tool (espeak-ng, sox ...); the test fails if it does.
  void shell(const std::string& command) const {
    const int status = std::system((command + " 2>" + path("tool-stderr.txt")).c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command << "\n" << read_file(path("tool-stderr.txt"));
  }

  // Runs `command_line` (already shell-quoted, with its own stdin redirection)
  // with stdout and stderr captured.
  RunResult capture(const std::string& command_line) const {
    const std::string command = command_line + " >" + path("stdout.txt") + " 2>" + path("stderr.txt");
    const int status = std::system(command.c_str());
    RunResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_file(path("stdout.txt"));
    result.err = read_file(path("stderr.txt"));
    return result;
  }

 private:
  std::string prefix_;
  std::filesystem::path dir_;
};

}  // namespace nlbtc::test
