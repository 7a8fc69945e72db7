// Rare words as numbered slots (nn.hpp, RareWordSlots).
#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "form_tokens.hpp"
#include "nlbtc/nn.hpp"

namespace nlbtc::nn {
namespace {

using detail::joined;

// "s0", "co1", "rare2": a token the corpus (or this file) has anonymized already.
bool anonymized_already(std::string_view token) { return detail::entity_type(token).has_value(); }

// How forms join the words of one value into one token ("charging_station", "cargo-bay"), and the most words
// such a token is looked for in.
constexpr std::array<std::string_view, 2> kJoiners = {"_", "-"};
constexpr std::size_t kLongestCompound = 4;

struct Compound {
  std::size_t words = 0;   // how many utterance words it spans
  std::string_view joiner;
};

// The words [at, at + n) joined by `joiner`.
std::string joined_by(std::span<const std::string> words, std::string_view joiner) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : std::string(joiner)) + w;
  return out;
}

// The longest run of words from `at` that the form writes as one token that `counts`, if any.
std::optional<Compound> compound_at(std::span<const std::string> words, std::size_t at,
                                    const std::vector<std::string>& form,
                                    const std::function<bool(std::string_view)>& counts) {
  for (std::size_t n = std::min(kLongestCompound, words.size() - at); n >= 2; --n)
    for (const std::string_view joiner : kJoiners) {
      const std::string token = joined_by(words.subspan(at, n), joiner);
      if (counts(token) && std::find(form.begin(), form.end(), token) != form.end()) return Compound{n, joiner};
    }
  return std::nullopt;
}

// The utterance's words with every run that the form writes as one counted token replaced by that token.
std::vector<std::string> with_compounds(const std::vector<std::string>& words, const std::vector<std::string>& form,
                                        const std::function<bool(std::string_view)>& counts) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < words.size();) {
    if (const std::optional<Compound> c = compound_at(words, i, form, counts)) {
      out.push_back(joined_by(std::span(words).subspan(i, c->words), c->joiner));
      i += c->words;
    } else {
      out.push_back(words[i++]);
    }
  }
  return out;
}

}  // namespace

std::optional<std::size_t> RareWordSlots::slot_index(std::string_view token) {
  if (!token.starts_with(kPrefix) || token.size() == kPrefix.size() || token.size() > kPrefix.size() + 6)
    return std::nullopt;
  std::size_t index = 0;
  for (const char c : token.substr(kPrefix.size())) {
    if (c < '0' || c > '9') return std::nullopt;
    index = index * 10 + static_cast<std::size_t>(c - '0');
  }
  return index;
}

bool RareWordSlots::is_unknown(std::string_view word) const {
  return !known_words.contains(word) && !anonymized_already(word);
}

TrainingPair RareWordSlots::slot_unknown(const TrainingPair& pair) const {
  return slot(pair, [&](std::string_view w) { return is_unknown(w); }, compound_joiner);
}

RareWordSlots::Slotted RareWordSlots::slot_unknown(std::string_view utterance) const {
  return slot(utterance, [&](std::string_view w) { return is_unknown(w); }, compound_joiner);
}

std::string RareWordSlots::read_through(const WordMap& map, std::string_view utterance) const {
  const std::vector<std::string> words = tokenize(utterance);
  std::vector<std::string> read = words;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (!is_unknown(words[i]) || !plain_contexts.contains(i == 0 ? kStart : std::string_view(words[i - 1])))
      continue;
    if (const std::optional<std::string> known = map.known_word_for(words[i])) read[i] = *known;
  }
  return read == words ? std::string(utterance) : joined(read);
}

TrainingPair RareWordSlots::slot_training(const TrainingPair& pair) const {
  const std::vector<std::string> form = tokenize(pair.target);
  const auto in_form = [&](std::string_view w) { return std::find(form.begin(), form.end(), w) != form.end(); };
  TrainingPair merged = pair;
  if (!compounds.empty())
    merged.source = joined(with_compounds(tokenize(pair.source), form,
                                          [&](std::string_view t) { return compounds.contains(t); }));
  return slot(merged, [&](std::string_view w) {
    if (once.contains(w)) return true;
    return (copied.contains(w) || compounds.contains(w)) && in_form(w);
  });
}

