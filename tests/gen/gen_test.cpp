#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "gen_command.hpp"
#include "nlbtc/dataset.hpp"
#include "nlbtc/gen.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/text.hpp"

namespace nlbtc::gen {
namespace {

const std::string kRoot = NLBTC_SOURCE_DIR;

std::vector<std::string> words_of(const std::string& text) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t end = std::min(text.find(' ', i), text.size());
    if (end > i) words.push_back(text.substr(i, end - i));
    i = end + 1;
  }
  return words;
}

bool is_number_token(const std::string& word, char prefix) {
  return word.size() >= 2 && word[0] == prefix &&
         word.find_first_not_of("0123456789", 1) == std::string::npos;
}

TemplateSet parse_ok(const std::string& text) {
  SourceFile file("t.txt", text);
  DiagnosticList diagnostics;
  std::optional<TemplateSet> set = parse_templates(file, diagnostics);
  EXPECT_EQ(render_all(diagnostics, file), "");
  return set.value_or(TemplateSet{});
}

constexpr const char* kSmallTemplates =
    "# comment\n"
    "separators: then | and | after that\n"
    "joins: then\n"
    "verbs: say | find | do\n"
    "fallback train: {A} otherwise {B}\n"
    "repeat train: repeat {N} times {STEPS}\n"
    "repeat train: {A} {N} times\n"
    "retry heldout: try up to {N} times to {A}\n"
    "run train: do {R}\n"
    "train-combinations: retry(find) | repeat(seq(say,fallback(gate,run)))\n";

TEST(Templates, ParsesPiecesAndLists) {
  const TemplateSet set = parse_ok(kSmallTemplates);
  ASSERT_EQ(set.phrases.size(), 5u);
  EXPECT_EQ(set.separators, (std::vector<std::vector<std::string>>{{"then"}, {"and"}, {"after", "that"}}));
  EXPECT_EQ(set.verbs, (std::vector<std::string>{"say", "find", "do"}));
  const PhraseTemplate& fallback = set.phrases[0];
  EXPECT_EQ(fallback.kind, ConstructKind::Fallback);
  EXPECT_EQ(fallback.line, 5);
  ASSERT_EQ(fallback.pieces.size(), 3u);
  EXPECT_EQ(fallback.pieces[0].kind, TemplatePiece::Kind::Step);
  EXPECT_EQ(fallback.pieces[1].word, "otherwise");
  EXPECT_EQ(fallback.pieces[2].step, 1);
  EXPECT_FALSE(fallback.ends_utterance);
  EXPECT_TRUE(set.phrases[1].ends_utterance);   // repeat {N} times {STEPS}
  EXPECT_FALSE(set.phrases[2].ends_utterance);  // {A} {N} times
  EXPECT_TRUE(set.phrases[3].ends_utterance);
  EXPECT_EQ(set.phrases[3].split, Split::Heldout);
  EXPECT_EQ(set.phrases[3].text, "try up to {N} times to {A}");
  EXPECT_EQ(set.train_combinations, (std::vector<std::string>{"retry(find)", "repeat(seq(say,fallback(gate,run)))"}));
}

