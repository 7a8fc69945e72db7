// Composition of new utterance/LF pairs from seed clauses and phrase templates.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <unordered_set>
#include <vector>

#include "nlbtc/gen.hpp"
#include "sexpr.hpp"

namespace nlbtc::gen {
namespace {

using detail::join_words;
using detail::Sexpr;
using detail::split_words;

// std::mt19937_64 is specified bit for bit by the standard; the standard
// distributions are not, so the mapping to ranges is our own.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, n), by rejecting the top partial block of 2^64 values.
  std::size_t below(std::size_t n) {
    const std::uint64_t range = n;
    const std::uint64_t partial = (std::numeric_limits<std::uint64_t>::max() % range + 1) % range;
    for (;;) {
      const std::uint64_t x = engine_();
      if (partial == 0 || x < std::uint64_t{0} - partial) return static_cast<std::size_t>(x % range);
    }
  }
  bool percent(int p) { return static_cast<int>(below(100)) < p; }
  template <typename T>
  const T& pick(const std::vector<T>& items) {
    return items[below(items.size())];
  }

 private:
  std::mt19937_64 engine_;
};

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

void append(std::vector<std::string>& to, const std::vector<std::string>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Share of each construct among the chosen constructs: routine calls alone
// carry little to learn, so they come less often.
constexpr std::array<std::pair<ConstructKind, int>, 4> kKindWeights{{
    {ConstructKind::Fallback, 3}, {ConstructKind::Repeat, 3}, {ConstructKind::Retry, 3}, {ConstructKind::Run, 1}}};
constexpr int kRoutineUnitPercent = 15;  // a step slot filled by a routine call instead of a clause
constexpr int kSecondConstructPercent = 25;
// Training pairs that are plain sequences of 2..4 recombined seed steps: the
// seed's sequences come in few fixed templates and lengths (most have 4-7
// steps), and a model that has only seen those keeps adding steps to a short
// typed command. Held-out pairs always hold a construct. Single steps are left
// out: they are the ones that could equal a seed test utterance.
constexpr int kPlainSequencePercent = 20;
constexpr int kByActionPercent = 50;  // clause drawn by action first, then within it
constexpr int kReuseRoutinePercent = 25;
constexpr int kMaxRoutines = 4;  // the model's vocabulary has r0..r3
constexpr int kMaxSteps = 6;  // leaf steps per utterance; the seed has at most 7
constexpr int kConstructAttempts = 64;
constexpr int kMinCount = 2;
constexpr int kMaxCount = 9;

bool names_an_action(std::string_view key);

// One utterance being written left to right; placeholders and routines are
// numbered as they appear, which is also their order in the LF.
struct Draft {
  std::vector<std::string> words;
  int next_placeholder = 0;
  int routines = 0;
  int steps = 0;  // leaf steps (actions and routine calls) so far
};

class Composer {
 public:
  Composer(const TemplateSet& templates, std::span<const SeedClause> clauses, Split split,
           const GenOptions& options, std::uint64_t seed)
      : templates_(templates), clauses_(clauses), split_(split), options_(options), random_(seed) {
    for (const PhraseTemplate& phrase : templates.phrases) {
      if (phrase.split == split) by_kind_[static_cast<int>(phrase.kind)].push_back(&phrase);
    }
    std::map<std::string, std::vector<const SeedClause*>> by_action;
    for (const SeedClause& clause : clauses) by_action[clause.action].push_back(&clause);
    for (auto& [action, list] : by_action) clauses_by_action_.push_back(std::move(list));
  }

  bool usable() const {
    return !clauses_.empty() && std::any_of(by_kind_.begin(), by_kind_.end(), [](const auto& v) { return !v.empty(); });
  }

  std::optional<Pair> compose() {
    const bool plain_sequence = split_ == Split::Train && random_.percent(kPlainSequencePercent);
    int constructs = random_.percent(kSecondConstructPercent) ? 2 : 1;
    const int roll = static_cast<int>(random_.below(100));
    int plain_steps = roll < 35 ? 0 : (roll < 75 ? 1 : 2);
    if (plain_sequence) {
      constructs = 0;
      plain_steps = 2 + static_cast<int>(random_.below(3));
    }
    std::vector<const PhraseTemplate*> items;
    const PhraseTemplate* last = nullptr;
    for (int i = 0; i < constructs; ++i) {
      const PhraseTemplate* phrase = pick_phrase();
      if (phrase->ends_utterance) {
        if (last != nullptr) return std::nullopt;
        last = phrase;
      } else {
        items.push_back(phrase);
      }
    }
    for (int i = 0; i < plain_steps; ++i) items.push_back(nullptr);  // nullptr: an ordinary seed step
    for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[random_.below(i)]);
    if (last != nullptr) items.push_back(last);

    Draft draft;
    std::vector<std::string> lf{"(", "seq"};
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (i > 0) append(draft.words, random_.pick(templates_.joins));
      if (items[i] == nullptr) {
        append(lf, fill_clause(draft));
        continue;
      }
      std::optional<std::vector<std::string>> construct = fill_construct_in_split(draft, *items[i]);
      if (!construct) return std::nullopt;
      append(lf, *construct);
    }
    if (draft.steps > kMaxSteps) return std::nullopt;
    lf.emplace_back(")");
    return Pair{join_words(draft.words), join_words(lf)};
  }

