// Training-data generator for fallback / repeat / retry / routine calls:
// recombines the clauses of the seed pairs with phrase templates
// (data/templates/constructs.txt) into new utterance/LF pairs, in the spirit of
// data recombination (Jia & Liang 2016). The template format is documented at
// the top of data/templates/constructs.txt.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/dataset.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::gen {

enum class ConstructKind { Fallback, Repeat, Retry, Run };
enum class Split { Train, Heldout };

struct TemplatePiece {
  enum class Kind { Word, Step /* {A} {B} {C} */, Steps /* {STEPS} */, Count /* {N} */, Routine /* {R} */ };
  Kind kind = Kind::Word;
  std::string word;  // Kind::Word only
  int step = 0;      // Kind::Step only: 0 for {A}, 1 for {B}, 2 for {C}
};

struct PhraseTemplate {
  ConstructKind kind = ConstructKind::Fallback;
  Split split = Split::Train;
  std::vector<TemplatePiece> pieces;
  std::string text;  // the pattern as written
  int line = 0;
  // A repeat/retry whose body slot is its last piece ("repeat {N} times
  // {STEPS}") would swallow any step after it, so it only ends an utterance.
  bool ends_utterance = false;
};

// One seed clause aligned with its step (or a `clause:` template line). Placeholders are numbered locally
// (s0.. in order of appearance in the clause, the same $k/sk in the step).
struct SeedClause {
  std::vector<std::string> words;
  std::vector<std::string> step_lf;  // tokens, e.g. ( say ( words lambda ( $0 ( s0 ) ) ) )
  int placeholder_count = 0;
  std::string action;  // LF action name
  int seed_line = 0;
};

struct TemplateSet {
  std::vector<PhraseTemplate> phrases;
  std::vector<std::vector<std::string>> separators;  // split seed utterances into clauses
  std::vector<std::vector<std::string>> joins;       // join steps of generated utterances
  std::vector<std::string> verbs;                    // bare verbs a usable clause starts with
  std::vector<std::string> train_combinations;       // never held out, e.g. "retry(find)"
  std::vector<std::string> heldout_combinations;     // always held out
  // `clause: WORDS => STEP`: steps written in the template file, drawn like
  // seed clauses, so a verb the seed never uses still produces pairs.
  std::vector<SeedClause> clauses;
};

// Every malformed line is reported (FILE:LINE:COL); nullopt when any error.
std::optional<TemplateSet> parse_templates(const SourceFile& source, DiagnosticList& diagnostics);

struct AlignmentReport {
  int examples = 0;
  int lf_unusable = 0;         // LF not "( seq step+ )" with "( name lambda ( $k ( sk ) ) )" params
  int clause_count_mismatch = 0;
  int placeholder_mismatch = 0;
  int aligned_examples = 0;
  int clauses_not_bare = 0;    // aligned, but the clause does not start with a listed verb
  int conflicting_clauses = 0; // same clause text labelled with different steps: all dropped
  int clauses = 0;             // distinct usable clauses returned
};

// Only examples whose clause count equals their step count and whose clauses
// carry exactly the placeholders of their steps are used.
std::vector<SeedClause> extract_clauses(const Corpus& seed, const TemplateSet& templates,
                                        AlignmentReport& report);

struct GenOptions {
  std::size_t train_count = 2000;
  std::size_t heldout_count = 300;
  std::uint64_t seed = 1;
  int heldout_combination_percent = 25;  // share of action combinations reserved for held-out
  // Listed combinations override the hash; generate() adds the templates' lists.
  std::vector<std::string> train_combinations;
  std::vector<std::string> heldout_combinations;
  // Applied to every composed utterance before the duplicate and seed checks,
  // e.g. the text stage's normalize_anonymized, so the corpus holds what the
  // model reads at run time. Empty: utterances are written as composed.
  std::function<std::string(const std::string&)> normalize_utterance;
};

struct Pair {
  std::string utterance;
  std::string logical_form;
};

struct Generated {
  std::vector<Pair> train;
  std::vector<Pair> heldout;
  std::size_t attempts = 0;
};

// Deterministic for given inputs and options, across standard libraries.
// `seed_utterances`: never reproduced; every output also contains a token
// none of them has, so it cannot equal any utterance anonymised the same way
// (pass them through the same normalize_utterance).
Generated generate(const TemplateSet& templates, std::span<const SeedClause> clauses,
                   std::span<const std::string> seed_utterances, const GenOptions& options);

// The action combination of each fallback/repeat/retry node of an LF, e.g.
// "fallback(find,gate)", "repeat(seq(say,flatten))", "retry(run)".
std::vector<std::string> combination_keys(std::string_view logical_form);
// Whether a combination belongs to the held-out split; combinations made only
// of routine calls are shared by both splits (they name no action).
bool is_heldout_combination(std::string_view key, const GenOptions& options);

std::string to_tsv(std::span<const Pair> pairs);

}  // namespace nlbtc::gen