TEST(Templates, ReportsEveryMalformedLineWithItsColumn) {
  SourceFile file("bad.txt",
                  "separators: then | | and\n"
                  "joins: then\n"
                  "verbs: move | Say | go home\n"
                  "fallback train {A} otherwise {B}\n"
                  "fallback trian: {A} otherwise {B}\n"
                  "loop train: {A} again\n"
                  "repeat train: {A} times\n"
                  "retry heldout: keep trying to {A} up to {N} times {B}\n"
                  "fallback train: {B} otherwise {A}\n"
                  "fallback train: {A} {B} now\n"
                  "run train: do {R} {N} times\n"
                  "fallback train: {A} otherwise {X}\n"
                  "fallback train: {A} otherwise {B\n"
                  "repeat heldout: {A} {N} times\n"
                  "repeat train: {A}  {N} times\n"
                  "train-combinations: retry(find) | seq(say)\n"
                  "heldout-combinations: retry(find)\n");
  DiagnosticList diagnostics;
  EXPECT_FALSE(parse_templates(file, diagnostics).has_value());
  EXPECT_EQ(render_all(diagnostics, file),
            "bad.txt:1:20: error: empty item in the 'separators' list\n"
            "separators: then | | and\n"
            "                   ^\n"
            "bad.txt:3:15: error: list items are lower-case words (a-z), found 'Say'\n"
            "verbs: move | Say | go home\n"
            "              ^~~\n"
            "bad.txt:3:24: error: a verb is a single word, found a second word 'home'\n"
            "verbs: move | Say | go home\n"
            "                       ^~~~\n"
            "bad.txt:4:1: error: expected 'KIND SPLIT: pattern' or 'LIST: item | item', found no ':'\n"
            "fallback train {A} otherwise {B}\n"
            "^~~~~~~~\n"
            "bad.txt:5:10: error: expected 'train' or 'heldout' after 'fallback', found 'trian'\n"
            "fallback trian: {A} otherwise {B}\n"
            "         ^~~~~\n"
            "bad.txt:6:1: error: unknown keyword 'loop'; expected fallback, repeat, retry, run, clause, separators, joins, "
            "verbs, train-combinations or heldout-combinations\n"
            "loop train: {A} again\n"
            "^~~~\n"
            "bad.txt:7:15: error: a repeat phrase needs a count {N}\n"
            "repeat train: {A} times\n"
            "              ^~~~~~~~~\n"
            "bad.txt:8:51: error: only one body slot is allowed: {A}, {STEPS} or {R}\n"
            "retry heldout: keep trying to {A} up to {N} times {B}\n"
            "                                                  ^~~\n"
            "bad.txt:9:17: error: slot '{B}' comes before {A}; step slots appear in the order {A} {B} {C}\n"
            "fallback train: {B} otherwise {A}\n"
            "                ^~~\n"
            "bad.txt:10:21: error: slots '{A}' and '{B}' need words between them\n"
            "fallback train: {A} {B} now\n"
            "                    ^~~\n"
            "bad.txt:11:19: error: a run phrase has no count; write it as 'repeat train: run {R} {N} times'\n"
            "run train: do {R} {N} times\n"
            "                  ^~~\n"
            "bad.txt:12:31: error: unknown slot '{X}'; expected {A} {B} {C} {STEPS} {N} or {R}\n"
            "fallback train: {A} otherwise {X}\n"
            "                              ^~~\n"
            "bad.txt:13:31: error: malformed slot '{B'; a slot is a whole word: {A} {B} {C} {STEPS} {N} {R}\n"
            "fallback train: {A} otherwise {B\n"
            "                              ^~\n"
            "bad.txt:15:15: error: phrase is both 'train' and 'heldout' (other at line 14); a held-out phrase must "
            "never be trained on\n"
            "repeat train: {A}  {N} times\n"
            "              ^~~~~~~~~~~~~~\n"
            "bad.txt:16:35: error: expected one combination like fallback(find,gate) or repeat(seq(say,flatten)), "
            "found 'seq(say)'\n"
            "train-combinations: retry(find) | seq(say)\n"
            "                                  ^~~~~~~~\n"
            "bad.txt:17:23: error: combination 'retry(find)' is already listed at line 16 in the other split\n"
            "heldout-combinations: retry(find)\n"
            "                      ^~~~~~~~~~~\n"
            "bad.txt:1:1: error: the file has no 'train' phrase\n"
            "separators: then | | and\n"
            "^\n");
}

