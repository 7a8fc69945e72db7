// The main job through the shipped model: golden mission, bad input, scale.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "btcpp_rules.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"

namespace nlbtc::frontend {
namespace {

const std::string kRoot = NLBTC_SOURCE_DIR;

class EndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new nn::Model(nn::Model::load(kRoot + "/model/robot.nlbtc"));
    SourceFile source("robot.xml", read_file(kRoot + "/data/schema/robot.xml"));
    DiagnosticList diagnostics;
    schema_ = new Schema(*load_schema(source, diagnostics));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete schema_;
  }

  struct Compiled {
    ast::Program program;
    DiagnosticList diagnostics;
    std::string rendered;
  };
  static Compiled compile(const std::string& name, std::string text) {
    Compiled out;
    SourceFile file(name, std::move(text));
    out.program = compile_commands(file, *model_, *schema_, Options{}, out.diagnostics);
    out.rendered = render_all(out.diagnostics, file);
    return out;
  }

  static nn::Model* model_;
  static Schema* schema_;
};
nn::Model* EndToEnd::model_ = nullptr;
Schema* EndToEnd::schema_ = nullptr;

// examples/mission.txt compiles to the XML checked in beside it.
// NLBTC_UPDATE_GOLDEN=1 rewrites the golden file after a deliberate change.
TEST_F(EndToEnd, ExampleMissionMatchesGoldenXml) {
  Compiled mission = compile("examples/mission.txt", read_file(kRoot + "/examples/mission.txt"));
  EXPECT_FALSE(mission.diagnostics.has_errors()) << mission.rendered;
  const std::string xml = emit_xml(mission.program, *schema_);
  const std::string golden_path = kRoot + "/examples/mission.xml";
  if (std::getenv("NLBTC_UPDATE_GOLDEN")) write_file_atomically(golden_path, xml);
  EXPECT_EQ(xml, read_file(golden_path));
}

// The mission loads under BehaviorTree.CPP's rules and runs its steps in
// order; with the orange buoy missing, the fallback speaks instead, and the
// marker grab is retried until it succeeds.
TEST_F(EndToEnd, ExampleMissionTicksInOrder) {
  const std::string xml = read_file(kRoot + "/examples/mission.xml");
  EXPECT_EQ(nlbtc::testing::check_btcpp_rules(xml), std::vector<std::string>{});
  nlbtc::testing::MockBehaviour behaviour;
  behaviour.failures["Find"] = 1;  // the first Find (orange buoy) fails once
  behaviour.failures["Grab"] = 2;  // two failed grabs before the third works
  const nlbtc::testing::TickResult run = nlbtc::testing::mock_tick(xml, behaviour);
  ASSERT_TRUE(run.success) << run.error;
  const std::vector<std::string> expected = {
      "Say words=starting the mission", "Flatten num=1.5", "Move x=3.048", "Gate", "Say words=gate passed",
      "Move roll=30", "Find val=orange buoy", "Say words=no orange buoy", "Move yaw=90", "Move y=1.2192",
      "Grab val=marker", "Grab val=marker", "Grab val=marker", "Move yaw=45", "Find val=red buoy", "Move yaw=45",
      "Find val=red buoy", "Move pitch=-10", "Flatten num=0.5", "Say words=mission complete"};
  EXPECT_EQ(run.ticks, expected);
}

TEST_F(EndToEnd, RealValuesReachTheTree) {
  Compiled c = compile("t", "Move 2.5 feet in the X direction, then say \"gate passed\"!\n");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.rendered;
  EXPECT_EQ(emit_lf(c.program),
            "( seq ( move ( x lambda ( $0 ( 2.5 ft ) ) ) ) ( say ( words lambda ( $1 ( \"gate passed\" ) ) ) ) )\n");
}

TEST_F(EndToEnd, EmptyFileIsAnErrorNotACrash) {
  Compiled c = compile("empty.txt", "");
  EXPECT_TRUE(c.program.forms.empty());
  EXPECT_EQ(c.rendered, "");
  Compiled comments = compile("comments.txt", "# only a comment\n\n   \n");
  EXPECT_TRUE(comments.program.forms.empty());
  EXPECT_EQ(comments.rendered, "");
}

TEST_F(EndToEnd, InvalidUtf8AndBinaryAreReportedPerLine) {
  Compiled c = compile("bad.txt", "say hi\n\xff\xfe garbage\nflatten 2\n\x01\x02\x03\n");
  EXPECT_EQ(c.program.forms.size(), 2u) << c.rendered;
  EXPECT_EQ(c.diagnostics.error_count(), 2u) << c.rendered;
  EXPECT_NE(c.rendered.find("bad.txt:2:1: error:"), std::string::npos) << c.rendered;
  EXPECT_NE(c.rendered.find("bad.txt:4:1: error:"), std::string::npos) << c.rendered;
}

