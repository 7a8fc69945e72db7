#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "nlbtc/io.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/sema.hpp"

namespace nlbtc {
namespace {

const std::string kRoot = NLBTC_SOURCE_DIR;

// Routine calls need their definitions to validate; give each r<k> a body.
std::string with_routine_definitions(const std::string& lf) {
  std::set<std::string> routines;
  for (std::size_t at = lf.find("( run "); at != std::string::npos; at = lf.find("( run ", at + 1)) {
    const std::size_t begin = at + 6;
    routines.insert(lf.substr(begin, lf.find(' ', begin) - begin));
  }
  std::string program;
  for (const std::string& name : routines) program += "( subtree " + name + " ( seq ( gate ) ) )\n";
  return program + lf + "\n";
}

void expect_every_lf_valid(const std::string& corpus_path) {
  const std::string schema_path = kRoot + "/data/schema/robot.xml";
  SourceFile schema_file(schema_path, read_file(schema_path));
  DiagnosticList schema_diagnostics;
  const std::optional<Schema> schema = load_schema(schema_file, schema_diagnostics);
  ASSERT_TRUE(schema.has_value()) << render_all(schema_diagnostics, schema_file);

  const std::string corpus = read_file(corpus_path);
  int line_number = 0;
  std::size_t begin = 0;
  while (begin < corpus.size()) {
    const std::size_t end = corpus.find('\n', begin);
    const std::string line = corpus.substr(begin, end - begin);
    begin = end == std::string::npos ? corpus.size() : end + 1;
    ++line_number;
    const std::size_t tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << corpus_path << ":" << line_number;
    SourceFile lf(corpus_path + ":" + std::to_string(line_number), with_routine_definitions(line.substr(tab + 1)));
    DiagnosticList diagnostics;
    const ast::Program program = parse_lf(lf, diagnostics);
    if (!diagnostics.has_errors()) validate(program, *schema, diagnostics);
    EXPECT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, lf);
  }
  EXPECT_GT(line_number, 0);
}

TEST(GeneratedCorpora, EveryTrainLfParsesAndValidates) {
  expect_every_lf_valid(kRoot + "/data/generated/train.tsv");
}

TEST(GeneratedCorpora, EveryHeldOutLfParsesAndValidates) {
  expect_every_lf_valid(kRoot + "/data/generated/heldout.tsv");
}

}  // namespace
}  // namespace nlbtc
