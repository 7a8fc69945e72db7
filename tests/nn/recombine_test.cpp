// Data recombination on small GeoQuery-like corpora.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <string>
#include <vector>

#include "nlbtc/nn.hpp"

namespace nlbtc::nn {
namespace {

const TrainingPair kBorder = {"which states border s0",
                              "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) ) )"};
const TrainingPair kLargest = {"what is the largest state",
                               "( argmax:<> ( lambda $0 ( state:<> $0 ) ) ( lambda $1 ( size:<> $1 ) ) )"};
// Shows that a largest-state phrase goes where a state's name goes: the phrase's type is learned from it.
const TrainingPair kBorderLargest = {
    "which states border the largest state",
    "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 ( argmax:<> ( lambda $1 ( state:<> $1 ) ) ( lambda $2 "
    "( size:<> $2 ) ) ) ) ) )"};
const TrainingPair kCapital = {"what is the capital of s0", "( capital:<> s0 )"};

TEST(Recombine, PutsAWholePhraseWhereAnEntityOfItsTypeIsNamed) {
  const std::vector<TrainingPair> corpus = {kBorder, kLargest, kBorderLargest, kCapital};
  // One template is left that does not give back a pair of the corpus: the capital of s0.
  const std::vector<TrainingPair> made = recombine(corpus, 5, 1);
  ASSERT_EQ(made.size(), 1u);
  EXPECT_EQ(made[0].source, "what is the capital of the largest state");
  EXPECT_EQ(made[0].target,
            "( capital:<> ( argmax:<> ( lambda $0 ( state:<> $0 ) ) ( lambda $1 ( size:<> $1 ) ) ) )");
}

TEST(Recombine, RenumbersVariablesAndEntitiesAsTheCorpusDoes) {
  const std::vector<TrainingPair> corpus = {
      {"which states border s0 and s1",
       "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) ( next_to:<> $0 s1 ) ) )"},
      {"what is the largest state bordering s0",
       "( argmax:<> ( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) ) ) ( lambda $1 ( size:<> $1 ) ) )"},
      // The type of the phrase, and a form long enough for what is made.
      {"which states border s0 and the largest state bordering s1",
       "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) ( next_to:<> $0 ( argmax:<> ( lambda $1 ( and:<> "
       "( state:<> $1 ) ( next_to:<> $1 s1 ) ) ) ( lambda $2 ( size:<> $2 ) ) ) ) ) )"},
  };
  const std::vector<TrainingPair> made = recombine(corpus, 10, 3);
  const std::set<std::pair<std::string, std::string>> got = [&] {
    std::set<std::pair<std::string, std::string>> s;
    for (const TrainingPair& p : made) s.insert({p.source, p.target});
    return s;
  }();
  // s0 of the first example replaced: the donor's own s0 becomes s0, the template's s1 stays s1.
  EXPECT_TRUE(got.count(
      {"which states border the largest state bordering s0 and s1",
       "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 ( argmax:<> ( lambda $1 ( and:<> ( state:<> $1 ) ( "
       "next_to:<> $1 s0 ) ) ) ( lambda $2 ( size:<> $2 ) ) ) ) ( next_to:<> $0 s1 ) ) )"}))
      << made.size();
  for (const TrainingPair& p : made) {
    // Never a pair of the corpus; every form one the corpus's grammar holds (variables in order, bound).
    for (const TrainingPair& c : corpus) EXPECT_FALSE(c.source == p.source && c.target == p.target) << p.source;
    std::vector<TrainingPair> with = corpus;
    with.push_back(p);
    const std::optional<OutputGrammar> grammar = OutputGrammar::learn(with);
    ASSERT_TRUE(grammar) << p.target;
    EXPECT_TRUE(grammar->rules().variables_in_order) << p.target;
    EXPECT_TRUE(grammar->rules().variables_bound) << p.target;
    EXPECT_TRUE(grammar->rules().covers_source) << p.source << " / " << p.target;
    // Entities numbered from 0 per type in the order the utterance names them.
    std::vector<std::string> states;
    for (const std::string& w : tokenize(p.source))
      if (std::regex_match(w, std::regex("s[0-9]+")) && std::find(states.begin(), states.end(), w) == states.end())
        states.push_back(w);
    for (std::size_t i = 0; i < states.size(); ++i) EXPECT_EQ(states[i], "s" + std::to_string(i)) << p.source;
  }
}

TEST(Recombine, IsTheSameForTheSameSeed) {
  const std::vector<TrainingPair> corpus = {kBorder, kLargest, kBorderLargest, kCapital,
                                            {"how big is s0", "( size:<> s0 )"}};
  const std::vector<TrainingPair> a = recombine(corpus, 4, 7), b = recombine(corpus, 4, 7);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].source, b[i].source);
    EXPECT_EQ(a[i].target, b[i].target);
  }
  EXPECT_EQ(a.size(), 2u);  // the capital and the size of the largest state
}

TEST(Recombine, MakesNothingWhereItDoesNotApply) {
  // No phrase of a known type: nothing to put anywhere.
  EXPECT_TRUE(recombine(std::vector<TrainingPair>{kBorder, kLargest, kCapital}, 5, 1).empty());
  // Forms that are not s-expressions.
  EXPECT_TRUE(recombine(std::vector<TrainingPair>{{"cities in s0", "select name from city where state = s0"}}, 5, 1)
                  .empty());
  EXPECT_TRUE(recombine(std::vector<TrainingPair>{kBorder, kLargest, kBorderLargest, kCapital}, 0, 1).empty());
}

}  // namespace
}  // namespace nlbtc::nn