TEST_F(EndToEnd, UnknownRoutineIsADiagnosticNamingTheLine) {
  Compiled c = compile("r.txt", "patrol: move 5 feet in the x direction then yaw 180 units\nrun patrol twice\n");
  EXPECT_FALSE(c.diagnostics.has_errors()) << c.rendered;
  Compiled bad = compile("r.txt", "patrol: move 5 feet in the x direction\npatrol: yaw 90 units\n");
  EXPECT_NE(bad.rendered.find("r.txt:2:1: error: routine \"patrol\" is defined twice"), std::string::npos)
      << bad.rendered;
}

// Issue 10: what no schema action does is refused, naming the words, and the
// whole line fails when any clause of it does.
TEST_F(EndToEnd, OutOfScopeCommandsAreRefusedNamingTheWords) {
  Compiled c = compile("r.txt", "make me a sandwich\nfind the buoy then take a photo\n12345\nrun patrol twice\n");
  EXPECT_TRUE(c.program.forms.empty());
  EXPECT_EQ(c.rendered,
            "r.txt:1:1: error: cannot understand \"make me a sandwich\": could not place \"make\" and \"sandwich\"; the "
            "actions this robot has are: move, flatten, say, clean, bring, find, grab, goal, gate\n"
            "make me a sandwich\n"
            "^~~~\n"
            "r.txt:2:20: error: cannot understand \"take a photo\": could not place \"take\" and \"photo\"; the actions "
            "this robot has are: move, flatten, say, clean, bring, find, grab, goal, gate\n"
            "find the buoy then take a photo\n"
            "                   ^~~~\n"
            "r.txt:3:1: error: cannot understand \"12345\": no word of it names an action; the actions this robot has "
            "are: move, flatten, say, clean, bring, find, grab, goal, gate\n"
            "12345\n"
            "^~~~~\n"
            "r.txt:4:5: error: no routine named \"patrol\" is defined (define it on a line of its own: \"patrol: ...\")\n"
            "run patrol twice\n"
            "    ^~~~~~\n");
}

// A motion with no number gives the model nothing to place ("pitch up" came out
// as the gate task; "surface" was "could not place"): it is refused with the
// command completed the way that works. A clause with nothing to act on, and
// "and VERB it" with an unknown verb, are refused too.
TEST_F(EndToEnd, AClauseWithNothingToActOnOrAnUnknownVerbIsRefused) {
  Compiled c = compile("r.txt", "pitch up\nfind the buoy and photograph it\nSurface\ndive, then say hi\ntilt\nfind the\n");
  EXPECT_TRUE(c.program.forms.empty());
  EXPECT_EQ(c.rendered,
            "r.txt:1:1: error: \"pitch up\" needs how far: this robot moves by distances and turns by angles (for "
            "example \"pitch up 30 degrees\")\n"
            "pitch up\n"
            "^~~~~~~~\n"
            "r.txt:2:19: error: cannot understand \"find the buoy and photograph it\": could not place \"photograph\" "
            "and \"it\"; the actions this robot has are: move, flatten, say, clean, bring, find, grab, goal, gate\n"
            "find the buoy and photograph it\n"
            "                  ^~~~~~~~~~\n"
            "r.txt:3:1: error: \"Surface\" needs how far: this robot moves by distances and turns by angles (for "
            "example \"Surface 2 meters\")\n"
            "Surface\n"
            "^~~~~~~\n"
            "r.txt:4:1: error: \"dive\" needs how far: this robot moves by distances and turns by angles (for example "
            "\"dive 2 meters\")\n"
            "dive, then say hi\n"
            "^~~~\n"
            "r.txt:5:1: error: \"tilt\" needs how far: this robot moves by distances and turns by angles (for example "
            "\"tilt up 30 degrees\")\n"
            "tilt\n"
            "^~~~\n"
            "r.txt:6:1: error: cannot understand \"find\": it gives no number, object or words to act on (say how "
            "far or what, e.g. \"pitch up 10 degrees\", \"find the red buoy\"); the actions this robot has are: move, "
            "flatten, say, clean, bring, find, grab, goal, gate\n"
            "find the\n"
            "^~~~\n");
}

