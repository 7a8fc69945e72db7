// Pronunciations for the LM's words: the dictionaries given (a team's own first,
// then PocketSphinx's cmudict), and for a word none has, a guess -- the word
// split into dictionary words, else letter-to-sound rules. Guesses are listed
// so that a team can put the right pronunciation in its own dictionary.
#include <algorithm>
#include <array>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

#include "nlbtc/speech_model.hpp"

namespace nlbtc::speech {

void PronouncingDictionary::add_entries(std::string_view text) {
  std::istringstream in{std::string(text)};
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind(";;;", 0) == 0) continue;
    std::istringstream fields(line);
    std::string word;
    fields >> word;
    // "word(2)" is the second pronunciation of "word".
    if (const std::size_t paren = word.find('('); paren != std::string::npos && paren > 0) word.erase(paren);
    std::string phones, phone;
    while (fields >> phone) {
      if (phone[0] == '#') break;  // cmudict comments after the phones
      // Stress digits (AH0, EY1) are dropped: the en-us acoustic model has no stressed phones.
      while (!phone.empty() && phone.back() >= '0' && phone.back() <= '9') phone.pop_back();
      phones += (phones.empty() ? "" : " ") + phone;
    }
    if (word.empty() || phones.empty()) continue;
    std::vector<std::string>& list = entries_[word];
    if (std::find(list.begin(), list.end(), phones) == list.end()) list.push_back(phones);
  }
}

const std::vector<std::string>* PronouncingDictionary::find(const std::string& word) const {
  const auto found = entries_.find(word);
  return found == entries_.end() ? nullptr : &found->second;
}

namespace {

// Letter-to-sound rules, longest spelling first: rough, but every phone is one
// the acoustic model knows, and the guess is reported.
struct Rule {
  std::string_view letters;
  std::string_view phones;
};
constexpr std::array kRules = {
    Rule{"tion", "SH AH N"}, Rule{"sion", "ZH AH N"}, Rule{"ough", "AO"},  Rule{"augh", "AO"},
    Rule{"igh", "AY"},       Rule{"tch", "CH"},       Rule{"sch", "S K"},  Rule{"ck", "K"},
    Rule{"ch", "CH"},        Rule{"sh", "SH"},        Rule{"th", "TH"},    Rule{"ph", "F"},
    Rule{"wh", "W"},         Rule{"qu", "K W"},       Rule{"ng", "NG"},    Rule{"kn", "N"},
    Rule{"ee", "IY"},        Rule{"ea", "IY"},        Rule{"oo", "UW"},    Rule{"ou", "AW"},
    Rule{"ow", "OW"},        Rule{"oi", "OY"},        Rule{"oy", "OY"},    Rule{"ai", "EY"},
    Rule{"ay", "EY"},        Rule{"au", "AO"},        Rule{"aw", "AO"},    Rule{"ie", "IY"},
    Rule{"ei", "EY"},        Rule{"er", "ER"},        Rule{"ir", "ER"},    Rule{"ur", "ER"},
    Rule{"ar", "AA R"},      Rule{"or", "AO R"},      Rule{"a", "AE"},     Rule{"b", "B"},
    Rule{"c", "K"},          Rule{"d", "D"},          Rule{"e", "EH"},     Rule{"f", "F"},
    Rule{"g", "G"},          Rule{"h", "HH"},         Rule{"i", "IH"},     Rule{"j", "JH"},
    Rule{"k", "K"},          Rule{"l", "L"},          Rule{"m", "M"},      Rule{"n", "N"},
    Rule{"o", "AA"},         Rule{"p", "P"},          Rule{"q", "K"},      Rule{"r", "R"},
    Rule{"s", "S"},          Rule{"t", "T"},          Rule{"u", "AH"},     Rule{"v", "V"},
    Rule{"w", "W"},          Rule{"x", "K S"},        Rule{"y", "Y"},      Rule{"z", "Z"},
    Rule{"0", "Z IH R OW"},  Rule{"1", "W AH N"},     Rule{"2", "T UW"},   Rule{"3", "TH R IY"},
    Rule{"4", "F AO R"},     Rule{"5", "F AY V"},     Rule{"6", "S IH K S"}, Rule{"7", "S EH V AH N"},
    Rule{"8", "EY T"},       Rule{"9", "N AY N"},
};

std::string letter_to_sound(const std::string& word) {
  std::string phones;
  for (std::size_t at = 0; at < word.size();) {
    // A silent final e ("gate" is not "gatey").
    if (at + 1 == word.size() && word[at] == 'e' && at > 1) break;
    bool matched = false;
    for (const Rule& rule : kRules) {
      if (word.compare(at, rule.letters.size(), rule.letters) == 0) {
        phones += (phones.empty() ? "" : " ") + std::string(rule.phones);
        at += rule.letters.size();
        matched = true;
        break;
      }
    }
    if (!matched) ++at;  // an apostrophe or a byte no rule spells: silent
  }
  return phones.empty() ? "SIL" : phones;
}

}  // namespace