// Random lines over the format's own characters: every outcome is either a
// template set or at least one error, never a crash (run under ASan too).
TEST(Templates, RandomTextNeverCrashesAndFailureMeansErrors) {
  std::mt19937_64 random(42);
  const std::string alphabet = "ab {}|:#\tANRSTEP\r\n()";
  const std::vector<std::string> words = {"fallback", "repeat", "retry", "run", "train", "heldout", "separators",
                                          "joins", "verbs", "train-combinations", "{A}", "{B}", "{N}", "{STEPS}",
                                          "{R}", "{C}", ":", "|", "\n", "then", "retry(find)", "seq(x)"};
  int accepted = 0;
  for (int round = 0; round < 3000; ++round) {
    std::string text;
    const int pieces = static_cast<int>(random() % 40);
    for (int i = 0; i < pieces; ++i) {
      if (random() % 3 == 0) {
        text += alphabet[random() % alphabet.size()];
      } else {
        text += words[random() % words.size()];
        text += ' ';
      }
    }
    SourceFile file("r.txt", text);
    DiagnosticList diagnostics;
    const std::optional<TemplateSet> set = parse_templates(file, diagnostics);
    EXPECT_EQ(set.has_value(), !diagnostics.has_errors()) << text;
    accepted += set.has_value() ? 1 : 0;
    (void)render_all(diagnostics, file);
  }
  EXPECT_LT(accepted, 3000);
}

TEST(Templates, ShippedFileParses) {
  const std::string path = kRoot + "/data/templates/constructs.txt";
  SourceFile file(path, read_file(path));
  DiagnosticList diagnostics;
  const std::optional<TemplateSet> set = parse_templates(file, diagnostics);
  EXPECT_EQ(render_all(diagnostics, file), "");
  ASSERT_TRUE(set.has_value());
  for (ConstructKind kind : {ConstructKind::Fallback, ConstructKind::Repeat, ConstructKind::Retry, ConstructKind::Run}) {
    for (Split split : {Split::Train, Split::Heldout}) {
      const bool any = std::any_of(set->phrases.begin(), set->phrases.end(),
                                   [&](const PhraseTemplate& p) { return p.kind == kind && p.split == split; });
      EXPECT_TRUE(any) << "kind " << static_cast<int>(kind) << " split " << static_cast<int>(split);
    }
  }
}

// A verb no seed clause has, written as a clause template, produces pairs.
TEST(Templates, ClauseLinesProducePairsForANewVerb) {
  const TemplateSet set = parse_ok(std::string(kSmallTemplates) +
                                   "fallback heldout: {A} failing that {B}\n"
                                   "clause: zoom s0 ahead => ( move ( forward lambda ( $0 ( s0 ) ) ) )\n"
                                   "clause: blink twice => ( gate )\n");
  ASSERT_EQ(set.clauses.size(), 2u);
  EXPECT_EQ(set.clauses[0].action, "move");
  EXPECT_EQ(set.clauses[0].placeholder_count, 1);
  EXPECT_EQ(set.clauses[0].words, (std::vector<std::string>{"zoom", "s0", "ahead"}));
  EXPECT_EQ(set.clauses[1].placeholder_count, 0);
  GenOptions options;
  options.train_count = 20;
  options.heldout_count = 4;
  const Generated generated = generate(set, {}, {}, options);
  ASSERT_EQ(generated.train.size(), 20u);
  std::size_t with_zoom = 0;
  for (const Pair& pair : generated.train) {
    const bool zoom = pair.utterance.find("zoom s") != std::string::npos;
    with_zoom += zoom ? 1 : 0;
    if (zoom) {
      EXPECT_NE(pair.logical_form.find("( move ( forward lambda"), std::string::npos) << pair.logical_form;
    }
  }
  EXPECT_GT(with_zoom, 0u);
}