 private:
  const PhraseTemplate* pick_phrase() {
    int total = 0;
    for (const auto& [kind, weight] : kKindWeights) {
      if (!by_kind_[static_cast<int>(kind)].empty()) total += weight;
    }
    int roll = static_cast<int>(random_.below(static_cast<std::size_t>(total)));
    for (const auto& [kind, weight] : kKindWeights) {
      const auto& phrases = by_kind_[static_cast<int>(kind)];
      if (phrases.empty()) continue;
      if (roll < weight) return random_.pick(phrases);
      roll -= weight;
    }
    return by_kind_[0].front();  // unreachable: total > 0 when usable()
  }

  // Redraws the steps of a construct until its action combination belongs to
  // this split; rejecting whole utterances instead would favour constructs
  // whose combinations are exempt (routine calls only).
  std::optional<std::vector<std::string>> fill_construct_in_split(Draft& draft, const PhraseTemplate& phrase) {
    const bool heldout = split_ == Split::Heldout;
    for (int attempt = 0; attempt < kConstructAttempts; ++attempt) {
      const Draft saved = draft;
      std::vector<std::string> lf = fill_construct(draft, phrase);
      bool fits = true;
      for (const std::string& key : combination_keys(join_words(lf))) {
        if (names_an_action(key)) {
          if (is_heldout_combination(key, options_) != heldout) fits = false;
        } else {
          // Exempt keys pass as often as action keys do, or redrawing would
          // turn most held-out constructs into routine calls.
          const int share = options_.heldout_combination_percent;
          if (!random_.percent(heldout ? share : 100 - share)) fits = false;
        }
      }
      if (fits) return lf;
      draft = saved;
    }
    return std::nullopt;
  }

  std::vector<std::string> fill_clause(Draft& draft) {
    ++draft.steps;
    // Half the time by action first: move has six axes' worth of clauses and
    // would otherwise crowd out the rarer actions' combinations.
    const SeedClause& clause =
        random_.percent(kByActionPercent)
            ? *random_.pick(clauses_by_action_[random_.below(clauses_by_action_.size())])
            : clauses_[random_.below(clauses_.size())];
    const int base = draft.next_placeholder;
    const auto renumber = [base](const std::string& token, char prefix) -> std::string {
      const int k = detail::placeholder_index(token, prefix);
      return k < 0 ? token : std::string(1, prefix).append(std::to_string(base + k));
    };
    for (const std::string& word : clause.words) draft.words.push_back(renumber(word, 's'));
    std::vector<std::string> lf;
    for (const std::string& token : clause.step_lf) lf.push_back(renumber(renumber(token, 's'), '$'));
    draft.next_placeholder += clause.placeholder_count;
    return lf;
  }

