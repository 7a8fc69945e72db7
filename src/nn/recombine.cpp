// Data recombination (Jia & Liang 2016, "AbsWholePhrases"): new training pairs
// made by putting a whole phrase of one example where another example names an
// entity of the same type. The types are learned from the corpus, not listed.
#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/nn.hpp"
#include "form_tokens.hpp"
#include "random.hpp"

namespace nlbtc::nn {
namespace {

constexpr std::string_view kLambdaHead = "lambda";  // (not kLambda: unity builds join this file with output_grammar.cpp)

// An s-expression: an atom, or "( head args... )" as kids (head first).
struct Node {
  std::string atom;
  std::vector<Node> kids;
  bool list = false;
  const std::string& head() const { return kids.front().atom; }
};

bool parse(const std::vector<std::string>& tokens, std::size_t& at, Node& out) {
  if (at >= tokens.size() || tokens[at] == ")") return false;
  if (tokens[at] != "(") {
    out.atom = tokens[at++];
    return true;
  }
  ++at;
  out.list = true;
  while (at < tokens.size() && tokens[at] != ")") {
    out.kids.emplace_back();
    if (!parse(tokens, at, out.kids.back())) return false;
  }
  if (at >= tokens.size() || out.kids.empty() || out.kids.front().list) return false;
  ++at;
  return true;
}

std::optional<Node> parse_form(const std::string& form) {
  const std::vector<std::string> tokens = tokenize(form);
  std::size_t at = 0;
  Node node;
  if (!parse(tokens, at, node) || at != tokens.size()) return std::nullopt;
  return node;
}

void flatten(const Node& n, std::vector<std::string>& out) {
  if (!n.list) {
    out.push_back(n.atom);
    return;
  }
  out.push_back("(");
  for (const Node& kid : n.kids) flatten(kid, out);
  out.push_back(")");
}

using detail::entity_type;
using detail::joined;

bool is_lambda(const Node& n) { return n.list && n.kids.size() >= 3 && n.head() == kLambdaHead; }

// What kind of thing an application denotes, as far as its form tells: its head, and when its first
// argument is a lambda term (argmax:<>, the:<>), the one-argument predicates its body puts on that
// variable ("( argmax:<> ( lambda $0 ( and:<> ( state:<> $0 ) ... ) ) ... )" -> argmax:<> state:<>).
std::string signature(const Node& n) {
  std::string out = n.head();
  if (n.kids.size() < 2 || !is_lambda(n.kids[1])) return out;
  const Node& lambda = n.kids[1];
  const std::string& variable = lambda.kids[1].atom;
  const Node& body = lambda.kids.back();
  const auto on_variable = [&](const Node& c) {
    return c.list && c.kids.size() == 2 && !c.kids[1].list && c.kids[1].atom == variable;
  };
  std::set<std::string> predicates;
  if (on_variable(body)) predicates.insert(body.head());
  else if (body.list)
    for (std::size_t i = 1; i < body.kids.size(); ++i)
      if (on_variable(body.kids[i])) predicates.insert(body.kids[i].head());
  for (const std::string& p : predicates) out += " " + p;
  return out;
}

using Slot = std::pair<std::string, std::size_t>;  // head, argument position
using SlotCounts = std::map<Slot, int>;

// Every argument slot of every application: which entity types and which phrase signatures fill it.
void count_slots(const Node& n, const std::set<std::string>& source, std::map<std::string, SlotCounts>& by_type,
                 std::map<std::string, SlotCounts>& by_signature) {
  if (!n.list) return;
  if (n.head() != kLambdaHead) {
    for (std::size_t i = 1; i < n.kids.size(); ++i) {
      const Node& argument = n.kids[i];
      if (!argument.list) {
        if (const auto type = entity_type(argument.atom); type && source.count(argument.atom))
          ++by_type[*type][{n.head(), i}];
      } else if (!is_lambda(argument)) {
        ++by_signature[signature(argument)][{n.head(), i}];
      }
    }
  }
  for (const Node& kid : n.kids) count_slots(kid, source, by_type, by_signature);
}

// English question openers taken off a donor's utterance to leave its noun phrase: "what is the largest
// state" -> "the largest state". Longest first.
constexpr std::string_view kOpeners[] = {"could you tell me what is", "can you tell me what is", "tell me what is",
                                         "can you tell me", "could you tell me", "whats the", "state the",
                                         "what is", "what are", "which is", "which are", "what 's", "what was",
                                         "give me", "show me", "tell me", "name"};

std::optional<std::vector<std::string>> noun_phrase(const std::vector<std::string>& utterance,
                                                    const std::set<std::string>& nouns) {
  std::vector<std::string> words = utterance;
  if (!words.empty() && words.back() == "?") words.pop_back();
  for (std::string_view opener : kOpeners) {
    const std::vector<std::string> opening = tokenize(opener);
    if (words.size() <= opening.size() || !std::equal(opening.begin(), opening.end(), words.begin())) continue;
    std::vector<std::string> rest(words.begin() + static_cast<std::ptrdiff_t>(opening.size()), words.end());
    static const std::set<std::string_view> kBeforeANounPhrase = {"whats the", "state the"};
    // After these a noun phrase may start without its article: "what is largest city" -> "the largest city".
    static const std::set<std::string_view> kArticleOptional = {"name",    "give me", "show me", "tell me",
                                                                "what is", "which is", "what 's", "what was"};
    if (!kBeforeANounPhrase.count(opener) && rest.front() == "the") return rest;
    if (!kBeforeANounPhrase.count(opener) && !kArticleOptional.count(opener)) return std::nullopt;
    rest.insert(rest.begin(), "the");
    return rest;
  }
  // "what state has the most rivers" -> "the state that has the most rivers"
  if (words.size() >= 3 && (words[0] == "what" || words[0] == "which") && nouns.count(words[1])) {
    std::vector<std::string> rest = {"the", words[1]};
    static const std::set<std::string> kJoins = {"that", "which", "with", "in", "of", "whose"};
    if (!kJoins.count(words[2])) rest.push_back("that");
    rest.insert(rest.end(), words.begin() + 2, words.end());
    return rest;
  }
  return std::nullopt;
}

// Lambdas numbered $0, $1, ... in the order they appear, each variable renamed within its scope.
void renumber_lambdas(Node& n, std::map<std::string, std::string> scope, int& next) {
  if (!n.list) {
    if (auto it = scope.find(n.atom); it != scope.end()) n.atom = it->second;
    return;
  }
  if (is_lambda(n)) {
    const std::string fresh = "$" + std::to_string(next++);
    scope[n.kids[1].atom] = fresh;
    n.kids[1].atom = fresh;
    for (std::size_t i = 2; i < n.kids.size(); ++i) renumber_lambdas(n.kids[i], scope, next);
    return;
  }
  for (Node& kid : n.kids) renumber_lambdas(kid, scope, next);
}

void rename_atoms(Node& n, const std::map<std::string, std::string>& names) {
  if (!n.list) {
    if (auto it = names.find(n.atom); it != names.end()) n.atom = it->second;
    return;
  }
  for (Node& kid : n.kids) rename_atoms(kid, names);
}

void replace_atom(Node& n, const std::string& atom, const Node& with) {
  if (!n.list) {
    if (n.atom == atom) n = with;
    return;
  }
  for (Node& kid : n.kids) replace_atom(kid, atom, with);
}

struct Example {
  std::vector<std::string> utterance;
  Node form;
};

}  // namespace

std::vector<TrainingPair> recombine(std::span<const TrainingPair> pairs, std::size_t count, std::uint64_t seed) {
  std::vector<Example> examples;
  for (const TrainingPair& pair : pairs) {
    std::optional<Node> form = parse_form(pair.target);
    if (!form) return {};  // not a corpus of s-expressions
    examples.push_back({tokenize(pair.source), std::move(*form)});
  }
  std::map<std::string, SlotCounts> by_type, by_signature;
  std::set<std::string> free_constants;  // written without the utterance holding them: never renumbered
  std::size_t longest = 0;
  for (const Example& e : examples) {
    const std::set<std::string> source(e.utterance.begin(), e.utterance.end());
    count_slots(e.form, source, by_type, by_signature);
    std::vector<std::string> tokens;
    flatten(e.form, tokens);
    longest = std::max(longest, tokens.size());
    for (const std::string& t : tokens)
      if (entity_type(t) && !source.count(t)) free_constants.insert(t);
  }
  // A phrase signature has the entity type whose slots it shares most (by the smaller count per slot),
  // and only when no other type shares as many.
  std::map<std::string, std::string> type_of_signature;
  std::set<std::string> nouns;
  for (const auto& [signature, slots] : by_signature) {
    std::vector<std::pair<int, std::string>> overlap;
    for (const auto& [type, type_slots] : by_type) {
      int shared = 0;
      for (const auto& [slot, n] : slots)
        if (auto it = type_slots.find(slot); it != type_slots.end()) shared += std::min(n, it->second);
      if (shared > 0) overlap.emplace_back(shared, type);
    }
    std::sort(overlap.begin(), overlap.end(), std::greater<>());
    if (!overlap.empty() && (overlap.size() == 1 || overlap[0].first > overlap[1].first))
      type_of_signature[signature] = overlap[0].second;
  }
  // The one-argument predicates of typed phrases name their nouns: "state:<>" -> state, states; "city:<>" ->
  // city, cities. A donor may be a question that starts with one ("what state has ...").
  for (const auto& [signature, type] : type_of_signature) {
    const std::vector<std::string> parts = tokenize(signature);
    for (std::size_t i = 1; i < parts.size(); ++i) {
      const std::string noun = parts[i].substr(0, parts[i].find(':'));
      nouns.insert(noun);
      nouns.insert(noun + "s");
      if (noun.size() > 1 && noun.back() == 'y') nouns.insert(noun.substr(0, noun.size() - 1) + "ies");
    }
  }
  // Donors: examples whose whole form is a typed phrase; templates: examples naming an entity of a type.
  std::map<std::string, std::vector<std::pair<std::vector<std::string>, const Node*>>> donors;
  std::map<std::string, std::vector<std::pair<const Example*, std::string>>> templates;
  for (const Example& e : examples) {
    if (e.form.list && !is_lambda(e.form))
      if (auto type = type_of_signature.find(signature(e.form)); type != type_of_signature.end())
        if (auto phrase = noun_phrase(e.utterance, nouns))
          donors[type->second].emplace_back(std::move(*phrase), &e.form);
    std::set<std::string> named;
    for (const std::string& word : e.utterance)
      if (const auto type = entity_type(word); type && !free_constants.count(word) && named.insert(word).second)
        templates[*type].emplace_back(&e, word);
  }
  std::vector<std::string> types;
  for (const auto& [type, list] : donors)
    if (templates.count(type)) types.push_back(type);
  if (types.empty() || count == 0) return {};

  std::set<std::pair<std::string, std::string>> seen;
  for (const TrainingPair& pair : pairs) seen.insert({joined(tokenize(pair.source)), joined(tokenize(pair.target))});
  std::mt19937_64 rng(detail::mix_key(seed, 0x4EC0'4B14ull));
  std::vector<TrainingPair> out;
  for (std::size_t tries = 0; out.size() < count && tries < 100 * count; ++tries) {
    const std::string& type = types[detail::uniform_below(rng, types.size())];
    const auto& [example, entity] = templates[type][detail::uniform_below(rng, templates[type].size())];
    const auto& [phrase, donor] = donors[type][detail::uniform_below(rng, donors[type].size())];
    // The donor's own entities are marked so they cannot meet the template's, then all are renumbered.
    constexpr char kMark = '\'';
    std::map<std::string, std::string> marked;
    std::vector<std::string> phrase_words;
    for (const std::string& w : phrase) {
      if (entity_type(w) && !free_constants.count(w)) marked[w] = w + kMark;
      phrase_words.push_back(marked.count(w) ? marked[w] : w);
    }
    Node filler = *donor;
    rename_atoms(filler, marked);
    std::vector<std::string> utterance;
    for (const std::string& w : example->utterance) {
      if (w != entity) {
        utterance.push_back(w);
        continue;
      }
      if (!utterance.empty() && utterance.back() == "the" && phrase_words.front() == "the") utterance.pop_back();
      utterance.insert(utterance.end(), phrase_words.begin(), phrase_words.end());
    }
    Node form = example->form;
    replace_atom(form, entity, filler);
    int next = 0;
    renumber_lambdas(form, {}, next);
    // Entities of each type numbered 0, 1, ... in the order the utterance names them, as the corpus has them.
    std::map<std::string, std::string> renamed;
    std::map<std::string, int> per_type;
    for (const std::string& w : utterance) {
      std::string bare = w;
      if (!bare.empty() && bare.back() == kMark) bare.pop_back();
      const auto t = entity_type(bare);
      if (!t || renamed.count(w)) continue;
      renamed[w] = free_constants.count(bare) ? bare : *t + std::to_string(per_type[*t]++);
    }
    for (std::string& w : utterance)
      if (auto it = renamed.find(w); it != renamed.end()) w = it->second;
    rename_atoms(form, renamed);
    std::vector<std::string> tokens;
    flatten(form, tokens);
    if (tokens.size() > longest) continue;
    if (std::any_of(tokens.begin(), tokens.end(), [](const std::string& t) { return t.back() == kMark; })) continue;
    TrainingPair pair{joined(utterance), joined(tokens)};
    if (!seen.insert({pair.source, pair.target}).second) continue;
    out.push_back(std::move(pair));
  }
  return out;
}

}  // namespace nlbtc::nn
