// Coverage over the seed data: every seed utterance gets concrete values in
// place of its placeholders (numbers where a number is meant, phrases where
// speech or an object is meant), dressed the way people type (capitals,
// commas, "please", a final period), and anonymize() must give back exactly
// the seed's anonymized utterance (after normalize_anonymized) and the values.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "nlbtc/text.hpp"

namespace nlbtc::text {
namespace {

std::vector<std::string> split_words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& word : words) out.append(out.empty() ? "" : " ").append(word);
  return out;
}

bool is_placeholder(const std::string& word) {
  return word.size() >= 2 && word[0] == 's' &&
         std::all_of(word.begin() + 1, word.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<std::string> seed_utterances(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);  // a missing input fails the test
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    // 7 published lines have no TAB, some have it inside the LF: the utterance ends at the first " (".
    const std::size_t cut = std::min(line.find('\t'), line.find(" ("));
    out.push_back(line.substr(0, cut));
  }
  return out;
}

// The test's own, deliberately simple reading of what a placeholder stands for:
// a phrase if a speech/object verb governs it within its clause, else a number.
bool wants_phrase(const std::vector<std::string>& words, std::size_t at) {
  static const std::set<std::string> phrase_verbs = {
      "say",   "speak", "tell",   "utter", "vocalize", "communicate", "ay",      "mention", "saying",
      "find",  "locate", "detect", "aquire", "look",    "bring",       "give",    "deliver", "grab",
      "pick",  "escort", "guide", "clean",    "wash",        "scrub",   "declutter", "tidy"};
  static const std::set<std::string> clause_ends = {"then", "and", "next", "subsequently", "afterwards", "after"};
  for (std::size_t k = at; k-- > 0;) {
    if (clause_ends.count(words[k]) || is_placeholder(words[k])) return false;
    if (phrase_verbs.count(words[k])) return true;
  }
  return false;
}

struct Typed {
  std::string spelling;
  BoundValue value;
};

const std::vector<Typed>& typed_numbers() {
  static const std::vector<Typed> numbers = {
      {"2", ast::Number{2, "2"}},          {"2.5", ast::Number{2.5, "2.5"}},
      {"-3", ast::Number{-3, "-3"}},       {"0.75", ast::Number{0.75, "0.75"}},
      {"ten", ast::Number{10, "10"}},      {"twenty five", ast::Number{25, "25"}},
      {"+4", ast::Number{4, "4"}},         {".5", ast::Number{0.5, "0.5"}},
      {"a hundred", ast::Number{100, "100"}}, {"forty-two", ast::Number{42, "42"}},
      {"180", ast::Number{180, "180"}},    {"minus 7", ast::Number{-7, "-7"}},
  };
  return numbers;
}

const std::vector<Typed>& typed_phrases() {
  static const std::vector<Typed> phrases = {
      {"hello", ast::String{"hello"}},
      {"Gate Passed", ast::String{"Gate Passed"}},
      {"orange buoy", ast::String{"orange buoy"}},
      {"wrench", ast::String{"wrench"}},
      {"'then we go'", ast::String{"then we go"}},
      {"red flare", ast::String{"red flare"}},
      {"\"3 cheers and 2 hoorays\"", ast::String{"3 cheers and 2 hoorays"}},
      {"tool box", ast::String{"tool box"}},
      {"don't stop", ast::String{"don't stop"}},
  };
  return phrases;
}

struct Case {
  std::string typed;
  std::string expected_tokens;
  std::vector<BoundValue> expected_values;
};

Case make_case(const std::string& seed, std::size_t line_index, std::size_t& number_pick, std::size_t& phrase_pick) {
  const std::vector<std::string> words = split_words(normalize_anonymized(seed));
  Case result;
  std::vector<std::string> typed;
  std::vector<std::string> expected;
  for (std::size_t k = 0; k < words.size(); ++k) {
    if (!is_placeholder(words[k])) {
      typed.push_back(words[k]);
      expected.push_back(words[k]);
      continue;
    }
    const bool phrase = wants_phrase(words, k);
    const auto& pool = phrase ? typed_phrases() : typed_numbers();
    const Typed& pick = pool[(phrase ? phrase_pick++ : number_pick++) % pool.size()];
    typed.push_back(pick.spelling);
    expected.push_back(std::string("s").append(std::to_string(result.expected_values.size())));
    result.expected_values.push_back(pick.value);
  }
  result.expected_tokens = join(expected);
  std::string text = join(typed);
  // Dress it up the way people type, deterministically by line.
  if (line_index % 7 == 0) {
    for (std::size_t at = text.find(" then "); at != std::string::npos; at = text.find(" then ", at + 7))
      text.replace(at, 6, ", then ");
  }
  if (line_index % 3 == 0 && !text.empty() && text[0] >= 'a' && text[0] <= 'z') text[0] = static_cast<char>(text[0] - 32);
  if (line_index % 5 == 0) text = std::string("Please ").append(text);
  if (line_index % 4 == 0) text += ".";
  if (line_index % 11 == 0) text += "!";
  result.typed = text;
  return result;
}

