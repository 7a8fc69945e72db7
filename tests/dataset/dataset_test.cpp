#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "nlbtc/dataset.hpp"

namespace nlbtc {
namespace {

// A missing input is a failure of the test that needs it, never an empty file.
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

TEST(ReadCorpus, SplitsAtTabAndSqueezesSpaces) {
  SourceFile file("c.tsv", "move  s0 feet\t( seq  ( gate ) ) \n\nsay s0\t( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) )\n");
  DiagnosticList diags;
  const Corpus corpus = read_corpus(file, diags);
  ASSERT_EQ(corpus.examples.size(), 2u);
  EXPECT_EQ(corpus.examples[0].utterance, "move s0 feet");
  EXPECT_EQ(corpus.examples[0].logical_form, "( seq ( gate ) )");
  EXPECT_EQ(corpus.examples[0].lf_column, 15);
  EXPECT_EQ(corpus.examples[1].line, 3);
  EXPECT_TRUE(diags.all().empty());
}

TEST(ReadCorpus, RecoversMissingTabWithWarning) {
  SourceFile file("c.tsv", "do gate ( seq ( gate ) )\n");
  DiagnosticList diags;
  const Corpus corpus = read_corpus(file, diags);
  ASSERT_EQ(corpus.examples.size(), 1u);
  EXPECT_EQ(corpus.examples[0].utterance, "do gate");
  EXPECT_EQ(corpus.examples[0].logical_form, "( seq ( gate ) )");
  EXPECT_TRUE(corpus.examples[0].tab_recovered);
  EXPECT_EQ(render_all(diags, file),
            "c.tsv:1:9: warning: line has no TAB; logical form taken to start here\n"
            "do gate ( seq ( gate ) )\n"
            "        ^\n");
}

TEST(ReadCorpus, RecoversTabInsideTheLogicalForm) {
  SourceFile file("c.tsv", "flatten s0 ( seq ( flatten ( num lambda\t( $0 ( s0 ) ) ) ) )\n");
  DiagnosticList diags;
  const Corpus corpus = read_corpus(file, diags);
  ASSERT_EQ(corpus.examples.size(), 1u);
  EXPECT_EQ(corpus.examples[0].utterance, "flatten s0");
  EXPECT_EQ(corpus.examples[0].logical_form, "( seq ( flatten ( num lambda ( $0 ( s0 ) ) ) ) )");
  EXPECT_EQ(corpus.examples[0].lf_column, 12);
  ASSERT_EQ(diags.all().size(), 1u);
  EXPECT_EQ(diags.all()[0].message, "TAB stands inside the logical form; logical form taken to start here");
}

TEST(ReadCorpus, ReportsEveryUnusableLine) {
  SourceFile file("c.tsv", "no logical form here\n\t( seq ( gate ) )\nok\t( seq ( gate ) )\nutterance only\t  \n");
  DiagnosticList diags;
  const Corpus corpus = read_corpus(file, diags);
  ASSERT_EQ(corpus.examples.size(), 1u);
  EXPECT_EQ(corpus.examples[0].line, 3);
  ASSERT_EQ(diags.error_count(), 3u);
  EXPECT_EQ(diags.all()[0].message,
            "expected \"utterance<TAB>logical form\", found no TAB and no \"(\" to split at; line skipped");
  EXPECT_EQ(diags.all()[1].message, "empty utterance; line skipped");
  EXPECT_EQ(diags.all()[2].range.begin.line, 4);
  EXPECT_EQ(diags.all()[2].message, "empty logical form; line skipped");
}

TEST(Corrections, ApplyOnlyWhenPublishedTextMatches) {
  SourceFile corpus_file("train.tsv", "a s0\t( seq ( gate ) )\nb s0\t( seq ( goal ) )\nc\t( seq (s0 )\n");
  SourceFile corrections_file("fix.tsv",
                              "# line\tpublished\tcorrected\treason\n"
                              "1\t( seq ( gate ) )\t( seq ( goal ) )\tutterance says goal\n"
                              "2\t( seq ( gate ) )\t( seq ( gate ) )\tstale row\n"
                              "3\t( seq (s0 )\tDROP\tunrecoverable\n"
                              "9\t( seq )\t( seq )\tno such line\n");
  DiagnosticList diags;
  Corpus corpus = read_corpus(corpus_file, diags);
  const auto corrections = read_corrections(corrections_file, diags);
  ASSERT_EQ(corrections.size(), 4u);
  EXPECT_EQ(apply_corrections(corpus, corrections, corrections_file, diags), 2);
  ASSERT_EQ(corpus.examples.size(), 2u);
  EXPECT_EQ(corpus.examples[0].logical_form, "( seq ( goal ) )");
  EXPECT_EQ(corpus.examples[1].logical_form, "( seq ( goal ) )");
  ASSERT_EQ(diags.error_count(), 2u);
  EXPECT_EQ(diags.all()[0].message, "published LF of line 2 does not match: file has \"( seq ( goal ) )\"");
  EXPECT_EQ(diags.all()[0].range.begin.line, 3);
  EXPECT_EQ(diags.all()[1].message, "line 9 of train.tsv holds no example to correct");
}

TEST(Corrections, RejectsMalformedRows) {
  SourceFile file("fix.tsv", "x\ta\tb\tc\n2\ta\tb\n3\ta\tb\t\n4\ta\tb\tok\n4\ta\tb\tagain\n");
  DiagnosticList diags;
  const auto corrections = read_corrections(file, diags);
  EXPECT_EQ(corrections.size(), 1u);
  ASSERT_EQ(diags.error_count(), 4u);
  EXPECT_EQ(render(diags.all()[0], file),
            "fix.tsv:1:1: error: expected a positive line number, found \"x\"\nx\ta\tb\tc\n^\n");
  EXPECT_EQ(diags.all()[1].message,
            "expected 4 TAB-separated fields (LINE, PUBLISHED LF, CORRECTED LF, REASON), found 3");
  EXPECT_EQ(diags.all()[2].message, "correction of line 3 gives no reason");
  EXPECT_EQ(diags.all()[3].message, "line 4 is corrected twice");
}

// The copies in data/seed must stay byte-identical to the published release
// (data/seed/SHA256SUMS pins the same bytes; ctest runs `sha256sum -c` on it).
TEST(SeedData, CopiesAreThePublishedBytes) {
  const struct {
    const char* name;
    unsigned long crc;
    std::size_t size;
  } files[] = {{"train_data.txt", 0x4084f4adUL, 258083}, {"test_data.txt", 0xb68acd8cUL, 66395}};
  for (const auto& f : files) {
    const std::string copy = read_file(std::string(NLBTC_SOURCE_DIR) + "/data/seed/" + f.name);
    EXPECT_EQ(copy.size(), f.size) << f.name;
    EXPECT_EQ(crc32(0L, reinterpret_cast<const Bytef*>(copy.data()), static_cast<uInt>(copy.size())), f.crc) << f.name;
  }
}

TEST(SeedData, LoaderSeesEveryPublishedLine) {
  DiagnosticList diags;
  SourceFile train("train_data.txt", read_file(std::string(NLBTC_SOURCE_DIR) + "/data/seed/train_data.txt"));
  SourceFile test("test_data.txt", read_file(std::string(NLBTC_SOURCE_DIR) + "/data/seed/test_data.txt"));
  EXPECT_EQ(read_corpus(train, diags).examples.size(), 1000u);
  EXPECT_EQ(read_corpus(test, diags).examples.size(), 250u);
  EXPECT_EQ(diags.error_count(), 0u);
  // Seven lines lost their TAB; five have it inside the LF.
  EXPECT_EQ(diags.all().size(), 12u);
}

}  // namespace
}  // namespace nlbtc
