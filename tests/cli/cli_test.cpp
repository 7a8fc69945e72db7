// End-to-end tests of the nlbtc binary: exit codes, stdin, atomic -o, check.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nlbtc/io.hpp"

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nlbtc-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }

  // Runs nlbtc with `args` (already shell-quoted), stdin from `stdin_text`.
  RunResult run(const std::string& args, const std::string& stdin_text = "") const {
    const std::string in = write("stdin.txt", stdin_text);
    const std::string command = std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR + "/nlbtc " + args + " <" + in + " >" +
                                path("stdout.txt") + " 2>" + path("stderr.txt");
    const int status = std::system(command.c_str());
    RunResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = nlbtc::read_file(path("stdout.txt"));
    result.err = nlbtc::read_file(path("stderr.txt"));
    return result;
  }

  fs::path dir_;
};

const char* kGoodLf = "( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) ( say ( words lambda ( $0 ( \"gate passed\" ) ) ) ) )\n";

TEST_F(Cli, LfFromStdinToXml) {
  const RunResult r = run("--lf -", kGoodLf);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("<Move x=\"2.5\"/>"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("<Say words=\"gate passed\"/>"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST_F(Cli, TwoRunsAreByteIdentical) {
  const std::string lf = write("m.lf", kGoodLf);
  EXPECT_EQ(run("--lf " + lf + " -o " + path("a.xml")).exit_code, 0);
  EXPECT_EQ(run("--lf " + lf + " -o " + path("b.xml")).exit_code, 0);
  const std::string a = nlbtc::read_file(path("a.xml"));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, nlbtc::read_file(path("b.xml")));
}

TEST_F(Cli, ErrorsLeaveExistingOutputUntouched) {
  const std::string out = write("out.xml", "previous mission\n");
  const std::string lf = write("bad.lf", std::string(kGoodLf) + "( seq ( mvoe ( x lambda ( $0 ( 1 ) ) ) ) )\n");
  const RunResult r = run("--lf " + lf + " -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(lf + ":2:9: error: unknown action \"mvoe\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  EXPECT_EQ(nlbtc::read_file(out), "previous mission\n");
}

TEST_F(Cli, KeepGoingWritesTheGoodFormsAndExitsOne) {
  const std::string out = path("out.xml");
  const std::string lf = write("bad.lf", std::string(kGoodLf) + "( seq ( mvoe ) )\n( seq ( gate ) )\n");
  const RunResult r = run("--lf " + lf + " --keep-going -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  const std::string xml = nlbtc::read_file(out);
  EXPECT_NE(xml.find("<Move x=\"2.5\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Gate/>"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("mvoe"), std::string::npos) << xml;
}

TEST_F(Cli, EveryErrorOfTheFileIsReported) {
  const std::string lf = write("bad.lf", "( seq ( mvoe ) )\n( seq ( say ( wrds lambda ( $0 ( \"x\" ) ) ) ) )\n( seq ( move\n");
  const RunResult r = run("--lf " + lf);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(lf + ":1:9: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(lf + ":2:15: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(lf + ":3:13: error: expected \"(\" or \")\", found end of input"), std::string::npos) << r.err;
}

TEST_F(Cli, UsageAndIoErrorsExitTwo) {
  EXPECT_EQ(run("--lf " + path("missing.lf")).exit_code, 2);
  EXPECT_EQ(run("--lf - --emit yaml", kGoodLf).exit_code, 2);
  EXPECT_EQ(run("--lf - -o " + path("no/such/dir/out.xml"), kGoodLf).exit_code, 2);
  const RunResult r = run("--lf - --schema " + path("missing.xml"), kGoodLf);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path("missing.xml") + ": cannot open"), std::string::npos) << r.err;
}

TEST_F(Cli, EmitFormsAllWork) {
  for (const char* emit : {"ast", "lf", "dot", "xml"}) {
    const RunResult r = run(std::string("--lf - --emit ") + emit, kGoodLf);
    EXPECT_EQ(r.exit_code, 0) << emit << ": " << r.err;
    EXPECT_FALSE(r.out.empty()) << emit;
  }
  EXPECT_EQ(run("--lf - --emit lf", kGoodLf).out, kGoodLf);
}

TEST_F(Cli, DamagedModelIsAClearErrorNotACrash) {
  const std::string empty = write("empty.nlbtc", "");
  RunResult r = run("- --model " + empty, "say hi\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nlbtc: error: " + empty + ": empty file, not an nlbtc model\n");
  const std::string shipped = nlbtc::read_file(std::string(NLBTC_SOURCE_DIR) + "/model/robot.nlbtc");
  const std::string truncated = write("truncated.nlbtc", shipped.substr(0, 1000));
  r = run("- --model " + truncated, "say hi\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nlbtc: error: " + truncated + ": truncated (1000 of " + std::to_string(shipped.size()) + " bytes)\n");
}

TEST_F(Cli, UtterancesFromStdinUseTheShippedModel) {
  const RunResult r = run("- --emit lf", "Say \"hello\" then flatten 2.5\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "( seq ( say ( words lambda ( $0 ( \"hello\" ) ) ) ) ( flatten ( num lambda ( $1 ( 2.5 ) ) ) ) )\n");
}

TEST_F(Cli, CheckFindsEveryBrokenLineOfADataset) {
  const std::string tsv = write("d.tsv",
                                "move s0 in the x direction\t( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )\n"
                                "say s0\t( seq ( say ( words lambda ( $0 (s0 ) ) ) ) )\n"
                                "rotate s0 degrees\t( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )\n"
                                "do gate ( seq ( gate ) )\n");
  const RunResult r = run("check " + tsv);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, tsv + ": 4 example(s); 1 malformed, 1 off-schema, 0 with warnings, 1 without TAB, 0 unusable\n");
  EXPECT_NE(r.err.find(tsv + ":2:40: error: token \"(s0\" is not separated by spaces"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(tsv + ":3:27: error: unknown action \"rotate\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(tsv + ":4:9: warning: line has no TAB"), std::string::npos) << r.err;
}

}  // namespace

// The trainer is corpus-agnostic: a corpus in another meaning language
// (GeoQuery-style lambda calculus) trains, its malformed line is reported with
// its number and skipped, and eval's breakdown falls back from actions (which
// such forms do not have) to gold length.
TEST_F(Cli, TrainAndEvalWorkOnACorpusThatIsNotRobotLfs) {
  std::string corpus;
  for (int i = 0; i < 10; ++i) {
    corpus += "what is the capital of s0\t( capital:c s0 )\n";
    corpus += "which rivers run through s0\t( lambda $0 e ( and ( river:t $0 ) ( loc:t $0 s0 ) ) )\n";
    if (i == 3) corpus += "a line without any tab\n";
  }
  const std::string train = write("geo.tsv", corpus);
  const RunResult trained =
      run("train --train " + train + " --out " + path("geo.nlbtc") + " --epochs 60 --hidden 32 --quiet");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_NE(trained.err.find(train + ":9:1: error: expected \"utterance<TAB>logical form\""), std::string::npos)
      << trained.err;

  const std::string test = write("test.tsv",
                                 "what is the capital of s0\t( capital:c s0 )\n"
                                 "which rivers run through s0\t( lambda $0 e ( and ( river:t $0 ) ( loc:t $0 s0 ) ) )\n");
  const RunResult evaluated = run("eval --model " + path("geo.nlbtc") + " " + test);
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  EXPECT_EQ(evaluated.out,
            "exact match: 2/2 = 100.0%\n"
            "compiles under the schema: not applicable (no gold form of this corpus is a robot LF)\n"
            "by gold length:\n"
            "  1-10 tokens: 1/1 = 100.0%\n"
            "  11-20 tokens: 1/1 = 100.0%\n");
}
