// Random token soup through parse -> validate -> every emitter: nothing may
// crash, and whatever validates must give XML that passes the BT.CPP rules.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <random>

#include "btcpp_rules.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

// Grammatical random LF with names and values drawn from valid and invalid
// ones, so that many programs validate and every sema rule gets exercised.
class TreeGenerator {
 public:
  explicit TreeGenerator(std::uint32_t seed) : random_(seed) {}

  // Subtrees p and q first (they may not run anything), then main forms.
  std::string program() {
    std::string out = "( subtree p " + node(0, false) + " )\n";
    if (pick(2) == 0) out += "( subtree q " + node(0, false) + " ) ( run q )\n";
    for (int i = 1 + pick(2); i > 0; --i) out += node(0, true) + "\n";
    return out;
  }

 private:
  int pick(int n) { return static_cast<int>(random_() % static_cast<std::uint32_t>(n)); }
  bool rarely() { return pick(25) == 0; }  // an invalid choice now and then
  std::string choose(std::initializer_list<const char*> options) {
    return *(options.begin() + pick(static_cast<int>(options.size())));
  }

  std::string node(int depth, bool may_run) {
    const int kind = depth > 4 ? 5 : pick(9);
    switch (kind) {
      case 0:
      case 1: {
        std::string out = kind == 0 ? "( seq" : "( fallback";
        for (int i = rarely() ? 0 : 1 + pick(3); i > 0; --i) out += " " + node(depth + 1, may_run);
        return out + " )";
      }
      case 2: return "( repeat " + (rarely() ? "0" : choose({"1", "2", "3"})) + " " + node(depth + 1, may_run) + " )";
      case 3: return "( retry " + (rarely() ? "-1" : choose({"2", "5"})) + " " + node(depth + 1, may_run) + " )";
      case 4:
        if (may_run) return std::string("( run ") + (rarely() ? "r" : "p") + " )";
        [[fallthrough]];
      default: return action();
    }
  }

  std::string param(const std::string& name, bool numeric) {
    std::string value = numeric ? choose({"2.5", "-3", "+1", "007", "s0", "s1"})
                                : choose({"\"a & <b>\"", "\"q\\\"uote\"", "\"caf\xc3\xa9\"", "s2", "42"});
    if (rarely()) value = numeric ? "\"fast\"" : "\"{c}\"";
    return " ( " + name + " lambda ( $" + std::to_string(pick(3)) + " ( " + value + " ) ) )";
  }

  std::string action() {
    switch (pick(7)) {
      case 0: return "( move" + param(choose({"x", "yaw"}), true) + (pick(2) ? param("z", true) : "") + " )";
      case 1: return "( say" + param("words", false) + " )";
      case 2: return pick(2) ? "( clean )" : "( clean" + param("obj", false) + " )";
      case 3: return "( grab" + param("val", false) + " )";
      case 4: return "( gate )";
      case 5: return "( goal )";
      default: return rarely() ? "( mvoe )" : "( flatten" + param("num", true) + " )";
    }
  }

  std::mt19937 random_;
};

TEST(Robustness, RandomTreesCompileToRuleAbidingXmlWhenTheyValidate) {
  const Schema schema = testing::default_schema();
  TreeGenerator generator(7);
  int valid = 0;
  for (int round = 0; round < 3000; ++round) {
    const std::string lf = generator.program();
    SourceFile source("tree.lf", lf);
    DiagnosticList diagnostics;
    const ast::Program program = parse_lf(source, diagnostics);
    ASSERT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
    validate(program, schema, diagnostics);
    if (diagnostics.has_errors()) continue;
    ++valid;
    const std::string xml = emit_xml(program, schema);
    EXPECT_EQ(testing::check_btcpp_rules(xml), std::vector<std::string>{}) << lf << "\n" << xml;
    EXPECT_EQ(testing::check_btcpp_rules(emit_xml(program, schema, {.format = XmlFormat::V3}), {.format = "3"}),
              std::vector<std::string>{})
        << lf;
    EXPECT_EQ(testing::mock_tick(xml).error, "") << lf;
    SourceFile canonical("tree.canon.lf", emit_lf(program));
    DiagnosticList reparse;
    EXPECT_TRUE(ast::same_structure(program, parse_lf(canonical, reparse))) << lf;
  }
  std::cout << valid << " of 3000 random trees validated\n";
  EXPECT_GT(valid, 1500);
}

TEST(Robustness, RandomLfNeverCrashesAndValidOutputPassesTheRules) {
  const Schema schema = testing::default_schema();
  const std::vector<std::string> vocabulary = {
      "(", "(", "(", ")", ")", ")", "seq", "fallback", "repeat", "retry", "subtree", "run", "lambda", "move",
      "x", "yaw", "say", "words", "gate", "clean", "obj", "p", "q", "Move", "$0", "$1", "s0", "s1", "2", "-1",
      "0", "2.5", "\"a&b\"", "\"{x}\"", "\"<q>\"", "\n", "; note\n"};
  std::mt19937 random(20261214);  // fixed seed: the same inputs on every run
  int valid = 0;
  for (int round = 0; round < 3000; ++round) {
    std::string lf;
    const int length = 1 + static_cast<int>(random() % 40);
    for (int i = 0; i < length; ++i) lf += vocabulary[random() % vocabulary.size()] + " ";
    // Half the rounds start from a valid skeleton so that deeper code is reached.
    if (round % 2 == 0) lf = "( seq ( gate ) " + lf + " )";
    SourceFile source("random.lf", lf);
    DiagnosticList diagnostics;
    ast::Program program = parse_lf(source, diagnostics);
    validate(program, schema, diagnostics);
    const BoundValue values[] = {ast::Number{1.0, "1"}};
    bind_placeholders(program, values, diagnostics);
    EXPECT_FALSE(render_all(diagnostics, source).empty() && diagnostics.has_errors());
    const std::string xml = emit_xml(program, schema);
    (void)emit_xml(program, schema, {.format = XmlFormat::V3});
    (void)emit_ast(program, source.name());
    (void)emit_lf(program);
    (void)emit_dot(program, schema);
    if (!diagnostics.has_errors()) {
      ++valid;
      EXPECT_EQ(testing::check_btcpp_rules(xml), std::vector<std::string>{}) << lf << "\n" << xml;
    }
  }
  std::cout << valid << " of 3000 random LFs validated\n";
  EXPECT_GT(valid, 0);
}

}  // namespace
}  // namespace nlbtc
