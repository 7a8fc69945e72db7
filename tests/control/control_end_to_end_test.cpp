// Control wording through the shipped model, end to end: the logical form and
// the BehaviorTree.CPP XML of one command per construct (tests/control/commands.txt,
// golden tests/control/commands.xml), and the located errors of bad control wording.
#include <gtest/gtest.h>

#include <cstdlib>

#include "nlbtc/compiler.hpp"
#include "nlbtc/io.hpp"

namespace nlbtc {
namespace {

const std::string kRoot = NLBTC_SOURCE_DIR;

const Compiler& shipped() {
  static const Compiler compiler = Compiler::load();  // the shipped model and schema
  return compiler;
}

TEST(ControlEndToEnd, EachConstructHasTheLogicalFormItsWordsSay) {
  const CompileResult result =
      shipped().compile_text(read_file(kRoot + "/tests/control/commands.txt"), "tests/control/commands.txt");
  ASSERT_TRUE(result.ok()) << result.rendered_diagnostics();
  EXPECT_EQ(result.lf,
            "( seq ( sleep ( 3 s ) ) ( move ( down lambda ( $0 ( 1 m ) ) ) ) )\n"
            "( seq ( delay ( 10 s ) ( grab ( val lambda ( $0 ( \"sample\" ) ) ) ) ) )\n"
            "( seq ( timeout ( 20 s ) ( find ( val lambda ( $0 ( \"flare\" ) ) ) ) ) )\n"
            "( seq ( if ( find ( val lambda ( $0 ( \"gate\" ) ) ) ) ( gate ) ( move ( yaw lambda ( $1 ( 180 deg ) ) ) ) ) )\n"
            "( seq ( if ( invert ( timeout ( 20 s ) ( find ( val lambda ( $0 ( \"flare\" ) ) ) ) ) ) "
            "( move ( up lambda ( $1 ( 2 m ) ) ) ) ) )\n"
            "( seq ( while ( find ( val lambda ( $0 ( \"buoy\" ) ) ) ) ( move ( forward lambda ( $1 ( 1 m ) ) ) ) ) )\n"
            "( seq ( parallel -1 1 ( grab ( val lambda ( $0 ( \"net\" ) ) ) ) "
            "( say ( words lambda ( $1 ( \"grabbing\" ) ) ) ) ) )\n"
            "( seq ( retry -1 ( find ( val lambda ( $0 ( \"marker\" ) ) ) ) ) )\n"
            "( seq ( until_failure ( move ( forward lambda ( $0 ( 1 m ) ) ) ) ) )\n"
            "( seq ( repeat -1 ( move ( turn_left lambda ( $0 ( 90 deg ) ) ) ) ) )\n"
            "( seq ( force_success ( once ( grab ( val lambda ( $0 ( \"wrench\" ) ) ) ) ) ) )\n"
            "( seq ( sleep ( 5 s ) ) ( grab ( val lambda ( $0 ( \"net\" ) ) ) ) )\n"
            "( seq ( find ( val lambda ( $0 ( \"buoy\" ) ) ) ) ( delay ( 5 s ) ( grab ( val lambda ( $1 ( \"buoy\" ) ) ) ) ) )\n"
            "( seq ( retry -1 ( seq ( move ( turn_right lambda ( $0 ( 30 deg ) ) ) ) "
            "( find ( val lambda ( $1 ( \"gate\" ) ) ) ) ) ) )\n");
  // NLBTC_UPDATE_GOLDEN=1 rewrites the golden file after a deliberate change.
  const std::string golden = kRoot + "/tests/control/commands.xml";
  if (std::getenv("NLBTC_UPDATE_GOLDEN")) write_file_atomically(golden, result.xml);
  EXPECT_EQ(result.xml, read_file(golden));
}

// Nonsense in a construct is refused with an error at the words, never guessed;
// the errors come in line order although different passes find them.
TEST(ControlEndToEnd, BadControlWordingIsRefusedAtTheWords) {
  const CompileResult result = shipped().compile_text(
      "if banana, wait\n"
      "wait 5 meters\n"
      "if you see the gate, stop\n"
      "find the flare within 0 seconds\n"
      "if banana, say hi\n",
      "bad.txt");
  EXPECT_FALSE(result.has_output());
  EXPECT_EQ(result.rendered_diagnostics(),
            "bad.txt:1:12: error: \"wait\": expected how long to wait (for example \"wait 5 seconds\")\n"
            "if banana, wait\n"
            "           ^\n"
            "bad.txt:2:6: error: expected a duration (seconds, milliseconds or minutes), found \"5 meters\"\n"
            "wait 5 meters\n"
            "     ^\n"
            "bad.txt:3:22: error: cannot understand \"stop\": could not place \"stop\"; the actions this robot has are: "
            "move, flatten, say, clean, bring, find, grab, goal, gate\n"
            "if you see the gate, stop\n"
            "                     ^~~~\n"
            "bad.txt:4:23: error: a duration must be more than zero, found \"0 seconds\"\n"
            "find the flare within 0 seconds\n"
            "                      ^\n"
            "bad.txt:5:4: error: cannot understand \"banana\": could not place \"banana\"; the actions this robot has "
            "are: move, flatten, say, clean, bring, find, grab, goal, gate\n"
            "if banana, say hi\n"
            "   ^~~~~~\n");
}

}  // namespace
}  // namespace nlbtc
