// Unknown words read as training words through WordNet (nn::WordMap, issue 14), on a WordNet of a few entries,
// so the test needs no installed WordNet.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "nlbtc/nn.hpp"

namespace nlbtc::nn {
namespace {

// A WordNet of a few entries in WordNet 3.0's files and format (tests/nn/wordnet/README.md), copied to a
// directory of the test's own (ctest runs tests side by side) for the tests that spoil it.
constexpr const char* kWordNet = "tests/nn/wordnet";

std::string wordnet_copy(const std::string& test) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("nlbtc_word_map_" + test);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const auto& file : std::filesystem::directory_iterator(kWordNet))
    std::filesystem::copy_file(file.path(), dir / file.path().filename());
  return dir.string();
}

std::vector<TrainingPair> questions() {
  return {{"what states border s0", "( lambda $0 ( next_to:<> $0 s0 ) )"},
          {"which states border s1", "( lambda $0 ( next_to:<> $0 s1 ) )"},
          {"what rivers traverses s0", "( lambda $0 ( loc:<> $0 s0 ) )"},
          {"name a mountain in s0", "( lambda $0 ( mountain:<> $0 s0 ) )"},
          {"the longest river runs where", "( argmax:<> river:<> )"},
          {"go to the galley", "( goto galley )"}};
}

TEST(WordMap, ReadsUnknownWordsAsTrainingWordsOfTheirLemmaOrASense) {
  const WordMap map = WordMap::from_wordnet(kWordNet, questions(), 1);
  EXPECT_EQ(map.known_word_for("adjoining"), "border");     // a synonym, through its lemma "adjoin"
  EXPECT_EQ(map.known_word_for("adjoin"), "border");
  EXPECT_EQ(map.known_word_for("traversed"), "traverses");  // the lemma "traverse"
  EXPECT_EQ(map.known_word_for("mountains"), "mountain");   // a lemma the utterances hold is read as itself
  EXPECT_EQ(map.known_word_for("ran"), "runs");             // an exception of verb.exc
  // Never a comparative as a superlative, never onto a value the forms copy, never a word WordNet lacks.
  EXPECT_EQ(map.known_word_for("longer"), std::nullopt);
  EXPECT_EQ(map.known_word_for("kitchen"), std::nullopt);
  EXPECT_EQ(map.known_word_for("ampere"), std::nullopt);  // "A" is one of its senses, not the article
  EXPECT_EQ(map.known_word_for("glorp"), std::nullopt);
  EXPECT_EQ(map.known_word_for("s3"), std::nullopt);
  const auto unknown = [](std::string_view w) { return w == "adjoining" || w == "glorp"; };
  EXPECT_EQ(map.map_unknown("which states adjoining s0 glorp", unknown), "which states border s0 glorp");
}

TEST(WordMap, RoundTripsThroughTheModelsMetadata) {
  const WordMap map = WordMap::from_wordnet(kWordNet, questions(), 1);
  const std::string metadata = "seed=1\n" + map.to_metadata() + "epochs=90\n";
  EXPECT_NE(metadata.find("\ninflection_map="), std::string::npos);
  EXPECT_NE(metadata.find(" traverse>traverses\n"), std::string::npos) << metadata;
  const std::optional<WordMap> back = WordMap::from_metadata(metadata);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->inflections, map.inflections);
  EXPECT_EQ(back->synonyms, map.synonyms);
  EXPECT_EQ(WordMap::from_metadata("seed=1\n"), std::nullopt);
  EXPECT_EQ(WordMap::from_metadata("inflection_map=a>\nsynonym_map=\n"), std::nullopt);
}

TEST(WordMap, AWordSaidLessThanTheMinimumFrequencyIsNotKnown) {
  // At 2, "traverses" (in one utterance) will be <unk> to the model, so nothing may be read as it.
  const WordMap map = WordMap::from_wordnet(kWordNet, questions(), 2);
  EXPECT_EQ(map.known_word_for("traversed"), std::nullopt);
  EXPECT_EQ(map.known_word_for("adjoining"), "border");
}

TEST(WordMap, NamesTheFileAndLineThatIsNotWordNet) {
  const std::string dir = wordnet_copy("malformed");
  std::ofstream(dir + "/index.verb", std::ios::app) << "border v 9\n";
  try {
    (void)WordMap::from_wordnet(dir, questions(), 1);
    FAIL() << "a malformed index was read";
  } catch (const WordNetError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/index.verb:6: error: expected an index entry, found 'border v 9'");
  }
  const std::string other = wordnet_copy("missing");
  std::filesystem::remove(other + "/data.adv");
  try {
    (void)WordMap::from_wordnet(other, questions(), 1);
    FAIL() << "a missing file was not reported";
  } catch (const WordNetError& e) {
    EXPECT_EQ(std::string(e.what()),
              other + "/data.adv: cannot open: No such file or directory (WordNet's files: Debian wordnet-base)");
  }
}

}  // namespace
}  // namespace nlbtc::nn
