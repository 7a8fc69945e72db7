// Golden files: tests/golden/<case>.lf is compiled (parse, validate, resolve)
// to every output format and compared byte for byte with <case>.xml, .v3.xml,
// .ast, .canon.lf, .dot, .ticks (mock-tick traces) and .txt (read-back);
// motion_* cases also under the FRD schema (.frd.xml, .frd.txt).
// NLBTC_UPDATE_GOLDEN=1 rewrites the expected files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "btcpp_rules.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

namespace fs = std::filesystem;
using namespace nlbtc::testing;

const fs::path kGoldenDir = fs::path(NLBTC_SOURCE_DIR) / "tests" / "golden";

std::vector<std::string> golden_cases() {
  std::vector<std::string> cases;
  for (const auto& entry : fs::directory_iterator(kGoldenDir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 3 && name.ends_with(".lf") && !name.ends_with(".canon.lf")) {
      cases.push_back(name.substr(0, name.size() - 3));
    }
  }
  std::sort(cases.begin(), cases.end());
  return cases;
}

bool updating() {
  const char* flag = std::getenv("NLBTC_UPDATE_GOLDEN");
  return flag != nullptr && std::string(flag) == "1";
}

void compare_or_update(const std::string& name, const std::string& actual) {
  const fs::path path = kGoldenDir / name;
  if (updating()) {
    std::ofstream(path, std::ios::binary) << actual;
    return;
  }
  ASSERT_TRUE(fs::exists(path)) << path << " is missing; run with NLBTC_UPDATE_GOLDEN=1 to create it";
  EXPECT_EQ(read_text(path.string()), actual) << "golden file " << name << " differs";
}

// Leaf node IDs in the XML, for the failure scenarios of the .ticks file.
std::set<std::string> leaf_ids(const ast::Program& program, const Schema& schema) {
  std::set<std::string> ids;
  const auto visit = [&](const auto& self, const ast::Node& node) -> void {
    std::visit(
        [&](const auto& n) {
          using T = std::decay_t<decltype(n)>;
          if constexpr (std::is_same_v<T, ast::Sequence> || std::is_same_v<T, ast::Fallback>) {
            for (const auto& child : n.children) self(self, *child);
          } else if constexpr (std::is_same_v<T, ast::Repeat> || std::is_same_v<T, ast::Retry>) {
            self(self, *n.child);
          } else if constexpr (std::is_same_v<T, ast::Control>) {
            for (const auto& child : n.children) self(self, *child);
          } else if constexpr (std::is_same_v<T, ast::Action>) {
            ids.insert(schema.find_by_lf_name(n.name)->node_id);
          }
        },
        node.data);
  };
  for (const ast::Form& form : program.forms) visit(visit, *form.body);
  return ids;
}

std::string tick_report(const std::string& xml, const std::set<std::string>& ids) {
  std::string out;
  const auto scenario = [&](const std::string& title, const MockBehaviour& behaviour) {
    const TickResult run = mock_tick(xml, behaviour);
    out += "# " + title + " -> " + (run.success ? "SUCCESS" : "FAILURE") + run.error + "\n";
    for (const std::string& tick : run.ticks) out += tick + "\n";
  };
  scenario("all leaves succeed", {});
  for (const std::string& id : ids) scenario(id + " always fails", {.failures = {{id, -1}}});
  return out;
}

Schema frd_schema() {
  const std::string path = std::string(NLBTC_SOURCE_DIR) + "/examples/schemas/auv-frd.xml";
  SourceFile source(path, read_text(path));
  DiagnosticList diagnostics;
  auto schema = load_schema(source, diagnostics);
  if (!schema) throw std::runtime_error("FRD schema does not load:\n" + render_all(diagnostics, source));
  return *schema;
}

// Parsed, validated and resolved as every compile path does it.
ast::Program compile(const SourceFile& source, const Schema& schema) {
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  validate_and_resolve(program, schema, diagnostics);
  EXPECT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
  return program;
}

TEST(Golden, EveryCaseMatchesItsExpectedOutputs) {
  const Schema schema = default_schema();
  const Schema frd = frd_schema();
  const std::vector<std::string> cases = golden_cases();
  EXPECT_GE(cases.size(), 8u);
  for (const std::string& name : cases) {
    SCOPED_TRACE(name);
    SourceFile source(name + ".lf", read_text((kGoldenDir / (name + ".lf")).string()));
    const ast::Program program = compile(source, schema);

    const std::string xml = emit_xml(program, schema);
    EXPECT_EQ(check_btcpp_rules(xml), std::vector<std::string>{});
    compare_or_update(name + ".xml", xml);
    // A case with a node BT.CPP 3.8 lacks has the located errors of --format v3
    // in <case>.v3.err instead of a <case>.v3.xml.
    DiagnosticList v3_errors;
    check_xml_format(program, XmlFormat::V3, v3_errors);
    if (v3_errors.has_errors()) {
      compare_or_update(name + ".v3.err", render_all(v3_errors, source));
      EXPECT_FALSE(fs::exists(kGoldenDir / (name + ".v3.xml"))) << name << ".v3.xml must not exist";
    } else {
      const std::string v3 = emit_xml(program, schema, {.format = XmlFormat::V3});
      EXPECT_EQ(check_btcpp_rules(v3, {.format = "3"}), std::vector<std::string>{});
      compare_or_update(name + ".v3.xml", v3);
      EXPECT_FALSE(fs::exists(kGoldenDir / (name + ".v3.err"))) << name << ".v3.err must not exist";
    }
    compare_or_update(name + ".ast", emit_ast(program, source.name()));
    compare_or_update(name + ".canon.lf", emit_lf(program));
    compare_or_update(name + ".dot", emit_dot(program, schema));
    compare_or_update(name + ".ticks", tick_report(xml, leaf_ids(program, schema)));
    compare_or_update(name + ".txt", emit_text(program, schema));

    // The canonical LF says what was given, so it compiles to the same tree.
    SourceFile canonical(name + ".canon.lf", emit_lf(program));
    EXPECT_TRUE(ast::same_structure(program, compile(canonical, schema)));

    // Motion cases are also compiled under the FRD schema; the LF is the same.
    if (name.starts_with("motion_")) {
      const ast::Program in_frd = compile(source, frd);
      const std::string frd_xml = emit_xml(in_frd, frd);
      EXPECT_EQ(check_btcpp_rules(frd_xml), std::vector<std::string>{});
      compare_or_update(name + ".frd.xml", frd_xml);
      compare_or_update(name + ".frd.txt", emit_text(in_frd, frd));
      EXPECT_EQ(emit_lf(in_frd), emit_lf(program));
    }
  }
}

}  // namespace
}  // namespace nlbtc
