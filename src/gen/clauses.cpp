// Seed pairs -> clauses aligned with their steps.
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "nlbtc/gen.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "sexpr.hpp"

namespace nlbtc::gen {
namespace {

using detail::placeholder_index;
using detail::join_words;
using detail::Sexpr;
using detail::split_words;

struct Step {
  std::string action;
  std::vector<int> placeholders;  // in LF order
  const Sexpr* node = nullptr;
};

bool is_identifier(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; });
}

// "( name lambda ( $k ( sk ) ) )" with the same k; returns k or -1.
int read_param(const Sexpr& param) {
  if (!param.is_list || param.items.size() != 3) return -1;
  if (param.items[0].is_list || !is_identifier(param.items[0].atom) || !param.items[1].is_atom("lambda")) return -1;
  const Sexpr& binding = param.items[2];
  if (!binding.is_list || binding.items.size() != 2 || binding.items[0].is_list) return -1;
  const Sexpr& value = binding.items[1];
  if (!value.is_list || value.items.size() != 1 || value.items[0].is_list) return -1;
  const int k = placeholder_index(binding.items[0].atom, '$');
  if (k < 0 || placeholder_index(value.items[0].atom, 's') != k) return -1;
  return k;
}

// Seed LFs are flat sequences of actions; anything else is left unused.
bool read_steps(const Sexpr& root, std::vector<Step>& steps) {
  if (!root.is_list || root.items.size() < 2 || !root.items[0].is_atom("seq")) return false;
  for (std::size_t i = 1; i < root.items.size(); ++i) {
    const Sexpr& node = root.items[i];
    if (!node.is_list || node.items.empty() || node.items[0].is_list || !is_identifier(node.items[0].atom)) return false;
    if (lf::keyword(node.items[0].atom)) return false;  // a construct, not an action
    Step step{node.items[0].atom, {}, &node};
    for (std::size_t p = 1; p < node.items.size(); ++p) {
      const int k = read_param(node.items[p]);
      if (k < 0) return false;
      step.placeholders.push_back(k);
    }
    steps.push_back(std::move(step));
  }
  return true;
}

bool matches_at(const std::vector<std::string>& words, std::size_t at, const std::vector<std::string>& phrase) {
  if (at + phrase.size() > words.size()) return false;
  return std::equal(phrase.begin(), phrase.end(), words.begin() + static_cast<std::ptrdiff_t>(at));
}

// Splits at every separator (longest first), so "and then" is one split.
std::vector<std::vector<std::string>> split_clauses(const std::vector<std::string>& words,
                                                    const std::vector<std::vector<std::string>>& separators) {
  std::vector<std::vector<std::string>> clauses(1);
  std::size_t i = 0;
  while (i < words.size()) {
    std::size_t matched = 0;
    for (const auto& separator : separators) {
      if (separator.size() > matched && matches_at(words, i, separator)) matched = separator.size();
    }
    if (matched > 0) {
      if (!clauses.back().empty()) clauses.emplace_back();
      i += matched;
    } else {
      clauses.back().push_back(words[i++]);
    }
  }
  if (clauses.back().empty()) clauses.pop_back();
  return clauses;
}

void flatten(const Sexpr& node, std::vector<std::string>& out) {
  if (!node.is_list) {
    out.push_back(node.atom);
    return;
  }
  out.emplace_back("(");
  for (const Sexpr& item : node.items) flatten(item, out);
  out.emplace_back(")");
}

bool is_clause_word(const std::string& word) {
  return std::all_of(word.begin(), word.end(), [](char c) { return c >= 'a' && c <= 'z'; }) ||
         placeholder_index(word, 's') >= 0;
}

}  // namespace

std::vector<SeedClause> extract_clauses(const Corpus& seed, const TemplateSet& templates, AlignmentReport& report) {
  report = {};
  std::vector<SeedClause> candidates;
  const std::set<std::string> verbs(templates.verbs.begin(), templates.verbs.end());
  for (const Example& example : seed.examples) {
    ++report.examples;
    const std::optional<Sexpr> root = detail::parse_sexpr(example.logical_form);
    std::vector<Step> steps;
    if (!root || !read_steps(*root, steps)) {
      ++report.lf_unusable;
      continue;
    }
    const std::vector<std::vector<std::string>> clauses = split_clauses(split_words(example.utterance),
                                                                        templates.separators);
    if (clauses.size() != steps.size()) {
      ++report.clause_count_mismatch;
      continue;
    }
    bool placeholders_match = true;
    for (std::size_t i = 0; i < steps.size() && placeholders_match; ++i) {
      std::vector<int> in_clause;
      for (const std::string& word : clauses[i]) {
        const int k = placeholder_index(word, 's');
        if (k >= 0) in_clause.push_back(k);
      }
      std::set<int> distinct(in_clause.begin(), in_clause.end());
      placeholders_match = in_clause == steps[i].placeholders && distinct.size() == in_clause.size();
    }
    if (!placeholders_match) {
      ++report.placeholder_mismatch;
      continue;
    }
    ++report.aligned_examples;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::vector<std::string>& words = clauses[i];
      if (!verbs.count(words.front()) || !std::all_of(words.begin(), words.end(), is_clause_word)) {
        ++report.clauses_not_bare;
        continue;
      }
      // Local numbering: the clause's k-th placeholder becomes s<k>.
      std::map<int, int> local;
      for (int k : steps[i].placeholders) local.emplace(k, static_cast<int>(local.size()));
      SeedClause clause;
      clause.action = steps[i].action;
      clause.seed_line = example.line;
      clause.placeholder_count = static_cast<int>(local.size());
      for (const std::string& word : words) {
        const int k = placeholder_index(word, 's');
        clause.words.push_back(k >= 0 ? lf::placeholder_token(local.at(k)) : word);
      }
      std::vector<std::string> lf;
      flatten(*steps[i].node, lf);
      for (std::string& token : lf) {
        if (const int k = placeholder_index(token, '$'); k >= 0) token = lf::lambda_var_token(local.at(k));
        if (const int k = placeholder_index(token, 's'); k >= 0) token = lf::placeholder_token(local.at(k));
      }
      clause.step_lf = std::move(lf);
      candidates.push_back(std::move(clause));
    }
  }

  // The same clause text labelled two ways is label noise the audit missed;
  // neither reading is trusted.
  std::map<std::string, std::set<std::string>> readings;
  for (const SeedClause& clause : candidates) readings[join_words(clause.words)].insert(join_words(clause.step_lf));
  std::vector<SeedClause> usable;
  std::set<std::string> kept;
  std::set<std::string> conflicting;
  for (SeedClause& clause : candidates) {
    const std::string text = join_words(clause.words);
    if (readings[text].size() > 1) {
      conflicting.insert(text);
      continue;
    }
    if (kept.insert(text).second) usable.push_back(std::move(clause));
  }
  report.conflicting_clauses = static_cast<int>(conflicting.size());
  report.clauses = static_cast<int>(usable.size());
  return usable;
}

}  // namespace nlbtc::gen
