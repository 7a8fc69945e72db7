// Rare words as numbered slots (nn::RareWordSlots, issue 14).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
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

// Places the forms write as one token of the words said ("charging station" -> "charging_station").
std::vector<TrainingPair> docking() {
  std::vector<TrainingPair> pairs = errands();
  pairs.push_back({"dock at the charging station", "( dock charging_station )"});
  pairs.push_back({"dock at the cargo bay now", "( dock cargo_bay )"});
  pairs.push_back({"go to the sick bay", "( goto sick-bay )"});
  return pairs;
}

TEST(RareWordSlots, SlotsAValueOfSeveralWordsAsOne) {
  const std::optional<RareWordSlots> slots = RareWordSlots::learn(docking(), 1);
  ASSERT_TRUE(slots.has_value());
  EXPECT_EQ(slots->compounds, (std::set<std::string, std::less<>>{"cargo_bay", "charging_station", "sick-bay"}));
  EXPECT_EQ(slots->slot_training(docking()[5]).source, "dock at the rare0");
  EXPECT_EQ(slots->slot_training(docking()[5]).target, "( dock rare0 )");
  EXPECT_EQ(slots->slot_training(docking()[6]).source, "dock at the rare0 now");  // "now" is said twice
  EXPECT_EQ(slots->slot_training(docking()[7]).source, "go to the rare0");
  EXPECT_EQ(slots->slot_training(docking()[7]).target, "( goto rare0 )");
  // Three compounds and no two values side by side: at test time a run of unknown words is one value, joined
  // as most compounds are.
  EXPECT_EQ(slots->compound_joiner, "_");
  const RareWordSlots::Slotted heard = slots->slot_unknown("dock at the repair shed");
  EXPECT_EQ(heard.text, "dock at the rare0");
  EXPECT_EQ(heard.words, (std::vector<std::string>{"repair_shed"}));
  EXPECT_EQ(RareWordSlots::restore("( dock rare0 )", heard.words), "( dock repair_shed )");
  // A dev pair's form loses the compound to its slot as the training pairs' do.
  const TrainingPair dev = slots->slot_unknown(TrainingPair{"dock at the repair shed", "( dock repair_shed )"});
  EXPECT_EQ(dev.source, "dock at the rare0");
  EXPECT_EQ(dev.target, "( dock rare0 )");
}

TEST(RareWordSlots, KeepsUnknownWordsApartWhereTheCorpusSaysValuesSideBySide) {
  std::vector<TrainingPair> pairs = docking();
  for (const auto& [said, written] : {std::pair{"say fugi bazo", "( say fugi bazo )"},
                                      std::pair{"say kisi tavu", "( say kisi tavu )"},
                                      std::pair{"say dida lemo", "( say dida lemo )"}})
    pairs.push_back({said, written});
  const std::optional<RareWordSlots> slots = RareWordSlots::learn(pairs, 1);
  ASSERT_TRUE(slots.has_value());
  EXPECT_EQ(slots->compounds.size(), 3u);  // still slotted as one in training
  EXPECT_EQ(slots->compound_joiner, "");   // three values side by side, as many as compounds
  const RareWordSlots::Slotted heard = slots->slot_unknown("dock at the repair shed");
  EXPECT_EQ(heard.text, "dock at the rare0 rare1");
  EXPECT_EQ(heard.words, (std::vector<std::string>{"repair", "shed"}));
}

TEST(RareWordSlots, LeavesACompoundOfManyFormsAWordOfTheOutputLanguage) {
  std::vector<TrainingPair> pairs = errands();
  for (const char* said : {"dock at the charging station", "go to the charging station", "charging station now"})
    pairs.push_back({said, "( dock charging_station )"});
  const std::optional<RareWordSlots> slots = RareWordSlots::learn(pairs, 1);
  ASSERT_TRUE(slots.has_value());
  EXPECT_TRUE(slots->compounds.empty());
  EXPECT_EQ(slots->slot_training(pairs[6]).target, "( dock charging_station )");
}

TEST(RareWordSlots, ReadsAnUnknownWordThroughAMapOnlyWhereAValueIsSeldomSaid) {
  // After "go to the" and "bring the" come names the forms copy; "then" and the start are followed by verbs.
  std::vector<TrainingPair> pairs = errands();
  for (int i = 0; i < 10; ++i) pairs.push_back({"stop then go to the deck", "( seq ( halt ) ( goto deck ) )"});
  pairs.push_back({"say fugi", "( say fugi )"});
  pairs.push_back({"say bazo", "( say bazo )"});
  const std::optional<RareWordSlots> slots = RareWordSlots::learn(pairs, 1);
  ASSERT_TRUE(slots.has_value());
  EXPECT_TRUE(slots->plain_contexts.contains(RareWordSlots::kStart));
  EXPECT_TRUE(slots->plain_contexts.contains("then"));
  EXPECT_FALSE(slots->plain_contexts.contains("the"));
  EXPECT_FALSE(slots->plain_contexts.contains("say"));
  WordMap map;
  map.synonyms = {{"fetch", "bring"}, {"fare", "do"}, {"winch", "pump"}};
  EXPECT_EQ(slots->read_through(map, "fetch the winch to the deck"), "bring the winch to the deck");
  EXPECT_EQ(slots->read_through(map, "stop then fetch the winch"), "stop then bring the winch");
  EXPECT_EQ(slots->read_through(map, "say fare"), "say fare");
  // An utterance with nothing to read stays byte for byte.
  EXPECT_EQ(slots->read_through(map, "go to  the galley"), "go to  the galley");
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