TEST(Templates, MalformedClauseLinesAreLocatedErrors) {
  const std::string text = std::string(kSmallTemplates) + "fallback heldout: {A} failing that {B}\n" +
                           "clause: zoom s1 => ( move ( x lambda ( $0 ( s0 ) ) ) )\n"
                           "clause: zoom s0\n"
                           "clause: zoom s0 => ( move ( x lambda ( $0 ( s0 ) ) )\n"
                           "clause: zoom => ( move ( x lambda ( $0 ( s0 ) ) ) )\n";
  SourceFile file("bad.txt", text);
  DiagnosticList diagnostics;
  EXPECT_FALSE(parse_templates(file, diagnostics).has_value());
  EXPECT_EQ(render_all(diagnostics, file),
            "bad.txt:12:14: error: expected placeholder s0, found 's1' (number them in order)\n"
            "clause: zoom s1 => ( move ( x lambda ( $0 ( s0 ) ) ) )\n"
            "             ^~\n"
            "bad.txt:13:8: error: expected 'clause: WORDS => STEP', found no '=>'\n"
            "clause: zoom s0\n"
            "       ^\n"
            "bad.txt:14:19: error: expected one action step such as '( move ( x lambda ( $0 ( s0 ) ) ) )'\n"
            "clause: zoom s0 => ( move ( x lambda ( $0 ( s0 ) ) )\n"
            "                  ^~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~\n"
            "bad.txt:15:16: error: the step uses 1 placeholders, the words have 0\n"
            "clause: zoom => ( move ( x lambda ( $0 ( s0 ) ) ) )\n"
            "               ^~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~~\n");
}

TEST(Clauses, AlignsOnlyUnambiguousPairsAndRenumbersLocally) {
  SourceFile file("seed.tsv",
                  // aligned: two clauses, two steps
                  "say s0 then find the s1\t( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( find ( val lambda ( $1 ( "
                  "s1 ) ) ) ) )\n"
                  // three clauses, two steps
                  "say s0 then find s1 and do the gate task\t( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( gate ) )\n"
                  // placeholders swapped between the steps
                  "say s0 after that find s1\t( seq ( say ( words lambda ( $1 ( s1 ) ) ) ) ( find ( val lambda ( $0 ( "
                  "s0 ) ) ) ) )\n"
                  // aligned; the second clause does not start with a listed verb
                  "do the gate task and then kindly say s0\t( seq ( gate ) ( say ( words lambda ( $0 ( s0 ) ) ) ) )\n"
                  // unusable LF ($k and sk differ)
                  "say s0\t( seq ( say ( words lambda ( $1 ( s0 ) ) ) ) )\n");
  DiagnosticList diagnostics;
  const Corpus corpus = read_corpus(file, diagnostics);
  const TemplateSet set = parse_ok(kSmallTemplates);
  AlignmentReport report;
  const std::vector<SeedClause> clauses = extract_clauses(corpus, set, report);
  EXPECT_EQ(report.examples, 5);
  EXPECT_EQ(report.aligned_examples, 2);
  EXPECT_EQ(report.clause_count_mismatch, 1);
  EXPECT_EQ(report.placeholder_mismatch, 1);
  EXPECT_EQ(report.lf_unusable, 1);
  EXPECT_EQ(report.clauses_not_bare, 1);
  ASSERT_EQ(clauses.size(), 3u);
  EXPECT_EQ(clauses[0].words, (std::vector<std::string>{"say", "s0"}));
  EXPECT_EQ(clauses[1].words, (std::vector<std::string>{"find", "the", "s0"}));  // s1 renumbered locally
  EXPECT_EQ(clauses[1].step_lf,
            (std::vector<std::string>{"(", "find", "(", "val", "lambda", "(", "$0", "(", "s0", ")", ")", ")", ")"}));
  EXPECT_EQ(clauses[1].placeholder_count, 1);
  EXPECT_EQ(clauses[2].words, (std::vector<std::string>{"do", "the", "gate", "task"}));
  EXPECT_EQ(clauses[2].action, "gate");
  EXPECT_EQ(clauses[2].seed_line, 4);
}

