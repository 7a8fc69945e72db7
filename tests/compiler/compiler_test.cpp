// nlbtc::Compiler, the one library entry point: outputs, diagnostics that
// know their file, --keep-going, load errors, and calls from several threads.
#include "nlbtc/compiler.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace nlbtc {
namespace {

const Compiler& shipped() {
  static const Compiler compiler = Compiler::load();
  return compiler;
}

TEST(Compiler, LogicalFormsToEveryOutput) {
  const CompileResult r = shipped().compile_lf("( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) )\n", "m.lf");
  ASSERT_TRUE(r.ok()) << r.rendered_diagnostics();
  EXPECT_EQ(r.forms, 1u);
  EXPECT_NE(r.xml.find("<Move x=\"2.5\"/>"), std::string::npos) << r.xml;
  EXPECT_EQ(r.lf, "( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) )\n");
  EXPECT_EQ(r.ast.substr(0, r.ast.find('\n')), "Program m.lf");
  EXPECT_NE(r.dot.find("digraph"), std::string::npos) << r.dot;
  EXPECT_EQ(r.rendered_diagnostics(), "");
}

TEST(Compiler, SyntaxErrorIsNotFollowedByNoMainTree) {
  const CompileResult r = shipped().compile_lf("( seq ( move\n", "bad.lf");
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.has_output());
  EXPECT_EQ(r.xml, "");
  EXPECT_EQ(r.rendered_diagnostics(),
            "bad.lf:1:13: error: expected \"(\" or \")\", found end of input\n"
            "( seq ( move\n"
            "            ^\n");
}

TEST(Compiler, SyntaxErrorBesideASubtreeIsNotFollowedByNoMainTree) {
  const CompileResult r =
      shipped().compile_lf("( subtree p ( seq ( gate ) ) )\n( seq ( move\n( seq ( run p ) )\n", "bad.lf");
  EXPECT_EQ(r.diagnostics.error_count(), 1u) << r.rendered_diagnostics();
}

TEST(Compiler, EmptyInputSaysSo) {
  EXPECT_EQ(shipped().compile_lf("; only a comment\n", "e.lf").rendered_diagnostics(),
            "e.lf:1:1: error: expected \"(\", found end of input (the input holds no form)\n"
            "; only a comment\n"
            "^\n");
  EXPECT_EQ(shipped().compile_text("\n# nothing\n\n", "e.txt").rendered_diagnostics(),
            "e.txt: error: no commands: the input is empty or holds only blank lines and # comments\n");
}

TEST(Compiler, NaturalLanguageMission) {
  const CompileResult r = shipped().compile_text("Say \"hello\" then flatten 2.5\n", "m.txt");
  ASSERT_TRUE(r.ok()) << r.rendered_diagnostics();
  EXPECT_EQ(r.lf, "( seq ( say ( words lambda ( $0 ( \"hello\" ) ) ) ) ( flatten ( num lambda ( $1 ( 2.5 ) ) ) ) )\n");
}

TEST(Compiler, KeepGoingKeepsTheCommandsThatCompiled) {
  CompilerOptions options;
  options.keep_going = true;
  const Compiler compiler = Compiler::load(options);
  const CompileResult r = compiler.compile_text("say \"one\"\nsay \"\n", "m.txt");
  EXPECT_FALSE(r.ok());
  ASSERT_TRUE(r.has_output()) << r.rendered_diagnostics();
  EXPECT_EQ(r.forms, 1u);
  EXPECT_NE(r.xml.find("<Say words=\"one\"/>"), std::string::npos) << r.xml;
  // Without keep_going the same input produces nothing.
  EXPECT_FALSE(shipped().compile_text("say \"one\"\nsay \"\n", "m.txt").has_output());
}

TEST(Compiler, DiagnosticsKnowTheirFile) {
  const CompileResult r = shipped().compile_lf("( seq ( mvoe ) )\n", "one.lf");
  ASSERT_EQ(r.diagnostics.all().size(), 1u);
  EXPECT_EQ(r.diagnostics.all()[0].file.name(), "one.lf");
  EXPECT_EQ(r.diagnostics.all()[0].file.line(1), "( seq ( mvoe ) )");
}

TEST(Compiler, LoadErrorsNameTheFile) {
  CompilerOptions options;
  options.schema_path = "/nonexistent/robot.xml";
  try {
    (void)Compiler::load(options);
    FAIL() << "loaded a missing schema";
  } catch (const CompilerError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.xml"), std::string::npos) << e.what();
  }
  options = {};
  options.model_path = "/nonexistent/robot.nlbtc";
  EXPECT_THROW((void)Compiler::load(options), CompilerError);
  options = {};
  options.beam = CompilerOptions::kMaxBeam + 1;
  EXPECT_THROW((void)Compiler::load(options), std::invalid_argument);
}

TEST(Compiler, WithoutAModelOnlyLogicalForms) {
  CompilerOptions options;
  options.load_model = false;
  const Compiler compiler = Compiler::load(options);
  EXPECT_EQ(compiler.model_path(), "");
  EXPECT_TRUE(compiler.compile_lf("( seq ( gate ) )").ok());
  EXPECT_THROW((void)compiler.compile_text("pass the gate"), CompilerError);
}

// compile_* are const and share nothing mutable: several threads at once get
// what one thread gets.
TEST(Compiler, SeveralThreadsAtOnceGetTheSameResults) {
  const std::vector<std::string> commands = {"say \"hello\" then flatten 2.5", "find the orange buoy",
                                             "roll 30 degrees then say \"at depth\"", "grab the marker twice"};
  std::vector<std::string> expected;
  for (const std::string& c : commands) expected.push_back(shipped().compile_text(c).xml + shipped().compile_text(c).lf);
  std::vector<std::vector<std::string>> got(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < got.size(); ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 3; ++round) {
        for (const std::string& c : commands) {
          const CompileResult r = shipped().compile_text(c);
          got[t].push_back(r.xml + r.lf);
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (const auto& results : got) {
    ASSERT_EQ(results.size(), 3 * commands.size());
    for (std::size_t i = 0; i < results.size(); ++i) EXPECT_EQ(results[i], expected[i % commands.size()]);
  }
}

}  // namespace
}  // namespace nlbtc
