// `nlbtc score` end to end with the shipped model, on seed-phrased commands
// the model must get right (they are in data/eval/typed_commands.tsv), plus one
// row whose expected tree is deliberately not what the command says.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "nlbtc/io.hpp"

namespace {

namespace fs = std::filesystem;

struct ScoreRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

class ScoreCli : public ::testing::Test {
 protected:
  fs::path dir_ = fs::temp_directory_path() / ("nlbtc-score-" + std::to_string(::getpid()) + "-" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { fs::create_directories(dir_); }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& text) const {
    std::ofstream((dir_ / name).string(), std::ios::binary) << text;
    return (dir_ / name).string();
  }
  ScoreRun score(const std::string& args) const {
    const std::string out = (dir_ / "out").string();
    const std::string err = (dir_ / "err").string();
    const int status = std::system((std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR + "/nlbtc score " + args + " >" + out + " 2>" + err).c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, nlbtc::read_file(out), nlbtc::read_file(err)};
  }
};

const char* kRows =
    "seed\tfind the red buoy then do the gate task\t( seq ( find ( val lambda ( $0 ( \"red buoy\" ) ) ) ) ( gate ) )\t=\n"
    "seed\tsay hi then say bye\t( seq ( say ( words lambda ( $0 ( \"hi\" ) ) ) ) ( say ( words lambda ( $1 ( \"bye\" ) ) ) ) )\t=\n"
    "seed\troll 360 degrees\t( seq ( move ( roll lambda ( $0 ( 360 ) ) ) ) )\t=\n"
    "seed\tdo the gate task\t( seq ( goal ) )\t=\n";

TEST_F(ScoreCli, ShippedModelOnSeedPhrasedCommands) {
  const std::string tsv = file("t.tsv", kRows);
  const ScoreRun r = score(tsv + " --errors");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, tsv + ":4: [seed] do the gate task\n"
                         "  want: Sequence[ Goal ]\n"
                         "  got:  Sequence[ Gate ]\n"
                         "fully right: 3/4 = 75.0% (FLU trees)\n"
                         "  seed  3/4 = 75.0%\n"
                         "out-of-scope commands refused: 0/0 = -\n"
                         "in-scope commands wrongly refused: 0/4 = 0.0%\n");
  const ScoreRun frd = score(tsv + " --frame FRD");
  EXPECT_EQ(frd.exit_code, 0) << frd.err;
  EXPECT_NE(frd.out.find("fully right: 3/4 = 75.0% (FRD trees)\n"), std::string::npos) << frd.out;
}

// An FRD schema (nlbtc_frame="FRD") scores against the FRD column without a flag;
// the FRD column of the first row is deliberately another tree to show which is used.
TEST_F(ScoreCli, FrdSchemaPicksTheFrdColumn) {
  const std::string tsv = file("frd.tsv",
                               "seed\troll 360 degrees\t( seq ( move ( roll lambda ( $0 ( 360 ) ) ) ) )\t( seq ( gate ) )\n"
                               "seed\tsay hi then say bye\t( seq ( say ( words lambda ( $0 ( \"hi\" ) ) ) ) ( say ( words "
                               "lambda ( $1 ( \"bye\" ) ) ) ) )\t=\n");
  const std::string frd_schema = std::string(NLBTC_SOURCE_DIR) + "/examples/schemas/auv-frd.xml";
  const ScoreRun by_schema = score(tsv + " --schema " + frd_schema);
  EXPECT_EQ(by_schema.exit_code, 0) << by_schema.err;
  EXPECT_NE(by_schema.out.find("fully right: 1/2 = 50.0% (FRD trees)\n"), std::string::npos) << by_schema.out;
  const ScoreRun flag_wins = score(tsv + " --schema " + frd_schema + " --frame FLU");
  EXPECT_NE(flag_wins.out.find("fully right: 2/2 = 100.0% (FLU trees)\n"), std::string::npos) << flag_wins.out;
  const ScoreRun default_schema = score(tsv);
  EXPECT_NE(default_schema.out.find("fully right: 2/2 = 100.0% (FLU trees)\n"), std::string::npos) << default_schema.out;
}

TEST_F(ScoreCli, MissingInputFileFails) {
  const std::string missing = (dir_ / "missing.tsv").string();
  const ScoreRun r = score(missing);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "nlbtc: error: " + missing + ": cannot open: No such file or directory\n");
}

TEST_F(ScoreCli, BadExpectedTreeIsALocatedErrorAndExitsOne) {
  const std::string tsv = file("bad.tsv", std::string(kRows) + "seed\tfly away\t( seq ( fly ) )\t=\n");
  const ScoreRun r = score(tsv);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(tsv + ":5:23: error: in the expected tree: unknown action \"fly\""), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("fully right: 3/4 = 75.0% (FLU trees)\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rows left out (errors above): 1\n"), std::string::npos) << r.out;
}

TEST_F(ScoreCli, UnknownFrameIsAUsageError) {
  const ScoreRun r = score(file("t.tsv", kRows) + " --frame NED");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.out, "");
}

}  // namespace
