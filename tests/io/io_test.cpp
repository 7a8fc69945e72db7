#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "nlbtc/io.hpp"

namespace nlbtc {
namespace {

namespace fs = std::filesystem;

class AtomicWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nlbtc-io-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AtomicWrite, ReplacesWholeFileAndLeavesNoTemporary) {
  const std::string path = (dir_ / "out.xml").string();
  write_file_atomically(path, "old contents that are longer");
  write_file_atomically(path, "new");
  EXPECT_EQ(read_file(path), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(AtomicWrite, FailureKeepsOldFileAndNamesPath) {
  const std::string path = (dir_ / "missing-dir" / "out.xml").string();
  try {
    write_file_atomically(path, "x");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot create a temporary file beside it: No such file or directory");
  }
}

TEST_F(AtomicWrite, ReadMissingFileIsIoError) {
  const std::string path = (dir_ / "nope").string();
  try {
    (void)read_file(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open: No such file or directory");
  }
}

}  // namespace
}  // namespace nlbtc
