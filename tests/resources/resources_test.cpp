// Where the shipped schema and model are found (include/nlbtc/resources.hpp):
// the lookup order, and a binary copied out of its build tree.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "nlbtc/io.hpp"
#include "nlbtc/resources.hpp"

namespace nlbtc {
namespace {

namespace fs = std::filesystem;

class Resources : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nlbtc-resources-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // An empty file at dir_/relative (its parents created).
  fs::path touch(const fs::path& relative) const {
    fs::create_directories((dir_ / relative).parent_path());
    std::ofstream(dir_ / relative) << "";
    return dir_ / relative;
  }

  struct Run {
    int exit_code = -1;
    std::string err;
  };
  // Runs `executable args` with NLBTC_DATA_DIR set to data_dir (unset when empty).
  Run run(const fs::path& executable, const std::string& args, const std::string& data_dir = "") const {
    const std::string env = data_dir.empty() ? "env -u NLBTC_DATA_DIR " : "env NLBTC_DATA_DIR='" + data_dir + "' ";
    const std::string err = (dir_ / "stderr.txt").string();
    const std::string command = env + NLBTC_TEST_EMULATOR + executable.string() + " " + args + " >/dev/null 2>" + err;
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(err)};
  }

  // A copy of the nlbtc binary at dir_/relative.
  fs::path copy_nlbtc(const fs::path& relative) const {
    fs::create_directories((dir_ / relative).parent_path());
    fs::copy_file(fs::path(NLBTC_BINARY_DIR) / "nlbtc", dir_ / relative);
    return dir_ / relative;
  }

  fs::path dir_;
};

const std::string kSchema(kDefaultSchema);

TEST_F(Resources, DataDirComesFirstThenShareBesideTheExecutable) {
  const fs::path exe = dir_ / "prefix" / "bin" / "app";
  const fs::path data = touch("data/" + kSchema);
  const fs::path share = touch("prefix/share/nlbtc/" + kSchema);
  ResourceSearch search = search_resource(kSchema, exe.string(), (dir_ / "data").c_str());
  ASSERT_EQ(search.searched.size(), 2u);  // not in a build tree: no source-tree candidate
  EXPECT_EQ(search.searched[0], data.string());
  EXPECT_EQ(search.searched[1], share.string());
  EXPECT_EQ(search.found, data.string());

  search = search_resource(kSchema, exe.string(), nullptr);
  ASSERT_EQ(search.searched.size(), 1u);
  EXPECT_EQ(search.found, share.string());

  fs::remove(share);
  search = search_resource(kSchema, exe.string(), nullptr);
  EXPECT_EQ(search.found, "");
}

TEST_F(Resources, SourceTreeOnlyFromInsideTheBuildTreeThatNamesIt) {
  std::ofstream(dir_ / kBuildTreeMarker) << "/the/source/tree\nwritten by CMake\n";
  const ResourceSearch inside = search_resource(kSchema, (dir_ / "tests" / "x" / "test").string(), nullptr);
  ASSERT_EQ(inside.searched.size(), 2u);
  EXPECT_EQ(inside.searched[1], "/the/source/tree/data/schema/robot.xml");
  EXPECT_EQ(search_resource(kDefaultModel, (dir_ / "nlbtc").string(), nullptr).searched[1],
            "/the/source/tree/model/robot.nlbtc");
  const ResourceSearch outside = search_resource(kSchema, "/elsewhere/bin/nlbtc", nullptr);
  ASSERT_EQ(outside.searched.size(), 1u);
  EXPECT_EQ(outside.searched[0], "/elsewhere/share/nlbtc/schema/robot.xml");
}

TEST_F(Resources, ExplicitPathIsUsedAsGiven) {
  EXPECT_EQ(find_resource(kDefaultSchema, "/no/such/schema.xml"), "/no/such/schema.xml");
}

// The error a copied binary gives names every place it looked, and not the
// build machine's source tree.
TEST_F(Resources, CopiedBinaryDoesNotReadTheSourceTree) {
  const fs::path exe = copy_nlbtc("bin/nlbtc");
  const std::string lf = touch("m.lf").string();
  const Run r = run(exe, "--lf " + lf);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "nlbtc: error: cannot find schema/robot.xml; looked in:\n  " + (dir_ / "share/nlbtc/schema/robot.xml").string() +
                       "\nset NLBTC_DATA_DIR to a directory holding schema/robot.xml or name the file explicitly\n");
  EXPECT_EQ(r.err.find(NLBTC_SOURCE_DIR), std::string::npos);
}

TEST_F(Resources, CopiedBinaryReadsNlbtcDataDir) {
  const fs::path exe = copy_nlbtc("bin/nlbtc");
  fs::create_directories(dir_ / "data/schema");
  fs::copy_file(fs::path(NLBTC_SOURCE_DIR) / "data/schema/robot.xml", dir_ / "data/schema/robot.xml");
  const std::string lf = (dir_ / "m.lf").string();
  std::ofstream(lf) << "( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) )\n";
  const Run r = run(exe, "--lf " + lf, (dir_ / "data").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST_F(Resources, InstalledLayoutReadsShareNlbtc) {
  const fs::path exe = copy_nlbtc("prefix/bin/nlbtc");
  fs::create_directories(dir_ / "prefix/share/nlbtc/schema");
  fs::copy_file(fs::path(NLBTC_SOURCE_DIR) / "data/schema/robot.xml", dir_ / "prefix/share/nlbtc/schema/robot.xml");
  const std::string lf = (dir_ / "m.lf").string();
  std::ofstream(lf) << "( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) )\n";
  const Run r = run(exe, "--lf " + lf);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace nlbtc