std::string british_pronunciation(const std::string& word, const std::string& phones) {
  static const std::set<std::string_view> kVowels = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER",
                                                     "EY", "IH", "IY", "OW", "OY", "UH", "UW"};
  // The BATH set among words an operator says: AE in US English, AA in southern British.
  static const std::set<std::string_view> kBathWords = {
      "advance", "advanced", "aft",   "after",  "afterwards", "answer", "ask",    "asked",  "blast",
      "branch",  "can't",    "cant",  "cast",   "chance",     "class",  "dance",  "draft",  "fast",
      "faster",  "glass",    "graph", "grasp",  "grass",      "half",   "last",   "laugh",  "mast",
      "pass",    "passes",   "passing", "past", "path",       "plant",  "raft",   "rather", "sample",
      "shaft",   "staff",    "task",  "vast"};
  std::istringstream in(phones);
  const std::vector<std::string> us{std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
  std::vector<std::string> british;
  for (std::size_t i = 0; i < us.size(); ++i) {
    const std::string& phone = us[i];
    const bool vowel_follows = i + 1 < us.size() && kVowels.count(us[i + 1]);
    if (phone == "R" && !british.empty() && kVowels.count(british.back()) && !vowel_follows) {
      if (british.back() == "IH" || british.back() == "EH" || british.back() == "UH") british.push_back("AH");
      continue;
    }
    if (phone == "ER" && !vowel_follows) british.push_back("AH");
    else if (phone == "AE" && kBathWords.count(word)) british.push_back("AA");
    else if (phone == "AA" && (i + 1 == us.size() || us[i + 1] != "R")) british.push_back("AO");
    else british.push_back(phone);
  }
  std::string out;
  for (const std::string& p : british) out += (out.empty() ? "" : " ") + p;
  return out;
}

std::string guess_pronunciation(const std::string& word, const PronouncingDictionary& dictionary) {
  // Fewest dictionary words (each at least two letters) that spell the word.
  const std::size_t n = word.size();
  constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<int> pieces(n + 1, kNone);
  std::vector<std::size_t> from(n + 1, 0);
  pieces[0] = 0;
  for (std::size_t end = 2; end <= n; ++end) {
    for (std::size_t begin = 0; begin + 2 <= end; ++begin) {
      if (pieces[begin] == kNone || pieces[begin] + 1 >= pieces[end]) continue;
      if (dictionary.contains(word.substr(begin, end - begin))) {
        pieces[end] = pieces[begin] + 1;
        from[end] = begin;
      }
    }
  }
  if (n == 0 || pieces[n] == kNone) return letter_to_sound(word);
  std::vector<std::string> parts;
  for (std::size_t end = n; end > 0; end = from[end]) parts.insert(parts.begin(), word.substr(from[end], end - from[end]));
  std::string phones;
  for (const std::string& part : parts) phones += (phones.empty() ? "" : " ") + dictionary.find(part)->front();
  return phones;
}

}  // namespace nlbtc::speech
