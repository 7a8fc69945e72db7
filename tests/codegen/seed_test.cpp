// Every seed LF that parses and validates must compile to XML that passes the
// BT.CPP structural rules, tick its actions in LF order, and survive the
// --emit lf round trip. Off-schema and malformed lines must be rejected.
#include <gtest/gtest.h>

#include <sstream>

#include "btcpp_rules.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

using namespace nlbtc::testing;

struct SeedLine {
  std::string where;  // "train_data.txt:12"
  std::string lf;
};

// The LF half of each line; a line without a TAB is split before "( seq", as
// the seed README describes.
std::vector<SeedLine> seed_lines() {
  std::vector<SeedLine> lines;
  for (const char* file : {"train_data.txt", "test_data.txt"}) {
    std::istringstream in(read_text(std::string(NLBTC_SOURCE_DIR) + "/data/seed/" + file));
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      const std::size_t tab = line.find('\t');
      const std::size_t start = tab != std::string::npos ? tab + 1 : line.find("( seq");
      lines.push_back({std::string(file) + ":" + std::to_string(number),
                       start == std::string::npos ? std::string() : line.substr(start)});
    }
  }
  return lines;
}

// What the mock ticker must see for a valid seed LF: every action of the flat
// sequence once, in order, with its ports as written in the LF.
std::vector<std::string> expected_ticks(const ast::Node& body, const Schema& schema) {
  std::vector<std::string> ticks;
  for (const ast::NodePtr& child : std::get<ast::Sequence>(body.data).children) {
    const auto& action = std::get<ast::Action>(child->data);
    const ActionSpec* spec = schema.find_by_lf_name(action.name);
    std::string entry = spec->node_id;
    for (const ast::Param& param : action.params) {
      entry += " " + spec->find_port_by_lf_name(param.name)->name + "=";
      if (const auto* p = std::get_if<ast::Placeholder>(&param.value.data)) {
        entry += "{s" + std::to_string(p->index) + "}";
      }
    }
    for (const PortSpec& port : spec->ports) {
      if (port.default_value && action.params.empty()) entry += " " + port.name + "=" + *port.default_value;
    }
    ticks.push_back(entry);
  }
  return ticks;
}

TEST(SeedData, EveryValidLfCompilesTicksInOrderAndRoundTrips) {
  const Schema schema = default_schema();
  int parse_failures = 0;
  int schema_failures = 0;
  int compiled = 0;
  for (const SeedLine& line : seed_lines()) {
    SourceFile source(line.where, line.lf);
    DiagnosticList diagnostics;
    const ast::Program program = parse_lf(source, diagnostics);
    if (diagnostics.has_errors()) {
      ++parse_failures;
      continue;
    }
    validate(program, schema, diagnostics);
    if (diagnostics.has_errors()) {
      ++schema_failures;
      continue;
    }
    ++compiled;
    ASSERT_EQ(program.forms.size(), 1u) << line.where;
    const std::string xml = emit_xml(program, schema);
    EXPECT_EQ(check_btcpp_rules(xml), std::vector<std::string>{}) << line.where << "\n" << xml;
    EXPECT_EQ(check_btcpp_rules(emit_xml(program, schema, {.format = XmlFormat::V3}), {.format = "3"}),
              std::vector<std::string>{})
        << line.where;
    const TickResult run = mock_tick(xml);
    EXPECT_TRUE(run.success) << line.where;
    EXPECT_EQ(run.ticks, expected_ticks(*program.forms[0].body, schema)) << line.where;

    const std::string canonical = emit_lf(program);
    SourceFile again(line.where + " (emit lf)", canonical);
    DiagnosticList reparse_diagnostics;
    const ast::Program reparsed = parse_lf(again, reparse_diagnostics);
    EXPECT_FALSE(reparse_diagnostics.has_errors()) << render_all(reparse_diagnostics, again);
    EXPECT_TRUE(ast::same_structure(program, reparsed)) << line.where << "\n" << canonical;
    EXPECT_EQ(emit_lf(reparsed), canonical) << line.where;
  }
  // Measured on the published seed (1250 lines): 11 LFs name an action or
  // parameter outside the schema (rotate, clean.pitch, say.obj, ...).
  EXPECT_EQ(compiled + parse_failures + schema_failures, 1250);
  EXPECT_EQ(schema_failures, 11);
  EXPECT_GE(compiled, 1220);
  std::cout << "seed LFs: " << compiled << " compiled, " << parse_failures << " malformed, " << schema_failures
            << " off-schema\n";
}

// The seed's own layout with spacing normalised (some lines have doubled or
// missing spaces around parentheses), so the canonical LF must equal it.
std::string seed_layout(const std::string& lf) {
  std::string spaced;
  for (const char c : lf) {
    if (c == '(' || c == ')') {
      spaced += ' ';
      spaced += c;
      spaced += ' ';
    } else {
      spaced += c == '\t' || c == '\r' ? ' ' : c;
    }
  }
  std::string out;
  for (const char c : spaced) {
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += c;
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out + "\n";
}

TEST(SeedData, CanonicalLfIsTheSeedLayout) {
  int checked = 0;
  for (const SeedLine& line : seed_lines()) {
    SourceFile source(line.where, line.lf);
    DiagnosticList diagnostics;
    const ast::Program program = parse_lf(source, diagnostics);
    if (diagnostics.has_errors()) continue;
    EXPECT_EQ(emit_lf(program), seed_layout(line.lf)) << line.where;
    ++checked;
  }
  EXPECT_GT(checked, 1200);
}

// The seed names plain axes only (their numbers are used as given), so motion
// resolution must leave every valid seed LF compiling to the very same XML,
// AST dump and LF.
TEST(SeedData, MotionResolutionLeavesEverySeedTreeAsItWas) {
  const Schema schema = default_schema();
  int checked = 0;
  for (const SeedLine& line : seed_lines()) {
    SourceFile source(line.where, line.lf);
    DiagnosticList diagnostics;
    ast::Program program = parse_lf(source, diagnostics);
    if (diagnostics.has_errors()) continue;
    validate(program, schema, diagnostics);
    if (diagnostics.has_errors()) continue;
    const std::string xml = emit_xml(program, schema);
    const std::string dump = emit_ast(program, line.where);
    const std::string lf = emit_lf(program);
    resolve_motion(program, schema, diagnostics);
    EXPECT_FALSE(diagnostics.has_errors()) << line.where << "\n" << render_all(diagnostics, source);
    EXPECT_EQ(emit_xml(program, schema), xml) << line.where;
    EXPECT_EQ(emit_ast(program, line.where), dump) << line.where;
    EXPECT_EQ(emit_lf(program), lf) << line.where;
    ++checked;
  }
  EXPECT_GE(checked, 1220);
}

}  // namespace
}  // namespace nlbtc