// A measurement after another with no verb, direction or axis of its own came out with an axis the model
// chose ("go forward 5 meters, 3 meters" moved 3 m sideways; "move 3 4 in the z direction" rolled 3): refused. The seed's wording, which names the
// axis of each, and a direction word, still compile.
TEST_F(EndToEnd, AMeasurementWithNoMotionOfItsOwnIsRefused) {
  Compiled c = compile("r.txt", "go forward 5 meters, 3 meters\nroll right 7 10 degrees\nmove 3 4 in the z direction\n");
  EXPECT_TRUE(c.program.forms.empty());
  EXPECT_EQ(c.rendered,
            "r.txt:1:22: error: \"3 meters\" has no motion of its own (no verb, direction or axis): the robot would be "
            "guessing which way; say it, for example \"then go left 3 meters\"\n"
            "go forward 5 meters, 3 meters\n"
            "                     ^~~~~~~~\n"
            "r.txt:2:14: error: \"10 degrees\" has no motion of its own (no verb, direction or axis): the robot would be "
            "guessing which way; say it, for example \"then turn left 10 degrees\"\n"
            "roll right 7 10 degrees\n"
            "             ^~~~~~~~~~\n"
            "r.txt:3:8: error: \"4\" follows the number \"3\" with nothing between: one motion takes one number (put "
            "\"then\" and a verb between two)\n"
            "move 3 4 in the z direction\n"
            "       ^\n");
  Compiled ok = compile("r.txt", "move 2 in the x direction and 3 in the y direction\ngo forward 2 meters and left 3 meters\n");
  ASSERT_FALSE(ok.diagnostics.has_errors()) << ok.rendered;
  EXPECT_EQ(emit_lf(ok.program),
            "( seq ( move ( x lambda ( $0 ( 2 ) ) ) ) ( move ( y lambda ( $1 ( 3 ) ) ) ) )\n"
            "( seq ( move ( forward lambda ( $0 ( 2 m ) ) ) ) ( move ( left lambda ( $1 ( 3 m ) ) ) ) )\n");
}

// Each clause group is decoded on its own, so twelve steps read like one.
TEST_F(EndToEnd, TwelveStepsComeOutStepByStep) {
  Compiled c = compile("long.txt",
                       "say start, find the red buoy, grab it, bring it back, flatten 2, roll 30 degrees, "
                       "pitch 10 units, yaw 20 units, do the gate task, say halfway, clean the lens, do the goal task\n");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.rendered;
  EXPECT_EQ(emit_lf(c.program),
            "( seq ( say ( words lambda ( $0 ( \"start\" ) ) ) ) ( find ( val lambda ( $1 ( \"red buoy\" ) ) ) ) "
            "( grab ( val lambda ( $2 ( \"red buoy\" ) ) ) ) ( bring ( val lambda ( $3 ( \"red buoy\" ) ) ) ) "
            "( flatten ( num lambda ( $4 ( 2 ) ) ) ) ( move ( roll lambda ( $5 ( 30 deg ) ) ) ) "
            "( move ( pitch lambda ( $6 ( 10 ) ) ) ) ( move ( yaw lambda ( $7 ( 20 ) ) ) ) ( gate ) "
            "( say ( words lambda ( $8 ( \"halfway\" ) ) ) ) ( clean ( obj lambda ( $9 ( \"lens\" ) ) ) ) ( goal ) )\n");
}

TEST_F(EndToEnd, TrailingRepeatTakesTheRestAndOneActionPerPhrase) {
  Compiled c = compile("rep.txt", "pass through the gate, then repeat 3 times: say ping, tidy up\n");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.rendered;
  EXPECT_EQ(emit_lf(c.program),
            "( seq ( gate ) ( repeat 3 ( seq ( say ( words lambda ( $0 ( \"ping\" ) ) ) ) ( clean ) ) ) )\n");
}

TEST_F(EndToEnd, MegabyteLineBecomesOneValue) {
  std::string line = "say \"";
  line.append(1 << 20, 'a');
  line += "\"\n";
  Compiled c = compile("big.txt", line);
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.rendered.substr(0, 400);
  const std::string xml = emit_xml(c.program, *schema_);
  EXPECT_NE(xml.find("<Say words=\"" + std::string(1 << 20, 'a') + "\"/>"), std::string::npos);
}

TEST_F(EndToEnd, HundredThousandLinesAreAllProcessed) {
  // Lines that fail in the text stage cost no decoding, so this measures that
  // every line is reached and reported, not the model's speed (see bench/).
  std::string text;
  for (int i = 0; i < 100000; ++i) text += "say \"unterminated\n";
  Compiled c = compile("many.txt", text);
  EXPECT_EQ(c.diagnostics.error_count(), 100000u);
  EXPECT_EQ(c.diagnostics.all().back().range.begin, (SourcePosition{100000, 5}));
  EXPECT_EQ(c.diagnostics.all().back().message, "unterminated quoted string starting at column 5");
  // The printer shows the first 20 errors of a file and counts the rest.
  EXPECT_NE(c.rendered.find("many.txt:20:5: error: unterminated quoted string"), std::string::npos);
  EXPECT_EQ(c.rendered.find("many.txt:21:5:"), std::string::npos);
  EXPECT_NE(c.rendered.find("\u2026 and 99980 more errors in many.txt\n"), std::string::npos);
}

}  // namespace
}  // namespace nlbtc::frontend
