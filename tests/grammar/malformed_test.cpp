// Golden diagnostics: each tests/grammar/malformed/NAME.lf has NAME.expected
// holding exactly what render_all prints for it. NLBTC_UPDATE_GOLDEN=1
// writes the .expected files instead (review the diff before committing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "nlbtc/parser.hpp"
#include "test_support.hpp"

namespace nlbtc {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(NLBTC_SOURCE_DIR) / "tests/grammar/malformed";

std::vector<fs::path> corpus_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    if (entry.path().extension() == ".lf") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Malformed, CorpusIsLargeEnough) { EXPECT_GE(corpus_files().size(), 15u); }

TEST(Malformed, EachFileGivesExactlyItsExpectedDiagnostics) {
  for (const fs::path& path : corpus_files()) {
    fs::path expected_path = path;
    expected_path.replace_extension(".expected");
    const SourceFile source(path.filename().string(), test::read_file(path.string()));
    DiagnosticList diagnostics;
    parse_lf(source, diagnostics);
    const char* update = std::getenv("NLBTC_UPDATE_GOLDEN");
    if (update != nullptr && std::string(update) == "1") {
      std::ofstream(expected_path, std::ios::binary) << render_all(diagnostics, source);
    }
    ASSERT_TRUE(fs::exists(expected_path)) << expected_path;
    EXPECT_TRUE(diagnostics.has_errors()) << path;
    EXPECT_EQ(render_all(diagnostics, source), test::read_file(expected_path.string())) << path;
  }
}

}  // namespace
}  // namespace nlbtc
