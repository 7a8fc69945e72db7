// The canonical pass and clause segmentation (issue 10): operator wording ->
// the seed's tokens, with each number's unit and direction, pronouns resolved,
// particles dropped, typos fixed with a note, and the clause groups the front
// end decodes one at a time.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nlbtc/text.hpp"

namespace nlbtc::text {
namespace {

struct MotionRow {
  std::string typed;
  std::string tokens;
  double value;
  std::string unit;
  std::string direction;
  bool axis_named = false;
};

TEST(Canonical, MotionWordsGiveAxisUnitAndDirection) {
  const std::vector<MotionRow> rows = {
      {"go forward 3 meters", "move s0 in the x direction", 3, "m", "forward"},
      {"dive 2 m", "move s0 in the z direction", 2, "m", "down"},
      {"go up one meter", "move s0 in the z direction", 1, "m", "up"},
      {"descend 30cm", "move s0 in the z direction", 30, "cm", "down"},
      {"move 2 feet to the left", "move s0 in the y direction", 2, "ft", "left"},
      {"strafe right 1.5 m", "move s0 in the y direction", 1.5, "m", "right"},
      {"back up 2 yards", "move s0 in the x direction", 2, "yd", "back"},
      {"go 3 meters", "move s0 in the x direction", 3, "m", ""},
      {"go fwd like 2 meters", "move s0 in the x direction", 2, "m", "forward"},
      {"turn left 90 degrees", "yaw s0 degrees", 90, "deg", "turn_left"},
      {"rotate 45° clockwise", "yaw s0 degrees", 45, "deg", "turn_right"},
      {"turn to the right by 1 radian", "yaw s0 degrees", 1, "rad", "turn_right"},
      // without the article, as people for whom English is a second language say it
      {"move 1 meter to right", "move s0 in the y direction", 1, "m", "right"},
      {"turn to left 90 degrees", "yaw s0 degrees", 90, "deg", "turn_left"},
      {"pitch up 10 degrees", "pitch s0 degrees", 10, "deg", "pitch_up"},
      {"nose down 5 deg", "pitch s0 degrees", 5, "deg", "pitch_down"},
      {"roll left 20 degrees", "roll s0 degrees", 20, "deg", "roll_left"},
      {"yaw 45 units", "yaw s0 units", 45, "", ""},
      {"roll 30 degrees", "roll s0 degrees", 30, "deg", ""},
      {"turn around", "yaw s0 degrees", 180, "deg", ""},
      {"make a quarter turn to the left", "yaw s0 degrees", 90, "deg", "turn_left"},
      {"half turn right", "yaw s0 degrees", 180, "deg", "turn_right"},
      {"turn right", "yaw s0 degrees", 90, "deg", "turn_right"},
      {"move backwards 2 in the x direction", "move backwards s0 in the x direction", 2, "", "back", true},
      {"move 2 feet in the x direction", "move s0 feet in the x direction", 2, "ft", "", true},
      {"level off at 2 meters", "flatten s0", 2, "m", ""},
      {"dive to 3 meters", "move s0 in the z direction", 3, "m", "down"},
      {"then 2 meters to the left", "then move s0 in the y direction", 2, "m", "left"},
      // an axis named with a direction word the seed never says there: the seed's wording, the sign on the number
      {"move right 1 in the y direction", "move s0 in the y direction", 1, "", "right", true},
      {"slide 3 to the left in the y direction", "move s0 in the y direction", 3, "", "left", true},
      {"go back 3 meters along the x axis", "go back s0 meters in the x direction", 3, "m", "back", true},
      {"move up 2 in the z direction", "move up s0 in the z direction", 2, "", "up", true},
      // "a" / "half a" before a spelled-out unit is a number
      {"go up a meter", "move s0 in the z direction", 1, "m", "up"},
      {"dive half a meter", "move s0 in the z direction", 0.5, "m", "down"},
      {"go forward a foot", "move s0 in the x direction", 1, "ft", "forward"},
      // turns said as a noun phrase
      {"do a u-turn", "yaw s0 degrees", 180, "deg", ""},
      {"make a left turn", "yaw s0 degrees", 90, "deg", "turn_left"},
      {"take a right", "yaw s0 degrees", 90, "deg", "turn_right"},
      {"can you turn left 45 degrees", "yaw s0 degrees", 45, "deg", "turn_left"},
      // a count is no distance
      {"pitch up 10 degrees 3 times", "pitch s0 degrees 3 times", 10, "deg", "pitch_up"},
      // "before/after VERB-ing": the verb, as "before/after you VERB"
      {"before diving 2 m", "before you move s0 in the z direction", 2, "m", "down"},
      // "to (a depth of) N" after a direction is the distance
      {"go down to 3 meters", "move s0 in the z direction", 3, "m", "down"},
      {"dive to a depth of 3 m", "move s0 in the z direction", 3, "m", "down"},
      {"move 1 meter to the starboard side", "move s0 in the y direction", 1, "m", "right"},
      {"move sideways 2 meters to the left", "move s0 in the y direction", 2, "m", "left"},
      // an absolute depth is the flatten action
      {"go to depth 3 m", "flatten s0", 3, "m", ""},
      {"stay at 2 meters depth", "flatten s0", 2, "m", ""},
  };
  for (const MotionRow& row : rows) {
    SCOPED_TRACE("typed: " + row.typed);
    const AnonymizeResult result = anonymize(row.typed);
    EXPECT_TRUE(result.ok());
    EXPECT_EQ(result.utterance.joined(), row.tokens);
    ASSERT_EQ(result.utterance.values.size(), 1u);
    const ExtractedValue& value = result.utterance.values[0];
    ASSERT_TRUE(std::holds_alternative<ast::Number>(value.value));
    EXPECT_DOUBLE_EQ(std::get<ast::Number>(value.value).value, row.value);
    EXPECT_EQ(std::get<ast::Number>(value.value).unit, row.unit);  // what sema converts
    EXPECT_EQ(value.unit, row.unit);
    EXPECT_EQ(value.direction, row.direction);
    EXPECT_EQ(value.axis_named, row.axis_named);
  }
}

struct WordingRow {
  std::string typed;
  std::string tokens;
  std::vector<std::string> strings;  // the String values in order
};

TEST(Canonical, PronounsParticlesAndOnePhraseOneAction) {
  const std::vector<WordingRow> rows = {
      {"find the red buoy then grab it", "find the s0 then grab s1", {"red buoy", "red buoy"}},
      {"find the sample then pick it up", "find the s0 then pick up s1", {"sample", "sample"}},
      {"pick the sample up", "pick up the s0", {"sample"}},
      {"bring back the red sample", "bring the s0", {"red sample"}},
      {"bring the sample back", "bring the s0", {"sample"}},
      {"grab the net and bring it back", "grab the s0 and bring s1", {"net", "net"}},
      {"clean off the lens", "clean the s0", {"lens"}},
      {"pass through the gate", "do the gate task", {}},
      {"go to the gate", "do the gate task", {}},
      {"head to the goal", "do the goal task", {}},
      {"find the gate and then pass through it", "find the s0 then do the gate task", {"gate"}},
      {"do the gate", "do the gate task", {}},
      {"tidy up", "clean up", {}},
      {"clean the area", "clean up", {}},
      // verbs the seed never says, read as the seed's verb for the same action
      {"search for the white buoy", "find the s0", {"white buoy"}},
      {"fetch back the toolbox", "bring the s0", {"toolbox"}},
      {"carry the bag back", "bring the s0", {"bag"}},
      {"announce mission complete", "say s0", {"mission complete"}},
      {"find the spot", "find the s0", {"spot"}},
      {"carry out the gate task", "carry out the gate task", {}},
      {"complete the gate task", "do the gate task", {}},
      {"finish the goal task", "do the goal task", {}},
      // "here" after a bring verb is the seed's "to me"; "first" after an object is no part of it
      {"grab the toolbox then bring it here", "grab the s0 then bring s1 to me", {"toolbox", "toolbox"}},
      {"find the red buoy first, then grab it", "find the s0 then grab s1", {"red buoy", "red buoy"}},
      {"go and grab the buoy", "grab the s0", {"buoy"}},
      {"go get the wrench", "go grab the s0", {"wrench"}},
      {"get to the goal", "do the goal task", {}},
      {"keep trying to bring the sample back up to 4 times", "keep trying to bring the s0 up to 4 times", {"sample"}},
      {"yo go find the net", "go find the s0", {"net"}},
  };
  for (const WordingRow& row : rows) {
    SCOPED_TRACE("typed: " + row.typed);
    const AnonymizeResult result = anonymize(row.typed);
    EXPECT_TRUE(result.ok());
    EXPECT_EQ(result.utterance.joined(), row.tokens);
    std::vector<std::string> strings;
    for (const ExtractedValue& value : result.utterance.values)
      if (const auto* text = std::get_if<ast::String>(&value.value)) strings.push_back(text->text);
    EXPECT_EQ(strings, row.strings);
  }
  EXPECT_TRUE(anonymize("find the red buoy then grab it").utterance.values[1].from_pronoun);
}

// "1/4 turn" is one word, so the clause is refused naming it, not read as yaw 1 and roll 4.
TEST(Canonical, AFractionIsOneWordNotTwoNumbers) {
  const AnonymizeResult result = anonymize("rotate 1/4 turn");
  EXPECT_EQ(result.utterance.joined(), "rotate 1/4 turn");
  EXPECT_TRUE(result.utterance.values.empty());
}

TEST(Canonical, TyposAreFixedWithANote) {
  const AnonymizeResult result = anonymize("mvoe fwd 2 m then trun right 45 degres");
  EXPECT_EQ(result.utterance.joined(), "move s0 in the x direction then yaw s1 degrees");
  ASSERT_EQ(result.notes.size(), 2u);
  EXPECT_EQ(result.notes[0].offset, 0u);
  EXPECT_EQ(result.notes[0].message, "read \"mvoe\" as \"move\"");
  EXPECT_EQ(result.notes[1].offset, 18u);
  EXPECT_EQ(result.notes[1].message, "read \"trun\" as \"turn\"");
  // A name is no typo: after an article (or an unknown word) nothing is "fixed".
  const AnonymizeResult name = anonymize("find the lift bag");
  EXPECT_TRUE(name.notes.empty());
  EXPECT_EQ(std::get<ast::String>(name.utterance.values[0].value).text, "lift bag");
  EXPECT_EQ(anonymize("fidn the buoy").utterance.joined(), "find the s0");
}

// Found by fuzz_text_stage: "move s0" gains "in the x direction" on the first
// normalization, and the typo after it used to be fixed only on the second.
TEST(Canonical, ATypoAfterAValueIsFixedOnTheFirstNormalization) {
  const std::string once = normalize_anonymized("move s0 fosward s1 then go rigosward ht s2");
  EXPECT_EQ(once, "move s0 in the x direction s1 then go rigosward ht s2");
  EXPECT_EQ(normalize_anonymized(once), once);
  const AnonymizeResult quoted = anonymize("say \"hi\" mvoe 2 m forward");
  EXPECT_EQ(quoted.utterance.joined(), "say s0 move s1 in the x direction");
  ASSERT_EQ(quoted.notes.size(), 1u);
  EXPECT_EQ(quoted.notes[0].message, "read \"mvoe\" as \"move\"");
}

// Found by fuzz_text_stage (seed 4): each normalization read one more of a repeated direction after the
// number ("roll s0 degrees right right" lost one "right" per pass). The whole run is read at once now.
TEST(Canonical, ARepeatedDirectionAfterTheNumberIsReadAtOnce) {
  EXPECT_EQ(anonymize("roll right 20 deg right right gees").utterance.joined(), "roll s0 degrees gees");
  const std::string once = normalize_anonymized("roll s0 degrees right right");
  EXPECT_EQ(once, "roll s0 degrees");
  EXPECT_EQ(normalize_anonymized(once), once);
}

std::vector<std::string> groups_of(const Utterance& utterance) {
  std::vector<std::string> out;
  for (const ClauseGroup& group : utterance.groups) {
    std::string text;
    for (std::size_t k = group.begin; k < group.end; ++k) text += (text.empty() ? "" : " ") + utterance.tokens[k];
    out.push_back(text);
  }
  return out;
}

std::vector<std::string> string_values(const Utterance& utterance) {
  std::vector<std::string> out;
  for (const ExtractedValue& v : utterance.values)
    if (const auto* s = std::get_if<ast::String>(&v.value)) out.push_back(s->text);
  return out;
}

// Without "and" (typed that way, or dropped by the recognizer: bench/speech), a verb with an object of its own
// starts the next step instead of joining the name: not a find of an object named "marker grab it".
TEST(Canonical, AVerbWithItsObjectEndsTheNameBeforeIt) {
  using Words = std::vector<std::string>;
  const AnonymizeResult marker = anonymize("find the marker grab it");
  EXPECT_EQ(marker.utterance.joined(), "find the s0 then grab s1");
  EXPECT_EQ(string_values(marker.utterance), (Words{"marker", "marker"}));
  EXPECT_EQ(string_values(anonymize("grab the net find the red buoy").utterance), (Words{"net", "red buoy"}));
  EXPECT_EQ(string_values(anonymize("find the red buoy grab it bring it back").utterance),
            (Words{"red buoy", "red buoy", "red buoy"}));
  // A verb inside a name, with no object after it, stays a word of the name.
  EXPECT_EQ(string_values(anonymize("find the grab handle").utterance), (Words{"grab handle"}));
}

// The recognizer hears no commas: "before you grab the net, find the red buoy" arrives without one, and the
// verb with its object still ends the first step, so the construct runs the buoy first.
TEST(Canonical, BeforeYouWithoutACommaStillRunsTheSecondStepFirst) {
  EXPECT_EQ(groups_of(anonymize("before you grab the net find the red buoy").utterance),
            (std::vector<std::string>{"find the s1", "grab the s0"}));
}

// A motion, turn or wait with its number and unit is a whole step: a command right after it is the next one
// ("go forward 5 meters pass through the gate" lost the gate), while a prefix that no command opened keeps its
// body ("within 30 seconds find the buoy").
TEST(Canonical, ACommandAfterACompleteMotionStartsTheNextStep) {
  using Groups = std::vector<std::string>;
  EXPECT_EQ(groups_of(anonymize("go forward 5 meters pass through the gate").utterance),
            (Groups{"move s0 in the x direction", "do the gate task"}));
  EXPECT_EQ(groups_of(anonymize("turn left 90 degrees find the buoy").utterance),
            (Groups{"yaw s0 degrees", "find the s1"}));
  EXPECT_EQ(groups_of(anonymize("wait 5 seconds go forward 2 meters").utterance),
            (Groups{"wait s0 seconds", "move s1 in the x direction"}));
  EXPECT_EQ(groups_of(anonymize("within 30 seconds find the buoy").utterance), (Groups{"within s0 seconds find the s1"}));
  EXPECT_EQ(groups_of(anonymize("every 10 seconds say hello").utterance), (Groups{"every s0 seconds say s1"}));
  // The seed's own run-together speech stays as the seed has it.
  EXPECT_EQ(anonymize("say hello do the gate task").utterance.joined(), "say s0 do the gate task");
}

// A pause the recognizer writes as a comma between a verb and its particle: "clean, up" is "clean up", not an
// object named "up".
TEST(Canonical, APauseBeforeAParticleKeepsItTheVerbs) {
  EXPECT_EQ(anonymize("clean , up").utterance.joined(), "clean up");
  EXPECT_EQ(anonymize("tidy, up").utterance.joined(), anonymize("tidy up").utterance.joined());
  EXPECT_EQ(string_values(anonymize("clean, up the hull").utterance), (std::vector<std::string>{"hull"}));
}

// An object verb given a measurement ("seek 0.5 meters": a misheard "sink") would look for a thing named
// "0.5 meters"; it is an error naming the measurement. A count of things is still a name ("find 2 buoys").
TEST(Canonical, AMeasurementIsNoObject) {
  const AnonymizeResult seek = anonymize("seek 0.5 meters");
  ASSERT_EQ(seek.errors.size(), 1u);
  EXPECT_EQ(seek.errors[0].offset, 5u);
  EXPECT_EQ(seek.errors[0].message,
            "\"0.5 meters\" is a measurement, not something to seek: name the object, or use a motion verb to move "
            "(\"dive 2 meters\")");
  const AnonymizeResult grab = anonymize("go grab three feet");
  ASSERT_EQ(grab.errors.size(), 1u);
  EXPECT_EQ(grab.errors[0].message,
            "\"three feet\" is a measurement, not something to grab: name the object, or use a motion verb to move "
            "(\"dive 2 meters\")");
  EXPECT_TRUE(anonymize("find 2 buoys").ok());
  EXPECT_EQ(string_values(anonymize("find 2 buoys").utterance), (std::vector<std::string>{"2 buoys"}));
}

TEST(Canonical, ClauseGroups) {
  using Groups = std::vector<std::string>;
  EXPECT_EQ(groups_of(anonymize("say hi then move 2 in the x direction and then roll 30 degrees").utterance),
            (Groups{"say s0", "move s1 in the x direction", "roll s2 degrees"}));
  EXPECT_EQ(groups_of(anonymize("find the buoy, grab it and bring it back").utterance),
            (Groups{"find the s0", "grab s1", "bring s2"}));
  // A fallback binds its neighbours; a retry body runs to its count.
  EXPECT_EQ(groups_of(anonymize("say go then find the gate otherwise say lost").utterance),
            (Groups{"say s0", "find the s1 otherwise say s2"}));
  EXPECT_EQ(groups_of(anonymize("keep trying to find the buoy and grab it up to 3 times then say done").utterance),
            (Groups{"keep trying to find the s0 and grab s1 up to 3 times", "say s2"}));
  // "move 1 in the x direction, 2 in the y direction" stays one clause.
  EXPECT_EQ(groups_of(anonymize("move 1 in the x direction, 2 in the y direction").utterance),
            (Groups{"move s0 in the x direction and s1 in the y direction"}));
  // "before you X, Y" runs Y first; "X after you Y" runs Y first.
  EXPECT_EQ(groups_of(anonymize("before you dive 2 m, say \"going down\"").utterance),
            (Groups{"say s1", "move s0 in the z direction"}));
  EXPECT_EQ(groups_of(anonymize("say done after you surface 1 m").utterance),
            (Groups{"move s1 in the z direction", "say s0"}));
  EXPECT_EQ(groups_of(anonymize("after you find the buoy, grab it").utterance), (Groups{"find the s0", "grab s1"}));
}

TEST(Canonical, TrailingRepeatTakesTheRest) {
  const Utterance u = anonymize("say go, then repeat 3 times: move forward 1 m, turn left 90 degrees").utterance;
  EXPECT_EQ(groups_of(u), (std::vector<std::string>{"say s0", "move s1 in the x direction", "yaw s2 degrees"}));
  ASSERT_TRUE(u.repeat_tail.has_value());
  EXPECT_EQ(u.repeat_tail->count, 3);
  EXPECT_EQ(u.repeat_tail->first_group, 1u);
  EXPECT_FALSE(anonymize("move 2 in the x direction 3 times").utterance.repeat_tail.has_value());
}

TEST(Canonical, TokenSourcesPointAtTheWords) {
  const std::string typed = "please take a photo";
  const Utterance u = anonymize(typed).utterance;
  ASSERT_EQ(u.tokens.size(), u.token_sources.size());
  ASSERT_EQ(u.tokens, (std::vector<std::string>{"take", "a", "photo"}));
  EXPECT_EQ(typed.substr(u.token_sources[2].begin, u.token_sources[2].end - u.token_sources[2].begin), "photo");
}

}  // namespace
}  // namespace nlbtc::text