TEST(Clauses, DropsClauseTextsWithConflictingLabels) {
  SourceFile file("seed.tsv",
                  "grab s0\t( seq ( grab ( val lambda ( $0 ( s0 ) ) ) ) )\n"
                  "grab s0\t( seq ( find ( val lambda ( $0 ( s0 ) ) ) ) )\n"
                  "say s0\t( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) )\n");
  DiagnosticList diagnostics;
  const Corpus corpus = read_corpus(file, diagnostics);
  TemplateSet set = parse_ok(kSmallTemplates);
  set.verbs.push_back("grab");
  AlignmentReport report;
  const std::vector<SeedClause> clauses = extract_clauses(corpus, set, report);
  EXPECT_EQ(report.conflicting_clauses, 1);
  ASSERT_EQ(clauses.size(), 1u);
  EXPECT_EQ(clauses[0].action, "say");
}

// The generator reads placeholders as the grammar does (lf_tokens.hpp): "s01"
// is placeholder 1, and the clause comes out in canonical spelling.
TEST(Clauses, ReadPlaceholdersWithLeadingZerosAsTheGrammarDoes) {
  SourceFile file("seed.tsv",
                  "say s00 then find the s01\t( seq ( say ( words lambda ( $0 ( s00 ) ) ) ) ( find ( val lambda ( $01 ( "
                  "s01 ) ) ) ) )\n");
  DiagnosticList diagnostics;
  const Corpus corpus = read_corpus(file, diagnostics);
  AlignmentReport report;
  const std::vector<SeedClause> clauses = extract_clauses(corpus, parse_ok(kSmallTemplates), report);
  EXPECT_EQ(report.lf_unusable, 0);
  ASSERT_EQ(clauses.size(), 2u);
  EXPECT_EQ(clauses[0].words, (std::vector<std::string>{"say", "s0"}));
  EXPECT_EQ(clauses[1].words, (std::vector<std::string>{"find", "the", "s0"}));
  EXPECT_EQ(clauses[1].step_lf,
            (std::vector<std::string>{"(", "find", "(", "val", "lambda", "(", "$0", "(", "s0", ")", ")", ")", ")"}));
}

TEST(CombinationKeys, NamesActionsInsideEachConstruct) {
  EXPECT_EQ(combination_keys("( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( fallback ( find ( val lambda ( $1 ( s1 "
                             ") ) ) ) ( gate ) ) ( repeat 3 ( seq ( run r0 ) ( goal ) ) ) ( retry 2 ( run r1 ) ) )"),
            (std::vector<std::string>{"fallback(find,gate)", "repeat(seq(run,goal))", "retry(run)"}));
  GenOptions everything;
  everything.heldout_combination_percent = 100;
  GenOptions nothing_but_listed;
  nothing_but_listed.heldout_combination_percent = 0;
  EXPECT_TRUE(is_heldout_combination("repeat(seq(run,goal))", everything));
  EXPECT_FALSE(is_heldout_combination("retry(run)", everything));  // routine calls only: shared
  everything.train_combinations = {"repeat(seq(run,goal))"};
  EXPECT_FALSE(is_heldout_combination("repeat(seq(run,goal))", everything));
  nothing_but_listed.heldout_combinations = {"retry(say)"};
  EXPECT_TRUE(is_heldout_combination("retry(say)", nothing_but_listed));
  EXPECT_FALSE(is_heldout_combination("retry(find)", nothing_but_listed));
  GenOptions nothing;
  nothing.heldout_combination_percent = 0;
  EXPECT_FALSE(is_heldout_combination("fallback(find,gate)", nothing));
}

// The real inputs, loaded once per test: seed train pairs with the label corrections.
struct RealInputs {
  TemplateSet templates;
  std::vector<SeedClause> clauses;
  std::vector<std::string> seed_utterances;
};

RealInputs load_real_inputs() {
  RealInputs inputs;
  const std::string seed_path = kRoot + "/data/seed/train_data.txt";
  SourceFile seed_file(seed_path, read_file(seed_path));
  DiagnosticList diagnostics;
  Corpus seed = read_corpus(seed_file, diagnostics);
  const std::string corrections_path = kRoot + "/data/corrections/train.tsv";
  SourceFile corrections_file(corrections_path, read_file(corrections_path));
  apply_corrections(seed, read_corrections(corrections_file, diagnostics), corrections_file, diagnostics);
  const std::string templates_path = kRoot + "/data/templates/constructs.txt";
  SourceFile templates_file(templates_path, read_file(templates_path));
  inputs.templates = parse_templates(templates_file, diagnostics).value();
  AlignmentReport report;
  inputs.clauses = extract_clauses(seed, inputs.templates, report);
  for (const Example& example : seed.examples) inputs.seed_utterances.push_back(example.utterance);
  return inputs;
}

