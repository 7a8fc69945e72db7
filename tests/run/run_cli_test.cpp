// `nlbtc run` end to end: the binary compiles an LF file, dry-runs it in
// BehaviorTree.CPP, prints the steps with simulated times and exits with the
// tree's result.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "nlbtc/io.hpp"

namespace {

namespace fs = std::filesystem;

struct Ran {
  int exit_code = -1;
  std::string out;
  std::string err;
};

Ran run_nlbtc(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("nlbtc-run-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "out.txt").string();
  const std::string err = (dir / "err.txt").string();
  const std::string command =
      std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR + "/nlbtc run " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  Ran ran{WIFEXITED(status) ? WEXITSTATUS(status) : -1, nlbtc::read_file(out), nlbtc::read_file(err)};
  fs::remove_all(dir);
  return ran;
}

std::string write_lf(const std::string& name, const std::string& lf) {
  const fs::path path = fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".lf");
  std::ofstream(path) << lf;
  return path.string();
}

const char* kMission =
    "( seq ( timeout ( 30 s ) ( retry -1 ( find ( val lambda ( $0 ( \"flare\" ) ) ) ) ) )"
    " ( fallback ( grab ( val lambda ( $0 ( \"flare\" ) ) ) ) ( say ( words lambda ( $0 ( \"missed\" ) ) ) ) ) )\n";

TEST(RunCli, PrintsEachStepAndExitsWithTheTreesResult) {
  const std::string lf = write_lf("mission", kMission);
  const Ran ok = run_nlbtc("--lf " + lf);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out,
            "t=0s      timeout 30s starts\n"
            "t=0s      1. Find val=flare ...\n"
            "t=1s      1. Find -> SUCCESS\n"
            "t=1s      2. Grab val=flare ...\n"
            "t=2s      2. Grab -> SUCCESS\n"
            "t=2s      tree SUCCESS after 2 steps\n");

  // The grab fails: the fallback says "missed", and the tree still succeeds.
  const Ran grab_fails = run_nlbtc("--lf " + lf + " --fail grab");
  EXPECT_EQ(grab_fails.exit_code, 0) << grab_fails.err;
  EXPECT_NE(grab_fails.out.find("3. Say words=missed ..."), std::string::npos) << grab_fails.out;

  // The flare is never found: 30 attempts, the timeout fires at 30 s, the tree fails.
  const Ran lost = run_nlbtc("--lf " + lf + " --fail Find,Say --action-time 1");
  EXPECT_EQ(lost.exit_code, 1) << lost.err;
  EXPECT_NE(lost.out.find("t=30s     timeout 30s is up: halting what runs\n"), std::string::npos) << lost.out;
  EXPECT_NE(lost.out.find("t=30s     tree FAILURE after 30 steps\n"), std::string::npos) << lost.out;

  // --fail-at 1: the first attempt fails, the second finds it.
  const Ran retried = run_nlbtc("--lf " + lf + " --fail-at 1");
  EXPECT_EQ(retried.exit_code, 0) << retried.err;
  EXPECT_NE(retried.out.find("t=1s      1. Find -> FAILURE\nt=1s      2. Find val=flare ...\n"), std::string::npos)
      << retried.out;
  fs::remove(lf);
}

TEST(RunCli, RunsXmlAndReportsWhatCannotRun) {
  const std::string lf = write_lf("forever", "( repeat -1 ( gate ) )\n");
  const Ran forever = run_nlbtc("--lf " + lf + " --max-time 5");
  EXPECT_EQ(forever.exit_code, 3) << forever.err;
  EXPECT_NE(forever.out.find("still running after 5s: halted"), std::string::npos) << forever.out;
  fs::remove(lf);

  const Ran xml = run_nlbtc(std::string(NLBTC_SOURCE_DIR) + "/examples/mission.xml");
  EXPECT_EQ(xml.exit_code, 0) << xml.err;

  const std::string bad = write_lf("bad", "( seq ( mvoe ) )\n");
  const Ran errors = run_nlbtc("--lf " + bad);
  EXPECT_EQ(errors.exit_code, 2);
  EXPECT_NE(errors.err.find("unknown action \"mvoe\""), std::string::npos) << errors.err;
  fs::remove(bad);
}

}  // namespace
