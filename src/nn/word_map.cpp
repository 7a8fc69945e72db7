// Unknown words read as training words through WordNet (nn.hpp, WordMap).
//
// WordNet 3.0's files (wndb(5WN)): index.POS lines are "lemma pos synset_cnt p_cnt [ptr...] sense_cnt
// tagsense_cnt offset...", most frequent sense first; data.POS lines are "offset lex_filenum ss_type w_cnt(hex)
// word lex_id ..."; POS.exc lines are "inflected lemma...". Lines of the licence header start with spaces.
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "nlbtc/nn.hpp"

namespace nlbtc::nn {
namespace {

constexpr std::array<std::string_view, 4> kPartsOfSpeech = {"noun", "verb", "adj", "adv"};
constexpr std::size_t kSensesPerPartOfSpeech = 3;  // past the third, a sense is rarely what a paraphrase meant
// Neither from nor onto a shorter word: WordNet's senses of "u", "s", "id" or "a" (an ampere) are not the words.
constexpr std::size_t kShortestMappedWord = 3;

struct Detachment {
  std::string_view suffix, replacement;
};
// WordNet's morphy rules, by part of speech.
const std::array<std::vector<Detachment>, 4>& detachments() {
  static const std::array<std::vector<Detachment>, 4> rules = {
      std::vector<Detachment>{{"s", ""}, {"ses", "s"}, {"xes", "x"}, {"zes", "z"}, {"ches", "ch"}, {"shes", "sh"},
                              {"men", "man"}, {"ies", "y"}},
      std::vector<Detachment>{{"s", ""}, {"ies", "y"}, {"es", "e"}, {"es", ""}, {"ed", "e"}, {"ed", ""},
                              {"ing", "e"}, {"ing", ""}},
      std::vector<Detachment>{{"er", ""}, {"est", ""}, {"er", "e"}, {"est", "e"}},
      std::vector<Detachment>{}};
  return rules;
}

bool lower_case_word(std::string_view w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return c >= 'a' && c <= 'z'; });
}

// The word and what the rules detach from it, in the rules' order, each once.
std::vector<std::string> candidate_lemmas(std::string_view word, std::size_t part) {
  std::vector<std::string> out{std::string(word)};
  for (const Detachment& d : detachments()[part])
    if (word.size() > d.suffix.size() + 1 && word.ends_with(d.suffix)) {
      std::string lemma = std::string(word.substr(0, word.size() - d.suffix.size())) + std::string(d.replacement);
      if (std::find(out.begin(), out.end(), lemma) == out.end()) out.push_back(std::move(lemma));
    }
  return out;
}

bool degrees_differ(std::string_view unknown, std::string_view known) {
  return (unknown.ends_with("er") && known.ends_with("est")) || (unknown.ends_with("est") && known.ends_with("er"));
}

std::vector<std::string> fields(std::string_view line) {
  std::vector<std::string> out;
  std::istringstream in{std::string(line)};
  for (std::string f; in >> f;) out.push_back(std::move(f));
  return out;
}

using Offsets = std::vector<std::uint32_t>;
// A part of speech's synsets that matter, by offset.
using Synsets = std::map<std::uint32_t, std::vector<std::string>>;

bool digits(const std::string& s, std::size_t longest, std::size_t& out) {
  if (s.empty() || s.size() > longest ||
      !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  out = std::stoul(s);
  return true;
}

// Streams a file line by line (data.noun alone is 15 MB: nothing of WordNet is held whole), skipping the licence.
template <class PerLine>
void for_each_line(const std::string& path, PerLine per_line) {
  std::ifstream in(path);
  if (!in)
    throw WordNetError(path + ": cannot open: " + std::strerror(errno) + " (WordNet's files: Debian wordnet-base)");
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line[0] != ' ') per_line(number, line);
  }
}

std::string file_of(const std::string& directory, std::string_view kind, std::size_t part) {
  return directory + "/" + std::string(kind) + "." + std::string(kPartsOfSpeech[part]);
}

// Every entry of index.POS: its lemma and the offsets of its senses, most frequent first.
template <class PerEntry>
void for_each_index_entry(const std::string& directory, std::size_t part, PerEntry per_entry) {
  const std::string path = file_of(directory, "index", part);
  for_each_line(path, [&](int number, const std::string& line) {
    const std::vector<std::string> f = fields(line);
    const std::string where = path + ":" + std::to_string(number) + ": error: ";
    std::size_t synsets = 0, pointers = 0;
    if (f.size() < 4 || !digits(f[2], 6, synsets) || !digits(f[3], 6, pointers) ||
        f.size() != 4 + pointers + 2 + synsets)
      throw WordNetError(where + "expected an index entry, found '" + line.substr(0, 60) + "'");
    Offsets offsets;
    for (std::size_t k = f.size() - synsets; k < f.size(); ++k) {
      std::size_t offset = 0;
      if (!digits(f[k], 9, offset)) throw WordNetError(where + "expected a synset offset, found '" + f[k] + "'");
      offsets.push_back(static_cast<std::uint32_t>(offset));
    }
    per_entry(f[0], offsets);
  });
}