Generated generate_small(const RealInputs& inputs, std::uint64_t seed) {
  GenOptions options;
  options.train_count = 400;
  options.heldout_count = 120;
  options.seed = seed;
  return generate(inputs.templates, inputs.clauses, inputs.seed_utterances, options);
}

TEST(Generate, SameSeedSameBytesOtherSeedOtherBytes) {
  const RealInputs inputs = load_real_inputs();
  const Generated a = generate_small(inputs, 7);
  const Generated b = generate_small(inputs, 7);
  const Generated c = generate_small(inputs, 8);
  ASSERT_EQ(a.train.size(), 400u);
  ASSERT_EQ(a.heldout.size(), 120u);
  EXPECT_EQ(to_tsv(a.train), to_tsv(b.train));
  EXPECT_EQ(to_tsv(a.heldout), to_tsv(b.heldout));
  EXPECT_NE(to_tsv(a.train), to_tsv(c.train));
  EXPECT_NE(to_tsv(a.heldout), to_tsv(c.heldout));
}

// Utterance mentions s0..sK in order, once each; the LF binds exactly those,
// "$k ( sk )"; routines r0.. appear in order of first mention, in both.
void expect_consistent_numbering(const Pair& pair) {
  SCOPED_TRACE(pair.utterance + "\t" + pair.logical_form);
  const std::vector<std::string> utterance = words_of(pair.utterance);
  const std::vector<std::string> lf = words_of(pair.logical_form);
  std::vector<std::string> said_placeholders, said_routines, lf_placeholders, lf_routines;
  std::multiset<std::string> said_counts, lf_counts;
  for (const std::string& word : utterance) {
    if (is_number_token(word, 's')) said_placeholders.push_back(word);
    if (is_number_token(word, 'r') && std::find(said_routines.begin(), said_routines.end(), word) == said_routines.end())
      said_routines.push_back(word);
    if (word.size() == 1 && word[0] >= '0' && word[0] <= '9') said_counts.insert(word);
    EXPECT_TRUE(std::regex_match(word, std::regex("[a-z]+|[sr][0-9]|[2-9]"))) << word;
  }
  for (std::size_t i = 0; i < lf.size(); ++i) {
    if (is_number_token(lf[i], '$')) {
      ASSERT_LT(i + 2, lf.size());
      EXPECT_EQ(lf[i + 2], "s" + lf[i].substr(1));
      lf_placeholders.push_back(lf[i + 2]);
    }
    if (lf[i] == "run") {
      ASSERT_LT(i + 1, lf.size());
      if (std::find(lf_routines.begin(), lf_routines.end(), lf[i + 1]) == lf_routines.end())
        lf_routines.push_back(lf[i + 1]);
    }
    if ((lf[i] == "repeat" || lf[i] == "retry") && i + 1 < lf.size()) lf_counts.insert(lf[i + 1]);
  }
  for (std::size_t k = 0; k < said_placeholders.size(); ++k) EXPECT_EQ(said_placeholders[k], "s" + std::to_string(k));
  for (std::size_t k = 0; k < said_routines.size(); ++k) EXPECT_EQ(said_routines[k], "r" + std::to_string(k));
  EXPECT_EQ(lf_placeholders, said_placeholders);
  EXPECT_EQ(lf_routines, said_routines);
  EXPECT_EQ(lf_counts, said_counts);
  ASSERT_GE(lf.size(), 4u);
  EXPECT_EQ(lf[0], "(");
  EXPECT_EQ(lf[1], "seq");
}

