// Rare words as numbered slots (nn::RareWordSlots, issue 14).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nlbtc/nn.hpp"

namespace nlbtc::nn {
namespace {

// Names said once each, repeated by the forms; the verbs, "the", "to" and "deck" are said more often.
std::vector<TrainingPair> errands() {
  return {{"go to the galley", "( goto galley )"},   {"go to the bridge", "( goto bridge )"},
          {"go to the hold", "( goto hold )"},       {"bring the pump to the deck", "( bring pump deck )"},
          {"bring the hose to the deck now", "( bring hose deck )"}};
}

TEST(RareWordSlots, SlotsWordsSaidRarelyOnBothSidesNumberedInOrder) {
  const std::optional<RareWordSlots> slots = RareWordSlots::learn(errands(), 1);
  ASSERT_TRUE(slots.has_value());
    // "deck" is in two utterances: a word; "pump" in one: a slot, and so is "now", which no form repeats.
  EXPECT_EQ(slots->slot_training(errands()[3]).source, "bring the rare0 to the deck");
  EXPECT_EQ(slots->slot_training(errands()[3]).target, "( bring rare0 deck )");
  EXPECT_EQ(slots->slot_training(errands()[4]).source, "bring the rare0 to the deck rare1");
  EXPECT_EQ(slots->slot_training(errands()[4]).target, "( bring rare0 deck )");
  // At test time a word never seen is one too; a word said twice keeps its slot.
  const RareWordSlots::Slotted heard = RareWordSlots::slot("bring the winch to the winch room", [&](std::string_view w) { return slots->is_unknown(w); });
  EXPECT_EQ(heard.text, "bring the rare0 to the rare0 rare1");
  EXPECT_EQ(heard.words, (std::vector<std::string>{"winch", "room"}));
  EXPECT_EQ(RareWordSlots::restore("( bring rare0 rare1 ) rare7", heard.words), "( bring winch room ) rare7");
}

TEST(RareWordSlots, SlotsAWordTheFormsRepeatUpToTheCount) {
  // "deck" and "bring" are in two utterances and two forms: words at 1, slots where a form repeats them at 2.
  const std::optional<RareWordSlots> slots = RareWordSlots::learn(errands(), 2);
  ASSERT_TRUE(slots.has_value());
  EXPECT_EQ(slots->slot_training(errands()[3]).source, "rare0 the rare1 to the rare2");
  EXPECT_EQ(slots->slot_training(errands()[3]).target, "( rare0 rare1 rare2 )");
  // "go" is in three utterances: a word; the utterance slots "deck" where its form repeats it, not elsewhere.
  const TrainingPair said_not_written = {"go to the deck", "( goto bridge )"};
  EXPECT_EQ(slots->slot_training(said_not_written).source, "go to the deck");
  EXPECT_FALSE(slots->is_unknown("go"));
  EXPECT_TRUE(slots->is_unknown("deck"));
}

TEST(RareWordSlots, LeavesACorpusWithNothingToCopyAlone) {
  // Anonymized already, as GeoQuery and the robot corpus are: "s0" is never a slot, and nothing else is copied.
  const std::vector<TrainingPair> geo = {{"which states border s0", "( lambda $0 ( next_to:<> $0 s0 ) )"},
                                         {"what is the capital of s1", "( capital:<> s1 )"}};
  EXPECT_FALSE(RareWordSlots::learn(geo, 1).has_value());
  // A word said once but written in many forms belongs to the output language ("words" in the robot LFs).
  std::vector<TrainingPair> robot = {{"say s0 words", "( say ( words s0 ) )"},
                                     {"say s0", "( say ( words s0 ) )"},
                                     {"speak s0", "( say ( words s0 ) )"}};
  EXPECT_FALSE(RareWordSlots::learn(robot, 1).has_value());
  EXPECT_FALSE(RareWordSlots::learn(errands(), 0).has_value());
  // A corpus that already has a token spelled like a slot is not given slots that would collide with it.
  std::vector<TrainingPair> clash = errands();
  clash.push_back({"go to rare1", "( goto rare1 )"});
  EXPECT_FALSE(RareWordSlots::learn(clash, 1).has_value());
}

TEST(RareWordSlots, ReadsOnlyItsOwnSpelling) {
  EXPECT_EQ(RareWordSlots::slot_index("rare12"), 12u);
  EXPECT_FALSE(RareWordSlots::slot_index("rare").has_value());
  EXPECT_FALSE(RareWordSlots::slot_index("rarely").has_value());
  EXPECT_FALSE(RareWordSlots::slot_index("rare1x").has_value());
  EXPECT_FALSE(RareWordSlots::slot_index("s0").has_value());
}

}  // namespace
}  // namespace nlbtc::nn