std::string describe(const std::vector<BoundValue>& values) {
  std::string out;
  for (std::size_t k = 0; k < values.size(); ++k) {
    out.append(" s").append(std::to_string(k)).append("=");
    if (const auto* number = std::get_if<ast::Number>(&values[k])) {
      out.append("N(").append(number->spelling).append(")");
    } else {
      out.append("S(").append(std::get<ast::String>(values[k]).text).append(")");
    }
  }
  return out;
}

TEST(SeedCoverage, TypedSeedUtterancesComeBackAnonymized) {
  std::vector<std::string> seeds = seed_utterances(std::string(NLBTC_SOURCE_DIR) + "/data/seed/train_data.txt");
  const std::vector<std::string> test = seed_utterances(std::string(NLBTC_SOURCE_DIR) + "/data/seed/test_data.txt");
  seeds.insert(seeds.end(), test.begin(), test.end());
  ASSERT_EQ(seeds.size(), 1250u);  // 1000 train + 250 test

  std::size_t number_pick = 0;
  std::size_t phrase_pick = 0;
  std::size_t matched = 0;
  std::size_t shown = 0;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const Case c = make_case(seeds[i], i, number_pick, phrase_pick);
    const AnonymizeResult result = anonymize(c.typed);
    std::vector<BoundValue> values = result.utterance.bound_values();
    for (BoundValue& value : values)  // units are checked in canonical_test.cpp
      if (auto* number = std::get_if<ast::Number>(&value)) number->unit.clear();
    const bool same = result.ok() && result.utterance.joined() == c.expected_tokens && values == c.expected_values;
    if (same) {
      ++matched;
    } else if (shown++ < 40) {
      std::cout << "MISS typed:    " << c.typed << "\n     expected: " << c.expected_tokens
                << describe(c.expected_values) << "\n     got:      " << result.utterance.joined()
                << describe(result.utterance.bound_values()) << "\n";
    }
  }
  const double rate = 100.0 * static_cast<double>(matched) / static_cast<double>(seeds.size());
  std::cout << "seed coverage: " << matched << " / " << seeds.size() << " = " << rate << "%\n";
  EXPECT_GE(rate, 98.0);
  // The exact figure, so any change in coverage is noticed (update it with the reason).
  EXPECT_EQ(matched, 1246u);  // misses: "locate five of s0", "tell me who that s0 is", "and goal", "grab and s0 object"
}

// Training data must look exactly like what anonymize() produces: normalizing
// twice changes nothing.
TEST(SeedCoverage, NormalizationIsIdempotentOnTheSeed) {
  const std::vector<std::string> seeds = seed_utterances(std::string(NLBTC_SOURCE_DIR) + "/data/seed/train_data.txt");
  std::size_t changed = 0;
  for (const std::string& seed : seeds) {
    const std::string once = normalize_anonymized(seed);
    EXPECT_EQ(normalize_anonymized(once), once) << seed;
    if (once != join(split_words(seed))) {
      ++changed;
      std::cout << "normalized: " << seed << "\n        ->  " << once << "\n";
    }
  }
  std::cout << "seed train utterances changed by normalize_anonymized: " << changed << " / " << seeds.size() << "\n";
  // 3 x "move s0 x, move s1 z, and s2 y" (comma before a command reads "then"),
  // "degreess", "taks", "witth", "ara" (spelling), "robot pelase give" (polite),
  // "then then" (one connector): 9. The canonical pass (issue 10) adds 25, each
  // of these kinds: "foward" -> "forward" (typo fix); task phrases ("do gate",
  // "perform goal", "execute the goal duty" -> "do the gate/goal task"); "move s0
  // feet" -> "move s0 in the x direction"; "flatten at a depth of s2" -> "flatten
  // s2"; "please rotate" -> "yaw"; "radians" -> "degrees" (the unit stays on the
  // number); value-less clean -> "clean up"; fillers ("right now", "slowly").
  EXPECT_EQ(changed, 34u);
}

}  // namespace
}  // namespace nlbtc::text