// The synsets of data.POS that hold a word `keep` accepts.
Synsets read_synsets(const std::string& directory, std::size_t part,
                     const std::function<bool(const std::string&)>& keep) {
  Synsets kept;
  const std::string path = file_of(directory, "data", part);
  for_each_line(path, [&](int number, const std::string& line) {
    const std::vector<std::string> f = fields(line);
    std::size_t words = 0, offset = 0;
    if (f.size() < 4 || !digits(f[0], 9, offset) || f[3].size() != 2 ||
        !std::all_of(f[3].begin(), f[3].end(), [](unsigned char c) { return std::isxdigit(c); }) ||
        f.size() < 4 + 2 * (words = std::stoul(f[3], nullptr, 16)))
      throw WordNetError(path + ":" + std::to_string(number) + ": error: expected a synset, found '" +
                         line.substr(0, 60) + "'");
    std::vector<std::string> members;
    for (std::size_t k = 0; k < words; ++k) {
      std::string w = f[4 + 2 * k];
      if (const std::size_t marker = w.find('('); marker != std::string::npos) w.erase(marker);  // "long(a)"
      std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return std::tolower(c); });
      members.push_back(std::move(w));
    }
    if (std::any_of(members.begin(), members.end(), keep)) kept.emplace(static_cast<std::uint32_t>(offset), members);
  });
  return kept;
}

using Exceptions = std::map<std::string, std::vector<std::string>, std::less<>>;

// Every lemma the word may be an inflection of, by part of speech in order: its exceptions and what the rules
// detach, where WordNet's index has them (`lemmas_in_index`).
std::vector<std::string> lemmas_of(const std::string& word, const std::array<Exceptions, 4>& exceptions,
                                   const std::array<std::set<std::string, std::less<>>, 4>& lemmas_in_index) {
  std::vector<std::string> out;
  const auto add = [&](const std::string& lemma, std::size_t part) {
    if (lemmas_in_index[part].contains(lemma) && std::find(out.begin(), out.end(), lemma) == out.end())
      out.push_back(lemma);
  };
  for (std::size_t part = 0; part < kPartsOfSpeech.size(); ++part) {
    if (const auto e = exceptions[part].find(word); e != exceptions[part].end())
      for (const std::string& lemma : e->second) add(lemma, part);
    for (const std::string& lemma : candidate_lemmas(word, part)) add(lemma, part);
  }
  return out;
}

// "inflection_map=" or "synonym_map=": its entries "key>value", space-separated.
void write_entries(std::string& out, std::string_view key, const std::map<std::string, std::string, std::less<>>& m) {
  out += key;
  bool first = true;
  for (const auto& [from, to] : m) {
    out += (first ? "" : " ") + from + ">" + to;
    first = false;
  }
  out += "\n";
}

std::optional<std::map<std::string, std::string, std::less<>>> read_entries(std::string_view metadata,
                                                                            std::string_view key) {
  std::size_t at = metadata.find(key);
  while (at != std::string_view::npos && at > 0 && metadata[at - 1] != '\n') at = metadata.find(key, at + 1);
  if (at == std::string_view::npos) return std::nullopt;
  const std::size_t end = std::min(metadata.find('\n', at), metadata.size());
  std::map<std::string, std::string, std::less<>> m;
  for (const std::string& entry : fields(metadata.substr(at + key.size(), end - at - key.size()))) {
    const std::size_t arrow = entry.find('>');
    if (arrow == std::string::npos || arrow == 0 || arrow + 1 == entry.size()) return std::nullopt;
    m.emplace(entry.substr(0, arrow), entry.substr(arrow + 1));
  }
  return m;
}

constexpr std::string_view kInflectionKey = "inflection_map=", kSynonymKey = "synonym_map=";

}  // namespace