TEST(Generate, PlaceholdersRoutinesAndCountsAreConsistent) {
  const RealInputs inputs = load_real_inputs();
  const Generated generated = generate_small(inputs, 3);
  for (const Pair& pair : generated.train) expect_consistent_numbering(pair);
  for (const Pair& pair : generated.heldout) expect_consistent_numbering(pair);
}

TEST(Generate, NoDuplicatesNoSeedUtterancesHeldOutCombinationsUnseen) {
  const RealInputs inputs = load_real_inputs();
  const Generated generated = generate_small(inputs, 5);
  std::set<std::string> seen(inputs.seed_utterances.begin(), inputs.seed_utterances.end());
  std::set<std::string> seed_vocabulary;
  for (const std::string& utterance : inputs.seed_utterances)
    for (const std::string& word : words_of(utterance)) seed_vocabulary.insert(word);
  std::set<std::string> train_keys;
  for (const Pair& pair : generated.train)
    for (const std::string& key : combination_keys(pair.logical_form)) train_keys.insert(key);
  for (const auto* pairs : {&generated.train, &generated.heldout}) {
    for (const Pair& pair : *pairs) {
      EXPECT_TRUE(seen.insert(pair.utterance).second) << "repeated or seed utterance: " << pair.utterance;
      const std::vector<std::string> words = words_of(pair.utterance);
      // Only plain recombined sequences may be made of seed words alone.
      if (!combination_keys(pair.logical_form).empty()) {
        EXPECT_TRUE(std::any_of(words.begin(), words.end(), [&](const std::string& w) { return !seed_vocabulary.count(w); }))
            << pair.utterance;
      }
    }
  }
  GenOptions all_heldout;
  all_heldout.heldout_combination_percent = 100;  // true exactly for keys that name an action
  int heldout_keys_with_actions = 0;
  for (const Pair& pair : generated.heldout) {
    for (const std::string& key : combination_keys(pair.logical_form)) {
      if (!is_heldout_combination(key, all_heldout)) continue;
      ++heldout_keys_with_actions;
      EXPECT_FALSE(train_keys.count(key)) << key << " is in both splits";
    }
  }
  EXPECT_GT(heldout_keys_with_actions, 60);
}

// A token-level regex for a template: step slots match one or more words.
std::regex template_regex(const PhraseTemplate& phrase) {
  std::string pattern = "(^| )";
  bool first = true;
  for (const TemplatePiece& piece : phrase.pieces) {
    if (!first) pattern += ' ';
    first = false;
    switch (piece.kind) {
      case TemplatePiece::Kind::Word: pattern += piece.word; break;
      case TemplatePiece::Kind::Step:
      case TemplatePiece::Kind::Steps: pattern += "[^ ]+( [^ ]+)*"; break;
      case TemplatePiece::Kind::Count: pattern += "[2-9]"; break;
      case TemplatePiece::Kind::Routine: pattern += "r[0-9]"; break;
    }
  }
  return std::regex(pattern + "( |$)");
}

TEST(Generate, HeldOutPhrasingsNeverAppearInTrain) {
  const RealInputs inputs = load_real_inputs();
  const Generated generated = generate_small(inputs, 11);
  for (const PhraseTemplate& phrase : inputs.templates.phrases) {
    const std::regex regex = template_regex(phrase);
    int in_train = 0, in_heldout = 0;
    for (const Pair& pair : generated.train) in_train += std::regex_search(pair.utterance, regex) ? 1 : 0;
    for (const Pair& pair : generated.heldout) in_heldout += std::regex_search(pair.utterance, regex) ? 1 : 0;
    if (phrase.split == Split::Heldout) {
      EXPECT_EQ(in_train, 0) << phrase.text;
      EXPECT_GT(in_heldout, 0) << phrase.text;
    } else {
      EXPECT_GT(in_train, 0) << phrase.text;
    }
  }
}

