// "Teaching nlbtc a new action" (README), end to end on a tiny corpus: a
// schema entry, a few training pairs, a short training run; the new action
// then comes out of the model and compiles to its own node, no C++ changed.
#include <gtest/gtest.h>

#include "nlbtc/codegen.hpp"
#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"

namespace nlbtc::frontend {
namespace {

TEST(NewAction, TorpedoWithATargetPortIsLearnedAndCompiled) {
  // 1. The schema: the shipped one plus <Action ID="Torpedo"> with a target port.
  std::string schema_xml = read_file(std::string(NLBTC_SOURCE_DIR) + "/data/schema/robot.xml");
  const std::string torpedo =
      "    <Action ID=\"Torpedo\" nlbtc_lf=\"torpedo\" nlbtc_description=\"Fire a torpedo\">\n"
      "      <input_port name=\"target\" type=\"std::string\" nlbtc_required=\"true\">what to hit</input_port>\n"
      "    </Action>\n";
  schema_xml.insert(schema_xml.find("  </TreeNodesModel>"), torpedo);
  DiagnosticList diagnostics;
  const std::optional<Schema> schema = load_schema(SourceFile("torpedo.xml", schema_xml), diagnostics);
  ASSERT_TRUE(schema.has_value()) << render_all(diagnostics, SourceFile("torpedo.xml", schema_xml));

  // 2. A few anonymised training pairs that use it (as data/templates or a TSV would).
  const std::vector<nn::TrainingPair> corpus = {
      {"fire a torpedo at the s0", "( seq ( torpedo ( target lambda ( $0 ( s0 ) ) ) ) )"},
      {"torpedo the s0", "( seq ( torpedo ( target lambda ( $0 ( s0 ) ) ) ) )"},
      {"say s0", "( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) )"},
      {"say s0 then fire a torpedo at the s1", "( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( torpedo ( target lambda ( $1 ( s1 ) ) ) ) )"},
      {"flatten s0", "( seq ( flatten ( num lambda ( $0 ( s0 ) ) ) ) )"},
      {"flatten s0 then torpedo the s1", "( seq ( flatten ( num lambda ( $0 ( s0 ) ) ) ) ( torpedo ( target lambda ( $1 ( s1 ) ) ) ) )"},
      {"do the gate task", "( seq ( gate ) )"},
      {"do the gate task then say s0", "( seq ( gate ) ( say ( words lambda ( $0 ( s0 ) ) ) ) )"},
  };
  nn::TrainOptions options;
  options.model.hidden = 32;
  options.model.embedding = 32;
  options.epochs = 60;
  options.batch_size = 4;
  options.dropout = 0.0;
  options.threads = 1;
  const nn::Model model = nn::train(corpus, {}, options);

  // 3. A typed command with a real value compiles to the new node.
  // An unquoted object phrase needs its verb in the text stage's lexicon; a quoted
  // value works for any new action.
  SourceFile commands("torpedo.txt", "Say \"firing\" then fire a torpedo at the \"red bin\"\n");
  DiagnosticList compile_diagnostics;
  const ast::Program program = compile_commands(commands, model, *schema, Options{}, compile_diagnostics);
  ASSERT_FALSE(compile_diagnostics.has_errors()) << render_all(compile_diagnostics, commands);
  const std::string xml = emit_xml(program, *schema);
  EXPECT_NE(xml.find("<Say words=\"firing\"/>\n      <Torpedo target=\"red bin\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Action ID=\"Torpedo\">"), std::string::npos) << xml;
}

}  // namespace
}  // namespace nlbtc::frontend