  std::string fill_routine(Draft& draft) {
    int index = draft.routines;
    if (draft.routines >= kMaxRoutines || (draft.routines > 0 && random_.percent(kReuseRoutinePercent))) {
      index = static_cast<int>(random_.below(static_cast<std::size_t>(draft.routines)));
    } else {
      ++draft.routines;
    }
    ++draft.steps;
    const std::string name = std::string("r").append(std::to_string(index));
    draft.words.push_back(name);
    return name;
  }

  // A step slot: usually a seed clause, sometimes a routine call ("do r0").
  std::vector<std::string> fill_step(Draft& draft) {
    const auto& runs = by_kind_[static_cast<int>(ConstructKind::Run)];
    if (!runs.empty() && random_.percent(kRoutineUnitPercent)) return fill_construct(draft, *random_.pick(runs));
    return fill_clause(draft);
  }

  std::vector<std::string> fill_construct(Draft& draft, const PhraseTemplate& phrase) {
    std::array<std::vector<std::string>, 3> steps;
    std::vector<std::string> body;
    std::string count;
    for (const TemplatePiece& piece : phrase.pieces) {
      switch (piece.kind) {
        case TemplatePiece::Kind::Word:
          draft.words.push_back(piece.word);
          break;
        case TemplatePiece::Kind::Step:
          steps[static_cast<std::size_t>(piece.step)] = fill_step(draft);
          break;
        case TemplatePiece::Kind::Steps: {
          const int n = 2 + static_cast<int>(random_.below(2));
          body = {"(", "seq"};
          for (int i = 0; i < n; ++i) {
            if (i > 0) append(draft.words, random_.pick(templates_.joins));
            append(body, fill_step(draft));
          }
          body.emplace_back(")");
          break;
        }
        case TemplatePiece::Kind::Count:
          count = std::to_string(kMinCount + static_cast<int>(random_.below(kMaxCount - kMinCount + 1)));
          draft.words.push_back(count);
          break;
        case TemplatePiece::Kind::Routine:
          body = {"(", "run", fill_routine(draft), ")"};
          break;
      }
    }
    std::vector<std::string> lf;
    switch (phrase.kind) {
      case ConstructKind::Fallback:
        lf = {"(", "fallback"};
        for (const auto& step : steps) append(lf, step);
        lf.emplace_back(")");
        break;
      case ConstructKind::Repeat:
      case ConstructKind::Retry:
        if (body.empty()) body = steps[0];
        lf = {"(", phrase.kind == ConstructKind::Repeat ? "repeat" : "retry", count};
        append(lf, body);
        lf.emplace_back(")");
        break;
      case ConstructKind::Run:
        lf = body;
        break;
    }
    return lf;
  }

  const TemplateSet& templates_;
  std::span<const SeedClause> clauses_;
  Split split_;
  GenOptions options_;
  Random random_;
  std::array<std::vector<const PhraseTemplate*>, 4> by_kind_;
  std::vector<std::vector<const SeedClause*>> clauses_by_action_;  // in action-name order
};

// Whether a combination key names an action, not only structure and routine calls.
bool names_an_action(std::string_view key) {
  static constexpr std::string_view kStructural[] = {"fallback", "repeat", "retry", "seq", "run"};
  std::size_t i = 0;
  while (i < key.size()) {
    const std::size_t end = std::min(key.find_first_of("(),", i), key.size());
    const std::string_view word = key.substr(i, end - i);
    if (!word.empty() && std::find(std::begin(kStructural), std::end(kStructural), word) == std::end(kStructural)) {
      return true;
    }
    i = end + 1;
  }
  return false;
}

std::string key_of(const Sexpr& node, std::vector<std::string>& keys) {
  if (!node.is_list || node.items.empty() || node.items[0].is_list) return node.is_list ? "?" : node.atom;
  const std::string& head = node.items[0].atom;
  if (head == "run") return "run";
  const bool decorator = head == "repeat" || head == "retry";
  if (head == "fallback" || head == "seq" || decorator) {
    std::string key = head;
    key += '(';
    for (std::size_t i = decorator ? 2 : 1; i < node.items.size(); ++i) {
      if (key.back() != '(') key += ',';
      key += key_of(node.items[i], keys);
    }
    key += ')';
    if (head != "seq") keys.push_back(key);
    return key;
  }
  return head;  // an action: its name is the combination's unit
}

}  // namespace

