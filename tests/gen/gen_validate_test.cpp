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

Schema load_default_schema() {
  const std::string schema_path = kRoot + "/data/schema/robot.xml";
  SourceFile schema_file(schema_path, read_file(schema_path));
  DiagnosticList diagnostics;
  std::optional<Schema> schema = load_schema(schema_file, diagnostics);
  EXPECT_TRUE(schema.has_value()) << render_all(diagnostics, schema_file);
  return schema.value_or(Schema{});
}

// Rendered errors of one LF (with its routines defined); empty when it is valid.
std::string lf_errors(const Schema& schema, const std::string& name, const std::string& logical_form) {
  SourceFile lf(name, with_routine_definitions(logical_form));
  DiagnosticList diagnostics;
  const ast::Program program = parse_lf(lf, diagnostics);
  if (!diagnostics.has_errors()) validate(program, schema, diagnostics);
  return diagnostics.has_errors() ? render_all(diagnostics, lf) : std::string();
}

void expect_every_lf_valid(const std::string& corpus_path) {
  const Schema schema = load_default_schema();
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
    EXPECT_EQ(lf_errors(schema, corpus_path + ":" + std::to_string(line_number), line.substr(tab + 1)), "");
  }
  EXPECT_GT(line_number, 0);
}

// The harness itself must be able to fail: a wrong port, a zero count and a
// malformed form are each caught.
TEST(GeneratedCorpora, HarnessRejectsInvalidLfs) {
  const Schema schema = load_default_schema();
  EXPECT_NE(lf_errors(schema, "a", "( seq ( fallback ( move ( speed lambda ( $0 ( s0 ) ) ) ) ( gate ) ) )"), "");
  EXPECT_NE(lf_errors(schema, "b", "( seq ( repeat 0 ( gate ) ) )"), "");
  EXPECT_NE(lf_errors(schema, "c", "( seq ( retry 2 ( gate ) )"), "");
  EXPECT_EQ(lf_errors(schema, "d", "( seq ( retry 2 ( run r0 ) ) ( gate ) )"), "");
}

TEST(GeneratedCorpora, EveryTrainLfParsesAndValidates) {
  expect_every_lf_valid(kRoot + "/data/generated/train.tsv");
}

TEST(GeneratedCorpora, EveryHeldOutLfParsesAndValidates) {
  expect_every_lf_valid(kRoot + "/data/generated/heldout.tsv");
}

}  // namespace
}  // namespace nlbtc
