// Rare words as numbered slots (nn.hpp, RareWordSlots).
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "form_tokens.hpp"
#include "nlbtc/nn.hpp"

namespace nlbtc::nn {
namespace {

using detail::joined;

// "s0", "co1", "rare2": a token the corpus (or this file) has anonymized already.
bool anonymized_already(std::string_view token) { return detail::entity_type(token).has_value(); }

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
  return slot(pair, [&](std::string_view w) { return is_unknown(w); });
}

TrainingPair RareWordSlots::slot_training(const TrainingPair& pair) const {
  const std::vector<std::string> form = tokenize(pair.target);
  return slot(pair, [&](std::string_view w) {
    if (once.contains(w)) return true;
    return copied.contains(w) && std::find(form.begin(), form.end(), w) != form.end();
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
  bool repeats_one = false;
  for (const TrainingPair& pair : train) {
    const TrainingPair slotted = slots.slot_training(pair);
    for (const std::string& token : tokenize(slotted.source))
      if (!slot_index(token)) slots.known_words.insert(token);
    for (const std::string& token : tokenize(slotted.target)) repeats_one = repeats_one || slot_index(token);
  }
  if (!repeats_one) return std::nullopt;
  return slots;
}

RareWordSlots::Slotted RareWordSlots::slot(std::string_view utterance, const IsSlotted& is_slotted) {
  Slotted out;
  std::vector<std::string> tokens = tokenize(utterance);
  for (std::string& token : tokens) {
    if (!is_slotted(token)) continue;
    auto at = std::find(out.words.begin(), out.words.end(), token);
    if (at == out.words.end()) at = out.words.insert(out.words.end(), token);
    token = std::string(kPrefix) + std::to_string(at - out.words.begin());
  }
  out.text = joined(tokens);
  return out;
}

TrainingPair RareWordSlots::slot(const TrainingPair& pair, const IsSlotted& is_slotted) {
  const Slotted source = slot(pair.source, is_slotted);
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