WordMap WordMap::from_wordnet(const std::string& directory, std::span<const TrainingPair> train, int min_frequency) {
  std::array<Exceptions, 4> exceptions;
  for (std::size_t part = 0; part < kPartsOfSpeech.size(); ++part)
    for_each_line(directory + "/" + std::string(kPartsOfSpeech[part]) + ".exc", [&](int, const std::string& line) {
      const std::vector<std::string> f = fields(line);
      for (std::size_t k = 1; k < f.size(); ++k) exceptions[part][f[0]].push_back(f[k]);
    });
  std::map<std::string, int, std::less<>> utterance_count;
  std::set<std::string, std::less<>> form_tokens;
  for (const TrainingPair& pair : train) {
    for (const std::string& w : tokenize(pair.source)) ++utterance_count[w];
    for (const std::string& t : tokenize(pair.target)) form_tokens.insert(t);
  }
  // The words a known word may stand for, commonest first (ties in byte order), so a lemma goes to its commonest.
  std::vector<std::pair<int, std::string>> known;
  for (const auto& [word, n] : utterance_count)
    if (n >= std::max(1, min_frequency) && word.size() >= kShortestMappedWord && lower_case_word(word) &&
        !form_tokens.contains(word))
      known.emplace_back(-n, word);
  std::sort(known.begin(), known.end());

  // Which of the known words' possible lemmas WordNet has (one pass over each index).
  std::array<std::set<std::string, std::less<>>, 4> possible, lemmas_in_index;
  for (const auto& [minus_count, word] : known)
    for (std::size_t part = 0; part < kPartsOfSpeech.size(); ++part) {
      if (const auto e = exceptions[part].find(word); e != exceptions[part].end())
        possible[part].insert(e->second.begin(), e->second.end());
      for (std::string& lemma : candidate_lemmas(word, part)) possible[part].insert(std::move(lemma));
    }
  for (std::size_t part = 0; part < kPartsOfSpeech.size(); ++part)
    for_each_index_entry(directory, part, [&](const std::string& lemma, const Offsets&) {
      if (possible[part].contains(lemma)) lemmas_in_index[part].insert(lemma);
    });

  // A lemma the training utterances hold is read as itself ("names" as "name", not as a commoner "named").
  std::map<std::string, std::string, std::less<>> by_lemma;
  std::vector<std::vector<std::string>> lemmas_of_known;
  for (const auto& [minus_count, word] : known) {
    lemmas_of_known.push_back(lemmas_of(word, exceptions, lemmas_in_index));
    const std::vector<std::string>& lemmas = lemmas_of_known.back();
    if (std::find(lemmas.begin(), lemmas.end(), word) != lemmas.end()) by_lemma.emplace(word, word);
  }
  for (std::size_t k = 0; k < known.size(); ++k)
    for (const std::string& lemma : lemmas_of_known[k]) by_lemma.emplace(lemma, known[k].second);

  WordMap map;
  map.inflections = by_lemma;
  for (std::size_t part = 0; part < kPartsOfSpeech.size(); ++part)
    for (const auto& [inflected, lemmas] : exceptions[part])
      for (const std::string& lemma : lemmas)
        if (const auto k = by_lemma.find(lemma); k != by_lemma.end() && !utterance_count.contains(inflected))
          map.inflections.emplace(inflected, k->second);
  // A second pass over each index: every other lemma with a sense among its first that a known lemma shares.
  for (std::size_t part = 0; part < kPartsOfSpeech.size(); ++part) {
    const Synsets synsets =
        read_synsets(directory, part, [&](const std::string& member) { return by_lemma.contains(member); });
    for_each_index_entry(directory, part, [&](const std::string& lemma, const Offsets& offsets) {
      if (!lower_case_word(lemma) || by_lemma.contains(lemma) || map.synonyms.contains(lemma)) return;
      for (std::size_t s = 0; s < std::min(offsets.size(), kSensesPerPartOfSpeech); ++s)
        if (const auto members = synsets.find(offsets[s]); members != synsets.end())
          for (const std::string& member : members->second)
            if (const auto k = by_lemma.find(member); member != lemma && k != by_lemma.end()) {
              map.synonyms.emplace(lemma, k->second);
              return;
            }
    });
  }
  return map;
}

std::optional<std::string> WordMap::known_word_for(std::string_view word) const {
  if (word.size() < kShortestMappedWord || !lower_case_word(word)) return std::nullopt;
  std::vector<std::string> candidates;
  for (std::size_t part = 0; part < kPartsOfSpeech.size(); ++part)
    for (std::string& lemma : candidate_lemmas(word, part))
      if (std::find(candidates.begin(), candidates.end(), lemma) == candidates.end())
        candidates.push_back(std::move(lemma));
  for (const std::map<std::string, std::string, std::less<>>* m : {&inflections, &synonyms})
    for (const std::string& c : candidates)
      if (const auto k = m->find(c); k != m->end() && !degrees_differ(word, k->second)) return k->second;
  return std::nullopt;
}

std::string WordMap::map_unknown(std::string_view utterance,
                                 const std::function<bool(std::string_view)>& is_unknown) const {
  std::string out;
  bool mapped = false;
  for (const std::string& w : tokenize(utterance)) {
    const std::optional<std::string> known = is_unknown(w) ? known_word_for(w) : std::nullopt;
    out += (out.empty() ? "" : " ") + (known ? *known : w);
    mapped = mapped || known;
  }
  return mapped ? out : std::string(utterance);  // an utterance left alone is left byte for byte
}

std::string WordMap::to_metadata() const {
  std::string out;
  write_entries(out, kInflectionKey, inflections);
  write_entries(out, kSynonymKey, synonyms);
  return out;
}

std::optional<WordMap> WordMap::from_metadata(std::string_view metadata) {
  std::optional<std::map<std::string, std::string, std::less<>>> inflections = read_entries(metadata, kInflectionKey);
  std::optional<std::map<std::string, std::string, std::less<>>> synonyms = read_entries(metadata, kSynonymKey);
  if (!inflections || !synonyms) return std::nullopt;
  WordMap map;
  map.inflections = std::move(*inflections);
  map.synonyms = std::move(*synonyms);
  return map;
}

}  // namespace nlbtc::nn