// The README command, writing into a folder of the build tree.
cli::GenCommand command_writing_to(const std::string& folder) {
  const std::filesystem::path out = std::filesystem::path(NLBTC_BINARY_DIR) / folder;
  std::filesystem::create_directories(out);
  cli::GenCommand command;
  command.seed_data = kRoot + "/data/seed/train_data.txt";
  command.corrections = kRoot + "/data/corrections/train.tsv";
  command.templates = kRoot + "/data/templates/constructs.txt";
  command.out_train = (out / "train.tsv").string();
  command.out_heldout = (out / "heldout.tsv").string();
  return command;
}

// data/generated/ must be exactly what its README command produces from the
// committed inputs; a stale corpus (e.g. after new label corrections) fails here.
TEST(Generate, CommittedCorporaAreReproducible) {
  cli::GenCommand command = command_writing_to("gen_test_out");
  ASSERT_EQ(cli::run_gen(command), 0);
  EXPECT_EQ(read_file(command.out_train), read_file(kRoot + "/data/generated/train.tsv"));
  EXPECT_EQ(read_file(command.out_heldout), read_file(kRoot + "/data/generated/heldout.tsv"));
}

std::vector<Pair> read_pairs(const std::string& path);

// The generator never reads the seed test file; this test does, to prove no
// generated utterance (plain recombined sequences use only seed words) is one
// of the test utterances, so the seed-test score stays uncontaminated.
TEST(GeneratedCorpora, RepeatNoSeedTestUtterance) {
  std::set<std::string> test_utterances;
  DiagnosticList diagnostics;
  SourceFile test_file("test_data.txt", read_file(kRoot + "/data/seed/test_data.txt"));
  for (const Example& example : read_corpus(test_file, diagnostics).examples) test_utterances.insert(example.utterance);
  ASSERT_EQ(test_utterances.size(), 245u);  // 250 lines, 5 repeated utterances
  for (const char* name : {"train.tsv", "heldout.tsv"}) {
    for (const Pair& pair : read_pairs(kRoot + "/data/generated/" + name)) {
      EXPECT_FALSE(test_utterances.count(pair.utterance)) << name << ": " << pair.utterance;
    }
  }
}

std::vector<Pair> read_pairs(const std::string& path) {
  std::vector<Pair> pairs;
  const std::string text = read_file(path);
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string line = text.substr(begin, end - begin);
    const std::size_t tab = line.find('\t');
    EXPECT_NE(tab, std::string::npos) << path << ": " << line;
    if (tab != std::string::npos) pairs.push_back({line.substr(0, tab), line.substr(tab + 1)});
    begin = end + 1;
  }
  return pairs;
}

TEST(GenCommand, NormalizeWritesWhatTheTextStageProduces) {
  cli::GenCommand command = command_writing_to("gen_test_normalized");
  command.count = 300;
  command.heldout_count = 100;
  command.normalize = true;
  ASSERT_EQ(cli::run_gen(command), 0);
  for (const std::string& path : {command.out_train, command.out_heldout}) {
    std::set<std::string> utterances;
    const std::vector<Pair> pairs = read_pairs(path);
    for (const Pair& pair : pairs) {
      EXPECT_EQ(text::normalize_anonymized(pair.utterance), pair.utterance);
      EXPECT_EQ(pair.utterance.find("or else"), std::string::npos) << pair.utterance;
      EXPECT_TRUE(utterances.insert(pair.utterance).second) << pair.utterance;
      expect_consistent_numbering(pair);
    }
    EXPECT_EQ(pairs.size(), path == command.out_train ? 300u : 100u);
  }
}

TEST(GenCommand, RefusesTheSeedTestSet) {
  cli::GenCommand command;
  command.seed_data = kRoot + "/data/seed/test_data.txt";
  command.templates = kRoot + "/data/templates/constructs.txt";
  command.out_train = command.out_heldout = "/nonexistent/never-written.tsv";
  EXPECT_EQ(cli::run_gen(command), 1);
}

}  // namespace
}  // namespace nlbtc::gen