std::vector<std::string> combination_keys(std::string_view logical_form) {
  std::vector<std::string> keys;
  if (const std::optional<Sexpr> root = detail::parse_sexpr(logical_form)) key_of(*root, keys);
  return keys;
}

bool is_heldout_combination(std::string_view key, const GenOptions& options) {
  if (!names_an_action(key)) return false;
  const auto listed = [&](const std::vector<std::string>& keys) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  if (listed(options.heldout_combinations)) return true;
  if (listed(options.train_combinations)) return false;
  return splitmix64(fnv1a64(key) ^ options.seed) % 100 < static_cast<std::uint64_t>(options.heldout_combination_percent);
}

Generated generate(const TemplateSet& templates, std::span<const SeedClause> clauses,
                   std::span<const std::string> seed_utterances, const GenOptions& given_options) {
  GenOptions options = given_options;
  options.train_combinations.insert(options.train_combinations.end(), templates.train_combinations.begin(),
                                    templates.train_combinations.end());
  options.heldout_combinations.insert(options.heldout_combinations.end(), templates.heldout_combinations.begin(),
                                      templates.heldout_combinations.end());
  // Seed clauses and the template file's own clauses are drawn alike.
  std::vector<SeedClause> all_clauses(clauses.begin(), clauses.end());
  all_clauses.insert(all_clauses.end(), templates.clauses.begin(), templates.clauses.end());
  Generated result;
  std::unordered_set<std::string> taken(seed_utterances.begin(), seed_utterances.end());
  std::unordered_set<std::string> seed_vocabulary;
  for (const std::string& utterance : seed_utterances) {
    for (std::string& word : split_words(utterance)) seed_vocabulary.insert(std::move(word));
  }
  // Our own token of the utterance that no seed utterance has (a digit, r0,
  // "otherwise"...): then it cannot equal any anonymised seed utterance, train or test.
  const auto has_new_token = [&](const std::string& utterance) {
    const std::vector<std::string> words = split_words(utterance);
    return std::any_of(words.begin(), words.end(), [&](const std::string& w) { return !seed_vocabulary.count(w); });
  };

  for (const Split split : {Split::Train, Split::Heldout}) {
    const bool heldout = split == Split::Heldout;
    std::vector<Pair>& out = heldout ? result.heldout : result.train;
    const std::size_t wanted = heldout ? options.heldout_count : options.train_count;
    // Separate streams: the held-out file does not change with --count.
    Composer composer(templates, all_clauses, split, options, splitmix64(options.seed * 2 + (heldout ? 1 : 0)));
    if (!composer.usable()) continue;
    const std::size_t max_attempts = 1000 * wanted + 10000;
    for (std::size_t attempt = 0; attempt < max_attempts && out.size() < wanted; ++attempt) {
      ++result.attempts;
      std::optional<Pair> pair = composer.compose();
      if (!pair) continue;
      if (options.normalize_utterance) pair->utterance = options.normalize_utterance(pair->utterance);
      bool right_split = true;
      for (const std::string& key : combination_keys(pair->logical_form)) {
        // Keys of routine calls only (no action) belong to both splits.
        if (names_an_action(key) && is_heldout_combination(key, options) != heldout) right_split = false;
      }
      // A plain sequence may use only seed words; it still never repeats a seed
      // train utterance (`taken`), and tests/gen checks it repeats no test one.
      const bool plain = combination_keys(pair->logical_form).empty();
      if (!right_split || (!plain && !has_new_token(pair->utterance))) continue;
      if (!taken.insert(pair->utterance).second) continue;
      out.push_back(std::move(*pair));
    }
  }
  return result;
}

std::string to_tsv(std::span<const Pair> pairs) {
  std::string out;
  for (const Pair& pair : pairs) {
    out += pair.utterance;
    out += '\t';
    out += pair.logical_form;
    out += '\n';
  }
  return out;
}

}  // namespace nlbtc::gen