std::optional<RareWordSlots> RareWordSlots::learn(std::span<const TrainingPair> train, int max_count) {
  if (max_count <= 0) return std::nullopt;
  // A word the forms use often ("words", a robot LF's slot name, in one robot utterance) is a word of the
  // output language: slotting it would rewrite every form that uses it.
  std::map<std::string, int, std::less<>> utterances_with, forms_with;
  for (const TrainingPair& pair : train) {
    const std::vector<std::string> words = tokenize(pair.source);
    for (const std::string& word : std::set<std::string>(words.begin(), words.end())) {
      if (slot_index(word)) return std::nullopt;
      ++utterances_with[word];
    }
    const std::vector<std::string> tokens = tokenize(pair.target);
    for (const std::string& token : std::set<std::string>(tokens.begin(), tokens.end())) {
      if (slot_index(token)) return std::nullopt;
      ++forms_with[token];
    }
  }
  RareWordSlots slots;
  slots.max_count = max_count;
  for (const auto& [word, count] : utterances_with) {
    if (anonymized_already(word)) continue;
    const auto in_forms = forms_with.find(word);
    const int forms = in_forms == forms_with.end() ? 0 : in_forms->second;
    if (count <= 1 && forms <= 1) slots.once.insert(word);
    else if (count <= max_count && forms > 0 && forms <= max_count) slots.copied.insert(word);
  }
  const auto rare_compound = [&](std::string_view token) {
    const auto in_forms = forms_with.find(token);
    return in_forms != forms_with.end() && in_forms->second <= max_count && !anonymized_already(token);
  };
  for (const TrainingPair& pair : train) {
    const std::vector<std::string> words = tokenize(pair.source);
    const std::vector<std::string> form = tokenize(pair.target);
    for (std::size_t i = 0; i < words.size(); ++i)
      if (const std::optional<Compound> c = compound_at(words, i, form, rare_compound))
        slots.compounds.insert(joined_by(std::span(words).subspan(i, c->words), c->joiner));
  }
  bool repeats_one = false;
  int values_side_by_side = 0;
  std::array<int, kJoiners.size()> compounds_by_joiner{};
  // How often each word is followed by a value the form copies. A plain context is one followed by a value less
  // than one time in ten: the words a clause starts after ("then", "and", the start), where a command worded
  // otherwise says its verb. "the" is followed by a value too often ("bring the coke") to read what follows it.
  std::map<std::string, std::pair<int, int>, std::less<>> followed_by_value;  // word -> (values, all)
  for (const TrainingPair& pair : train) {
    const TrainingPair slotted = slots.slot_training(pair);
    const std::vector<std::string> tokens = tokenize(slotted.source);
    const std::vector<std::string> form = tokenize(slotted.target);
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      if (!slot_index(tokens[i])) slots.known_words.insert(tokens[i]);
      else if (i + 1 < tokens.size() && slot_index(tokens[i + 1]) && tokens[i] != tokens[i + 1]) ++values_side_by_side;
      const std::string_view previous = i == 0 ? kStart : std::string_view(tokens[i - 1]);
      if (slot_index(previous)) continue;
      const auto entry = followed_by_value.try_emplace(std::string(previous)).first;
      ++entry->second.second;
      entry->second.first += slot_index(tokens[i]) && std::find(form.begin(), form.end(), tokens[i]) != form.end();
    }
    for (const std::string& token : form) repeats_one = repeats_one || slot_index(token);
    if (!slots.compounds.empty())
      for (const std::string& token : with_compounds(tokenize(pair.source), tokenize(pair.target),
                                                     [&](std::string_view t) { return slots.compounds.contains(t); }))
        if (slots.compounds.contains(token))
          for (std::size_t j = 0; j < kJoiners.size(); ++j)
            if (token.find(kJoiners[j]) != std::string::npos) ++compounds_by_joiner[j];
  }
  if (!repeats_one) return std::nullopt;
  for (const auto& [word, counts] : followed_by_value)
    if (10 * counts.first < counts.second) slots.plain_contexts.insert(word);
  int compounds_said = 0;
  std::size_t commonest = 0;
  for (std::size_t j = 0; j < kJoiners.size(); ++j) {
    compounds_said += compounds_by_joiner[j];
    if (compounds_by_joiner[j] > compounds_by_joiner[commonest]) commonest = j;
  }
  if (compounds_said > values_side_by_side) slots.compound_joiner = kJoiners[commonest];
  return slots;
}

RareWordSlots::Slotted RareWordSlots::slot(std::string_view utterance, const IsSlotted& is_slotted,
                                           std::string_view joiner) {
  Slotted out;
  const std::vector<std::string> tokens = tokenize(utterance);
  std::vector<std::string> text;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (!is_slotted(tokens[i])) {
      text.push_back(tokens[i]);
      continue;
    }
    std::string value = tokens[i];
    while (!joiner.empty() && i + 1 < tokens.size() && is_slotted(tokens[i + 1]))
      value += std::string(joiner) + tokens[++i];
    auto at = std::find(out.words.begin(), out.words.end(), value);
    if (at == out.words.end()) at = out.words.insert(out.words.end(), value);
    text.push_back(std::string(kPrefix) + std::to_string(at - out.words.begin()));
  }
  out.text = joined(text);
  return out;
}

TrainingPair RareWordSlots::slot(const TrainingPair& pair, const IsSlotted& is_slotted, std::string_view joiner) {
  const Slotted source = slot(pair.source, is_slotted, joiner);
  std::vector<std::string> target = tokenize(pair.target);
  for (std::string& token : target) {
    const auto at = std::find(source.words.begin(), source.words.end(), token);
    if (at != source.words.end()) token = std::string(kPrefix) + std::to_string(at - source.words.begin());
  }
  return {source.text, joined(target)};
}

std::string RareWordSlots::restore(std::string_view form, std::span<const std::string> words) {
  std::vector<std::string> tokens = tokenize(form);
  for (std::string& token : tokens)
    if (const std::optional<std::size_t> k = slot_index(token); k && *k < words.size()) token = words[*k];
  return joined(tokens);
}

}  // namespace nlbtc::nn
