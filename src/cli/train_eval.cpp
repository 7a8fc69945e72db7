#include "train_eval.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <functional>
#include <optional>
#include <string_view>

#include "nlbtc/dataset.hpp"
#include "nlbtc/eval.hpp"
#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/text.hpp"
#include "nlbtc/nn.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/resources.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;

// The file as a SourceFile, or nullopt (reported) when it cannot be read.
std::optional<SourceFile> read_source(const std::string& path) {
  try {
    return SourceFile(path, read_file(path));
  } catch (const IoError& e) {
    cli::report_error(e.what());
    return std::nullopt;
  }
}

// A corpus with its corrections applied; diagnostics (malformed lines with
// their line numbers, correction mismatches) go to stderr. nullopt when a
// file cannot be read.
std::optional<Corpus> load_corpus(const std::string& path, const std::string& corrections_path) {
  const std::optional<SourceFile> source = read_source(path);
  if (!source) return std::nullopt;
  std::optional<SourceFile> corrections;
  if (!corrections_path.empty()) {
    corrections = read_source(corrections_path);
    if (!corrections) return std::nullopt;
  }
  DiagnosticList diagnostics;
  int applied = 0;
  Corpus corpus = eval::read_corrected_corpus(*source, corrections ? &*corrections : nullptr, diagnostics, &applied);
  std::cerr << render_all(diagnostics);
  if (corrections) {
    std::cerr << "nlbtc: " << corrections_path << ": applied " << applied << " corrections to " << path << "\n";
  }
  return corpus;
}

std::vector<nn::TrainingPair> to_pairs(const Corpus& corpus) {
  std::vector<nn::TrainingPair> pairs;
  pairs.reserve(corpus.examples.size());
  for (const Example& e : corpus.examples) pairs.push_back({e.utterance, e.logical_form});
  return pairs;
}

// The model records that it was trained on normalised utterances, so eval
// normalises the same way without being told (the front end always does).
constexpr const char* kNormalizedMetadata = "normalize_text=1";

void normalize_utterances(std::vector<nn::TrainingPair>& pairs) {
  for (nn::TrainingPair& pair : pairs) pair.source = text::normalize_anonymized(pair.source);
}

bool model_wants_normalized_text(const nn::Model& model) {
  return model.metadata().find(kNormalizedMetadata) != std::string::npos;
}

// A model trained on a corpus that is not in the robot LF language keeps that
// corpus's own output grammar (nn::OutputGrammar) in its metadata, so `nlbtc
// eval` constrains decoding by it rather than by the robot grammar, which no
// form of such a corpus fits.
constexpr std::string_view kOutputGrammarKey = "output_grammar=";

bool parses_as_robot_lf(const std::string& lf) {
  const SourceFile source("<target>", lf);
  DiagnosticList diagnostics(source);
  (void)parse_lf(source, diagnostics);
  return !diagnostics.has_errors();
}

// This robot's corpus: most of its forms compile under the shipped schema. Another robot's forms may well be
// written in the same syntax ("( seq ( stop ) )" parses) and name actions this one lacks; they get what any
// other corpus gets (rare words as slots, spaced parentheses). Without the schema at hand, a form that parses
// counts.
bool is_robot_corpus(const std::vector<nn::TrainingPair>& pairs) {
  std::optional<Compiler> compiler;
  try {
    CompilerOptions schema_only;
    schema_only.load_model = false;
    compiler.emplace(Compiler::load(schema_only));
  } catch (const CompilerError&) {
  }
  std::size_t robot = 0;
  for (const nn::TrainingPair& p : pairs)
    robot += compiler ? eval::compiles_under(compiler->schema(), p.target) : parses_as_robot_lf(p.target);
  return robot > 0 && 2 * robot >= pairs.size();
}

// The corpus's own output grammar, or nullopt for a robot corpus (its grammar is the Bison one) or one that
// is not s-expressions.
std::optional<nn::OutputGrammar> output_grammar_of(const std::vector<nn::TrainingPair>& train, bool robot_corpus) {
  if (robot_corpus) return std::nullopt;
  return nn::OutputGrammar::learn(train);
}

// A model trained on a corpus whose forms had parentheses joined to other tokens ("(find (at $1 l0))") learned
// them spaced (nn::spaced_parentheses), so eval compares spaced gold forms with its predictions.
constexpr std::string_view kSpacedMetadata = "spaced_parentheses=1";

// A model trained with rare words as slots slots the words its source vocabulary lacks (the words its
// training left unslotted are the vocabulary), and puts them back into what it decodes.
constexpr std::string_view kRareWordSlotsKey = "rare_word_slots=";
// Present when a run of unknown words is one value, joined by what follows (nn::RareWordSlots::compound_joiner).
constexpr std::string_view kRareWordCompoundsKey = "rare_word_compounds=";
// With a word map: the words after which an unknown word is read through it (nn::RareWordSlots::plain_contexts).
constexpr std::string_view kPlainContextsKey = "plain_contexts=";

// What follows `key` on the metadata line that starts with it; nullopt when no line does.
std::optional<std::string_view> metadata_value(const nn::Model& model, std::string_view key) {
  const std::string_view meta = model.metadata();
  for (std::size_t at = 0; at < meta.size();) {
    const std::size_t end = std::min(meta.find('\n', at), meta.size());
    const std::string_view line = meta.substr(at, end - at);
    if (line.starts_with(key)) return line.substr(key.size());
    at = end + 1;
  }
  return std::nullopt;
}

std::optional<nn::RareWordSlots> recorded_rare_word_slots(const nn::Model& model) {
  const std::optional<std::string_view> count = metadata_value(model, kRareWordSlotsKey);
  if (!count) return std::nullopt;
  nn::RareWordSlots slots;
  slots.max_count = std::atoi(std::string(*count).c_str());
  const std::vector<std::string>& tokens = model.source_vocabulary().tokens();
  slots.known_words.insert(tokens.begin(), tokens.end());
  slots.compound_joiner = metadata_value(model, kRareWordCompoundsKey).value_or("");
  for (std::string& word : nn::tokenize(metadata_value(model, kPlainContextsKey).value_or("")))
    slots.plain_contexts.insert(std::move(word));
  return slots;
}

bool model_wants_spaced_forms(const nn::Model& model) {
  return model.metadata().find(kSpacedMetadata) != std::string::npos;
}

// Spaces the parentheses of every target of a corpus that is not in the robot LF language (whose
// forms are already spaced, and whose strings may hold parentheses); true when a target changed.
bool space_parentheses(std::vector<nn::TrainingPair>& train, std::vector<nn::TrainingPair>& dev, bool robot_corpus) {
  if (robot_corpus) return false;
  bool changed = false;
  for (std::vector<nn::TrainingPair>* pairs : {&train, &dev}) {
    for (nn::TrainingPair& pair : *pairs) {
      std::string spaced = nn::spaced_parentheses(pair.target);
      changed |= nn::tokenize(spaced) != nn::tokenize(pair.target);
      pair.target = std::move(spaced);
    }
  }
  return changed;
}

// Utterances written as people write them ("Go to the galley.") are tidied for a corpus that is not this robot's
// (whose front end reads its text itself): punctuation at the ends of words split off, and letters lowercased
// unless a form holds a capital (a form may copy a name as it is written). Recorded when a training utterance
// changes, so eval tidies its utterances the same way; a corpus already tidy trains as before.
constexpr std::string_view kTidyKey = "tidy_utterances=";
constexpr std::string_view kTidyLowercase = "lowercase", kTidyKeepCase = "case-kept";

std::optional<bool> tidy_utterances(std::vector<nn::TrainingPair>& train, std::vector<nn::TrainingPair>& dev,
                                    bool robot_corpus) {
  if (robot_corpus) return std::nullopt;
  const bool lowercase = std::none_of(train.begin(), train.end(), [](const nn::TrainingPair& p) {
    return std::any_of(p.target.begin(), p.target.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
  });
  bool changed = false;
  for (const nn::TrainingPair& pair : train)
    changed = changed || nn::tokenize(nn::tidied_utterance(pair.source, lowercase)) != nn::tokenize(pair.source);
  if (!changed) return std::nullopt;
  for (std::vector<nn::TrainingPair>* pairs : {&train, &dev})
    for (nn::TrainingPair& pair : *pairs) pair.source = nn::tidied_utterance(pair.source, lowercase);
  return lowercase;
}

std::optional<bool> recorded_tidying(const nn::Model& model) {
  const std::optional<std::string_view> tidying = metadata_value(model, kTidyKey);
  if (!tidying) return std::nullopt;
  return *tidying == kTidyLowercase;
}

void record_output_grammar(nn::Model& model, const std::optional<nn::OutputGrammar>& grammar) {
  if (grammar) model.set_metadata(model.metadata() + std::string(kOutputGrammarKey) + grammar->to_string() + "\n");
}

// Recombined pairs for a corpus with an output grammar of its own (the robot corpus has its generator
// instead): a pool of `pool_per_pair` per training pair, of which `per_pair` per training pair are drawn
// afresh every epoch (all of them every epoch when the pool is no larger).
struct Recombined {
  std::vector<nn::TrainingPair> pool;
  std::size_t per_epoch = 0;  // 0: the whole pool every epoch
  std::uint64_t seed = 0;

  nn::TrainOptions::Augmentation augmentation() const { return {pool, per_epoch}; }
  std::size_t each_epoch() const { return per_epoch > 0 ? per_epoch : pool.size(); }

  // "(480 of them recombined)", "(+480 recombined each epoch, drawn from 4800)"
  std::string describe() const {
    if (pool.empty()) return "";
    if (per_epoch == 0) return " (" + std::to_string(pool.size()) + " of them recombined)";
    return " (+" + std::to_string(per_epoch) + " recombined each epoch, drawn from " + std::to_string(pool.size()) +
           ")";
  }
  // The pool's size; the trainer records how many it drew each epoch (drawn_per_epoch).
  void record(nn::Model& model) const {
    if (pool.empty()) return;
    model.set_metadata(model.metadata() + "recombined=" + std::to_string(pool.size()) +
                       "\nrecombine_seed=" + std::to_string(seed) + "\n");
  }
};

Recombined recombined_for(const std::vector<nn::TrainingPair>& train, const std::optional<nn::OutputGrammar>& grammar,
                          const TrainCommand& c) {
  if (!grammar || c.recombine <= 0) return {};
  const auto times = [&](double per_pair) {
    return static_cast<std::size_t>(std::llround(per_pair * static_cast<double>(train.size())));
  };
  Recombined out;
  out.seed = c.recombine_seed;
  out.pool = nn::recombine(train, times(std::max(c.recombine, c.recombine_pool)), out.seed);
  if (times(c.recombine) < out.pool.size()) out.per_epoch = times(c.recombine);
  return out;
}

// A prediction as `nlbtc eval` makes it for a model with an output grammar: beam search under that grammar,
// with what the utterance's own constants allow.
std::string translate_under(const nn::Model& model, const nn::OutputGrammar& grammar, const std::string& utterance,
                            nn::DecodeOptions options) {
  options.constraint = grammar.constraint(model.target_vocabulary(), nn::tokenize(utterance));
  return model.translate(utterance, options);
}

double dev_exact_match(const nn::Model& model, const nn::OutputGrammar& grammar,
                       const std::vector<nn::TrainingPair>& dev, int max_length) {
  if (dev.empty()) return 0;
  nn::DecodeOptions options;
  options.beam_size = CompilerOptions{}.beam;
  options.max_length = max_length;
  std::size_t right = 0;
  for (const nn::TrainingPair& pair : dev) {
    std::string gold;
    for (const std::string& token : nn::tokenize(pair.target)) gold += (gold.empty() ? "" : " ") + token;
    right += translate_under(model, grammar, pair.source, options) == gold;
  }
  return static_cast<double>(right) / static_cast<double>(dev.size());
}

std::optional<nn::OutputGrammar> recorded_output_grammar(const nn::Model& model) {
  const std::optional<std::string_view> grammar = metadata_value(model, kOutputGrammarKey);
  if (!grammar) return std::nullopt;
  return nn::OutputGrammar::parse(*grammar);
}

// What an already anonymised utterance offers the decoder: its placeholders
// (types unknown: the value itself is gone), its counts and routines.
frontend::DecodeContext anonymized_context(const std::string& utterance) {
  frontend::DecodeContext context;
  context.value_types_known = false;
  int values = 0;
  for (const std::string& token : nn::tokenize(utterance)) {
    const bool digits = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
    if (const auto k = lf::parse_placeholder(token)) {
      values = std::max(values, *k + 1);
    } else if (const auto r = lf::parse_routine(token)) {
      context.routines = std::max(context.routines, *r + 1);
    } else if (digits && token.size() < 3) {
      context.counts.push_back(std::stoll(token));
    }
  }
  context.value_is_number.assign(static_cast<std::size_t>(values), false);
  return context;
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lds", s);
  }
  return buffer;
}

// A live bar on a terminal (redrawn in place, at most ~10 times a second),
// one line per epoch otherwise (logs, CI).
class ProgressReporter {
 public:
  // Without epoch_lines only the live bar (for `tune`, which prints a line per trial).
  explicit ProgressReporter(bool quiet, bool epoch_lines = true)
      : quiet_(quiet), live_(!quiet && ::isatty(STDERR_FILENO) == 1), epoch_lines_(epoch_lines) {}

  void operator()(const nn::TrainingProgress& p) {
    if (quiet_) return;
    const double per_member = std::max(1.0, static_cast<double>(p.epochs) * p.batches);
    const double done = ((p.member - 1) * per_member + static_cast<double>(p.epoch - 1) * p.batches + p.batch) /
                        (per_member * std::max(1, p.members));
    const std::string member =
        p.members > 1 ? "model " + std::to_string(p.member) + "/" + std::to_string(p.members) + " " : "";
    const double eta = done > 0 ? p.elapsed_seconds / done - p.elapsed_seconds : 0;
    if (live_ && !p.epoch_done) {
      const auto now = std::chrono::steady_clock::now();
      if (p.batch != p.batches && now - last_draw_ < std::chrono::milliseconds(100)) return;
      last_draw_ = now;
      constexpr int kWidth = 24;
      const int filled = static_cast<int>(kWidth * p.batch / std::max(1, p.batches));
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '.');
      char line[256];
      std::snprintf(line, sizeof line, "\r%sepoch %d/%d [%s] batch %d/%d  loss %.4f  %.0f tok/s  ETA %s\033[K",
                    member.c_str(), p.epoch, p.epochs, bar.c_str(), p.batch, p.batches, p.loss, p.tokens_per_second,
                    format_duration(eta).c_str());
      std::cerr << line << std::flush;
      return;
    }
    if (!p.epoch_done) return;
    if (!epoch_lines_) {
      if (live_ && p.epoch == p.epochs && p.member == p.members) std::cerr << "\r\033[K" << std::flush;
      return;
    }
    char line[256];
    std::snprintf(line, sizeof line, "%s%sepoch %d/%d  loss %.4f  lr %.5f  %.0f tok/s  elapsed %s  ETA %s",
                  live_ ? "\r\033[K" : "", member.c_str(), p.epoch, p.epochs, p.loss, p.learning_rate, p.tokens_per_second,
                  format_duration(p.elapsed_seconds).c_str(), format_duration(eta).c_str());
    std::cerr << line;
    if (p.dev_exact_match) {
      std::snprintf(line, sizeof line, "  dev exact match %.1f%%%s", 100.0 * *p.dev_exact_match,
                    p.new_best ? " (best)" : "");
      std::cerr << line;
    }
    std::cerr << "\n" << std::flush;
  }

 private:
  bool quiet_;
  bool live_;
  bool epoch_lines_;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace

namespace {

// The options `train` and `tune` share: corpora and every training setting
// (for `tune`, the base that its trials vary).
void add_training_options(CLI::App* sub, TrainCommand& c) {
  sub->add_option("--train", c.train, "Training corpus (utterance<TAB>LF per line)")->required();
  sub->add_option("--corrections", c.corrections, "Label corrections applied to --train");
  sub->add_option("--also", c.also, "More corpora for the training set (added after any --dev-split)");
  sub->add_flag("--normalize-text", c.normalize_text,
                "Normalise utterances as the robot front end does at run time (recorded in the model)");
  sub->add_option("--dev", c.dev, "Dev corpus: evaluated during training, best epoch kept");
  sub->add_option("--dev-corrections", c.dev_corrections, "Label corrections applied to --dev");
  sub->add_option("--dev-split", c.dev_split, "Without --dev: hold out this fraction of --train as dev")
      ->check(CLI::Range(0.0, 0.9));
  sub->add_option("--split-seed", c.split_seed, "Seed of the --dev-split shuffle");
  sub->add_option("--out,-o", c.out, "Model file to write (atomically)")->required();
  sub->add_option("--epochs", c.epochs, "Training epochs")->capture_default_str();
  sub->add_option("--hidden", c.hidden, "Hidden size (decoder; encoder directions get half when bidirectional)")
      ->capture_default_str();
  sub->add_option("--layers", c.layers, "Stacked recurrent layers in the encoder and in the decoder")
      ->capture_default_str()
      ->check(CLI::Range(1, nn::Hyperparameters::kMaxLayers));
  sub->add_option("--embedding", c.embedding, "Token embedding size")->capture_default_str();
  sub->add_flag("--bidirectional,!--unidirectional", c.bidirectional,
                "Bidirectional encoder (the default) or a unidirectional one");
  sub->add_option("--cell", c.cell, "Recurrent cell of the encoder and the decoder: gru or lstm (recorded in the model)")
      ->capture_default_str()
      ->check(CLI::IsMember({"gru", "lstm"}));
  sub->add_flag("--input-feeding", c.input_feeding,
                "Feed the previous attentional vector to the decoder with its input (recorded in the model)");
  sub->add_flag("--copy,!--no-copy", c.copy,
                "Copy mechanism: a gate mixes the output softmax with the attention on source words that are "
                "also output tokens (recorded in the model)");
  sub->add_option("--batch", c.batch, "Batch size")->capture_default_str();
  sub->add_option("--lr", c.lr, "RMSProp learning rate")->capture_default_str();
  sub->add_option("--lr-decay", c.lr_decay, "Learning-rate factor applied after each epoch")->capture_default_str();
  sub->add_option("--rmsprop-alpha", c.rmsprop_alpha, "RMSProp squared-gradient decay")->capture_default_str();
  sub->add_option("--clip", c.clip, "Clip gradients to this global norm (0: off)")->capture_default_str();
  sub->add_option("--dropout", c.dropout, "Dropout rate on the attentional layer (before the softmax)")
      ->capture_default_str();
  sub->add_option("--embedding-dropout", c.embedding_dropout, "Dropout rate on the input embeddings")
      ->capture_default_str();
  sub->add_flag("--no-bucketing", c.no_bucketing, "Random batches instead of batches of similar length");
  sub->add_option("--init-scale", c.init_scale, "Parameters start uniform in [-s, s]")->capture_default_str();
  sub->add_option("--min-frequency", c.min_frequency, "Rarer tokens become <unk>")->capture_default_str();
  sub->add_option("--rare-word-share", c.rare_word_share,
                  "Words that a form repeats and that are in at most this share of the training utterances and "
                  "forms (at least one) become numbered slots, put back into the decoded form (recorded in the "
                  "model; 0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--wordnet", c.wordnet,
                  "WordNet's files, to read words the training utterances lack as words they hold (recorded in "
                  "the model; default: Debian wordnet-base's, if installed; none: off)");
  sub->add_option("--unk-rate", c.unk_rate,
                  "During training, each occurrence of a source word seen at most --unk-max-count times becomes "
                  "<unk> with this probability, drawn every epoch, so unseen words meet a trained <unk> "
                  "(0: off; recorded in the model)")
      ->capture_default_str();
  sub->add_option("--unk-max-count", c.unk_max_count,
                  "Training count up to which a source word is replaced by --unk-rate (1: words seen once)")
      ->capture_default_str();
  sub->add_option("--average-decay", c.average_decay,
                  "Keep an exponential moving average of the weights with this decay, updated after every batch; "
                  "the average is what a dev set scores and what is saved (0: off; recorded in the model)")
      ->capture_default_str();
  sub->add_option("--label-smoothing", c.label_smoothing,
                  "Train towards a target that puts this share of its mass evenly on every output token and the "
                  "rest on the right one (0: plain cross-entropy; recorded in the model)")
      ->capture_default_str();
  sub->add_option("--recombine", c.recombine,
                  "Data recombination for a corpus of s-expression forms with anonymized entities: add this many "
                  "new pairs per training pair, each an example with an entity replaced by a whole phrase of its "
                  "type from another (0: off; recorded in the model)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  sub->add_option("--recombine-pool", c.recombine_pool,
                  "Recombined pairs per training pair to draw --recombine's from, afresh every epoch (at most "
                  "--recombine: the same ones every epoch; recorded in the model)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  sub->add_option("--recombine-seed", c.recombine_seed,
                  "Seed of the recombined pairs, apart from --seed so that models trained with other seeds share "
                  "them and their vocabularies (recorded in the model)")
      ->capture_default_str();
  sub->add_option("--seed", c.seed, "Random seed (initialization, shuffling, dropout)")->capture_default_str();
  sub->add_option("--threads", c.threads, "Worker threads (results depend on seed and thread count)")
      ->capture_default_str();
  sub->add_option("--eval-every", c.eval_every, "Epochs between dev evaluations")->capture_default_str();
  sub->add_option("--max-length", c.max_length,
                  "Longest decoded output during dev evaluation (0: 10 per source token, 100 to 1000)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--ensemble", c.ensemble,
                  "Train this many models (seeds seed, seed+1, ...) whose predictions are averaged")
      ->capture_default_str()
      ->check(CLI::Range(1, nn::TrainOptions::kMaxEnsemble));
  sub->add_option("--auto-dev", c.auto_dev,
                  "Without --dev/--dev-split: each model holds out this fraction (its own slice) and keeps its "
                  "best epoch on it (0: keep the last epoch)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.49));
  sub->add_flag("--quiet,-q", c.quiet, "No progress output");
}

}  // namespace

void add_train_command(CLI::App& app, TrainCommand& c) {
  add_training_options(app.add_subcommand("train", "Train a seq2seq model on utterance<TAB>logical-form lines"), c);
}

void add_tune_command(CLI::App& app, TuneCommand& c) {
  CLI::App* sub = app.add_subcommand(
      "tune", "Try training settings on a dev split within a time budget; write the best model and a table");
  add_training_options(sub, c.base);
  sub->add_option("--budget", c.budget, "Wall-clock budget: 600, 90s, 10m or 1h")->capture_default_str();
  sub->add_option("--table", c.table, "Table of the trials, TSV (default: the --out path + .tune.tsv)");
  sub->add_option("--max-ensemble", c.max_ensemble, "The final model averages up to this many models")
      ->capture_default_str()
      ->check(CLI::Range(1, nn::TrainOptions::kMaxEnsemble));
}

void add_eval_command(CLI::App& app, EvalCommand& c) {
  CLI::App* sub = app.add_subcommand("eval", "Exact match of a model on an utterance<TAB>LF corpus");
  sub->add_option("input", c.input, "Corpus to evaluate")->required();
  sub->add_option("--corrections", c.corrections, "Label corrections applied to the corpus");
  cli::add_decoding_options(*sub, c.decoding);
  sub->add_option("--max-length", c.max_length, "Longest decoded output (0: 10 per source token, 100 to 1000)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--length-normalization", c.length_normalization,
                  "Rank beam hypotheses by log-probability / tokens^A (0: by probability; 1: by the mean per "
                  "token)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_flag("--errors", c.errors, "List every miss: utterance, gold, prediction");
  sub->add_option("--predictions", c.predictions, "Write one predicted LF per input line, in order");
  sub->add_option("--ensemble-with", c.ensemble_with,
                  "More models (same vocabularies and sizes) whose predictions are averaged with --model's");
  sub->add_flag("--no-word-map", c.no_word_map,
                "Decode the words the model does not know as unknown, not through its recorded WordNet map");
}

namespace {

struct TrainingData {
  std::vector<nn::TrainingPair> train;
  std::vector<nn::TrainingPair> dev;
  bool dev_is_split = false;  // dev came out of --train (--dev-split)
  bool robot_corpus = false;  // most targets are this robot's LFs: no output grammar, no spacing, no slots
  bool spaced = false;        // the targets' parentheses were spaced (space_parentheses)
  std::optional<bool> tidied;  // the utterances were tidied (tidy_utterances), lowercased or not
  std::optional<nn::RareWordSlots> slots;  // rare words were slotted in train and dev
  std::optional<nn::WordMap> word_map;     // dev words the training utterances lack were read through it
};

// What the model must know of how its training text was prepared, so eval prepares its own the same way.
std::string preparation_metadata(const TrainCommand& c, const TrainingData& data) {
  std::string meta;
  if (c.normalize_text) meta += std::string(kNormalizedMetadata) + "\n";
  if (data.spaced) meta += std::string(kSpacedMetadata) + "\n";
  if (data.tidied)
    meta += std::string(kTidyKey) + std::string(*data.tidied ? kTidyLowercase : kTidyKeepCase) + "\n";
  if (data.slots) meta += std::string(kRareWordSlotsKey) + std::to_string(data.slots->max_count) + "\n";
  if (data.slots && !data.slots->compound_joiner.empty())
    meta += std::string(kRareWordCompoundsKey) + data.slots->compound_joiner + "\n";
  if (data.slots && data.word_map) {
    meta += kPlainContextsKey;
    for (const std::string& word : data.slots->plain_contexts)
      meta += (word == *data.slots->plain_contexts.begin() ? "" : " ") + word;
    meta += "\n";
  }
  if (data.word_map) meta += data.word_map->to_metadata();
  return meta;
}

constexpr std::string_view kDebianWordNet = "/usr/share/wordnet";

// The word map of a corpus that is not the robot's (whose front end has its own word lists), built from the
// training pairs as the model will see them (slotted, where the corpus has slots: there it is used only where a
// value is seldom said, nn::RareWordSlots::read_through, since after "say" an unknown word is most likely a value
// to copy, "say fare", not a word to read as another, "say do"). nullopt when it is turned off, when WordNet is not
// installed (with a note) or when it maps nothing; `failed` when the WordNet files given cannot be read (reported).
std::optional<nn::WordMap> word_map_for(const TrainCommand& c, const std::vector<nn::TrainingPair>& train,
                                        bool& failed) {
  if (c.wordnet == "none") return std::nullopt;
  const std::string directory = c.wordnet.empty() ? std::string(kDebianWordNet) : c.wordnet;
  std::error_code ec;
  if (c.wordnet.empty() && !std::filesystem::exists(directory + "/index.noun", ec)) {
    if (!c.quiet)
      std::cerr << "nlbtc: note: no WordNet in " << directory
                << " (Debian: wordnet-base): words the training utterances lack stay unknown\n";
    return std::nullopt;
  }
  try {
    nn::WordMap map = nn::WordMap::from_wordnet(directory, train, c.min_frequency);
    if (!map.empty()) return map;
  } catch (const nn::WordNetError& e) {
    cli::report_error(e.what());
    failed = true;
  }
  return std::nullopt;
}

// --train (corrected), --dev or --dev-split, --also and --normalize-text;
// nullopt (reported) when a file cannot be read or nothing is left to train on.
std::optional<TrainingData> load_training_data(const TrainCommand& c) {
  std::optional<Corpus> train_corpus = load_corpus(c.train, c.corrections);
  if (!train_corpus) return std::nullopt;
  TrainingData d;
  d.train = to_pairs(*train_corpus);
  if (!c.dev.empty()) {
    std::optional<Corpus> dev_corpus = load_corpus(c.dev, c.dev_corrections);
    if (!dev_corpus) return std::nullopt;
    d.dev = to_pairs(*dev_corpus);
  } else if (c.dev_split > 0) {
    const eval::Split split = eval::dev_split(d.train.size(), c.dev_split, c.split_seed);
    std::vector<nn::TrainingPair> rest;
    for (const std::size_t i : split.dev) d.dev.push_back(d.train[i]);
    for (const std::size_t i : split.train) rest.push_back(d.train[i]);
    d.train = std::move(rest);
    d.dev_is_split = true;
  }
  for (const std::string& path : c.also) {
    std::optional<Corpus> extra = load_corpus(path, "");
    if (!extra) return std::nullopt;
    const std::vector<nn::TrainingPair> pairs = to_pairs(*extra);
    d.train.insert(d.train.end(), pairs.begin(), pairs.end());
  }
  if (c.normalize_text) {
    normalize_utterances(d.train);
    normalize_utterances(d.dev);
  }
  d.robot_corpus = is_robot_corpus(d.train);
  d.spaced = space_parentheses(d.train, d.dev, d.robot_corpus);
  if (!c.normalize_text) d.tidied = tidy_utterances(d.train, d.dev, d.robot_corpus);
  const int rare_count = c.rare_word_share <= 0 ? 0
                                               : std::max(1, static_cast<int>(c.rare_word_share *
                                                                              static_cast<double>(d.train.size())));
  if (!d.robot_corpus && (d.slots = nn::RareWordSlots::learn(d.train, rare_count)))
    for (nn::TrainingPair& pair : d.train) pair = d.slots->slot_training(pair);
  bool failed = false;
  if (!d.robot_corpus && (d.word_map = word_map_for(c, d.train, failed))) {
    // A dev word is read through the map as a test word is by eval: when the model's vocabulary will lack it,
    // and with slots only where a value is seldom said.
    if (d.slots) {
      for (nn::TrainingPair& pair : d.dev) pair.source = d.slots->read_through(*d.word_map, pair.source);
    } else {
      std::vector<std::vector<std::string>> sources;
      for (const nn::TrainingPair& pair : d.train) sources.push_back(nn::tokenize(pair.source));
      const nn::Vocabulary vocabulary = nn::Vocabulary::build(sources, c.min_frequency);
      const auto is_unknown = [&](std::string_view w) { return !vocabulary.contains(w); };
      for (nn::TrainingPair& pair : d.dev) pair.source = d.word_map->map_unknown(pair.source, is_unknown);
    }
  }
  if (failed) return std::nullopt;
  if (d.slots)
    for (nn::TrainingPair& pair : d.dev) pair = d.slots->slot_unknown(pair);
  if (d.train.empty()) {
    cli::report_error(c.train + ": no usable training examples");
    return std::nullopt;
  }
  return d;
}

nn::TrainOptions train_options(const TrainCommand& c) {
  nn::TrainOptions o;
  o.model.hidden = c.hidden;
  o.model.layers = c.layers;
  o.model.embedding = c.embedding;
  o.model.bidirectional = c.bidirectional;
  o.model.cell = c.cell == "lstm" ? nn::Cell::lstm : nn::Cell::gru;
  o.model.input_feeding = c.input_feeding;
  o.model.copy = c.copy;
  o.epochs = c.epochs;
  o.batch_size = c.batch;
  o.learning_rate = c.lr;
  o.learning_rate_decay = c.lr_decay;
  o.rmsprop_alpha = c.rmsprop_alpha;
  o.clip_norm = c.clip;
  o.dropout = c.dropout;
  o.embedding_dropout = c.embedding_dropout;
  o.bucket_by_length = !c.no_bucketing;
  o.init_scale = c.init_scale;
  o.min_frequency = c.min_frequency;
  o.unk_rate = c.unk_rate;
  o.unk_max_count = c.unk_max_count;
  o.average_decay = c.average_decay;
  o.label_smoothing = c.label_smoothing;
  o.seed = c.seed;
  o.threads = c.threads;
  o.eval_every = c.eval_every;
  o.max_output_length = c.max_length;
  o.ensemble = c.ensemble;
  o.auto_dev = c.auto_dev;
  return o;
}

// The trained model, or nullopt (reported) for options the trainer refuses.
std::optional<nn::Model> train_model(const std::vector<nn::TrainingPair>& train,
                                     const std::vector<nn::TrainingPair>& dev, const nn::TrainOptions& o,
                                     ProgressReporter& reporter) {
  try {
    return nn::train(train, dev, o, [&](const nn::TrainingProgress& p) { reporter(p); });
  } catch (const std::invalid_argument& e) {
    cli::report_error(e.what());
    return std::nullopt;
  }
}

bool save_model(const nn::Model& model, const std::string& path) {
  try {
    model.save(path);
    return true;
  } catch (const nn::ModelError& e) {
    cli::report_error(e.what());
    return false;
  }
}

}  // namespace

int run_train(const TrainCommand& c) {
  std::optional<TrainingData> data = load_training_data(c);
  if (!data) return kExitUsage;
  const std::optional<nn::OutputGrammar> grammar = output_grammar_of(data->train, data->robot_corpus);
  const Recombined recombined = recombined_for(data->train, grammar, c);
  const std::vector<nn::TrainingPair>& train = data->train;
  const std::vector<nn::TrainingPair>& dev = data->dev;
  nn::TrainOptions o = train_options(c);
  o.augmentation = recombined.augmentation();
  if (!c.quiet) {
    std::cerr << "nlbtc: training on " << train.size() + recombined.each_epoch() << " examples"
              << recombined.describe()
              << (dev.empty() ? "" : ", dev ")
              << (dev.empty() ? std::string() : std::to_string(dev.size())) << ", " << o.epochs << " epochs, "
              << o.threads << " threads";
    if (o.ensemble > 1) std::cerr << ", an ensemble of " << o.ensemble;
    if (dev.empty() && o.auto_dev > 0) std::cerr << ", automatic dev " << o.auto_dev;
    if (o.average_decay > 0) std::cerr << ", weights averaged (decay " << o.average_decay << ")";
    if (o.label_smoothing > 0) std::cerr << ", label smoothing " << o.label_smoothing;
    if (data->tidied)
      std::cerr << ", utterances tidied (punctuation split off" << (*data->tidied ? ", lowercased)" : ")");
    if (data->slots) {
      std::cerr << ", rare words as slots (" << data->slots->copied.size() + data->slots->once.size() << " words";
      if (!data->slots->compounds.empty())
        std::cerr << ", " << data->slots->compounds.size() << " values of several words"
                  << (data->slots->compound_joiner.empty()
                          ? std::string(": unknown words side by side stay apart")
                          : ": unknown words side by side are one, joined by " + data->slots->compound_joiner);
      std::cerr << ")";
    }
    if (data->word_map)
      std::cerr << ", unknown words read through WordNet (a map of "
                << data->word_map->inflections.size() + data->word_map->synonyms.size() << " words)";
    std::cerr << "\n";
  }
  const auto start = std::chrono::steady_clock::now();
  ProgressReporter reporter(c.quiet);
  std::optional<nn::Model> model = train_model(train, dev, o, reporter);
  if (!model) return kExitUsage;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  model->set_metadata(model->metadata() + preparation_metadata(c, *data));
  record_output_grammar(*model, grammar);
  recombined.record(*model);
  if (!save_model(*model, c.out)) return kExitUsage;
  if (!c.quiet) {
    char line[256];
    std::snprintf(line, sizeof line, "nlbtc: wrote %s (%zu parameters, vocabularies %d/%d) after %.1f s\n",
                  c.out.c_str(), model->parameters().size() * static_cast<std::size_t>(model->member_count()),
                  model->source_vocabulary().size(), model->target_vocabulary().size(), seconds);
    std::cerr << line;
  }
  return kExitOk;
}

int run_eval(const EvalCommand& c) {
  const std::string model_path = find_resource(kDefaultModel, c.decoding.model);
  std::optional<nn::Model> model;
  try {
    model.emplace(nn::Model::load(model_path));
    if (!c.ensemble_with.empty()) {
      std::vector<nn::Model> members;
      members.push_back(std::move(*model));
      for (const std::string& path : c.ensemble_with) members.push_back(nn::Model::load(path));
      model.emplace(nn::Model::ensemble(std::move(members)));
    }
  } catch (const nn::ModelError& e) {
    cli::report_error(e.what());
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    cli::report_error(std::string("--ensemble-with: ") + e.what());
    return kExitUsage;
  }
  std::optional<Corpus> corpus = load_corpus(c.input, c.corrections);
  if (!corpus) return kExitUsage;
  if (model_wants_spaced_forms(*model))
    for (Example& e : corpus->examples) e.logical_form = nn::spaced_parentheses(e.logical_form);

  CompilerOptions schema_only = cli::compiler_options(c.decoding);
  schema_only.load_model = false;
  const std::optional<Compiler> compiler = cli::load_compiler(schema_only);
  if (!compiler) return kExitUsage;
  const Schema* schema = &compiler->schema();

  nn::DecodeOptions options;
  options.beam_size = c.decoding.beam;
  options.max_length = c.max_length;
  options.length_normalization = c.length_normalization;
  // The constraint: the model's own output grammar when it has one; else the robot grammar and schema, but
  // only for a corpus in that language (no form of another corpus fits it, so it could only score 0).
  bool robot_constraint = false;
  std::optional<nn::OutputGrammar> grammar;
  // Slots are never learned from robot LFs (the front end anonymizes their values itself), so such a model
  // decodes another language.
  const std::optional<nn::RareWordSlots> slots = recorded_rare_word_slots(*model);
  const std::optional<nn::WordMap> word_map =
      c.no_word_map ? std::nullopt : nn::WordMap::from_metadata(model->metadata());
  if (c.decoding.constrained) {
    if ((grammar = recorded_output_grammar(*model))) {
      // per utterance: which constants it may and must use
    } else if (!slots && std::any_of(corpus->examples.begin(), corpus->examples.end(),
                           [&](const Example& e) { return eval::compiles_under(*schema, e.logical_form); })) {
      robot_constraint = true;
    } else {
      std::cerr << "nlbtc: note: no form of " << c.input
                << " is a robot LF and the model records no output grammar of its own: decoding unconstrained\n";
    }
  }
  const bool normalize = model_wants_normalized_text(*model);
  const std::optional<bool> tidy = recorded_tidying(*model);
  const auto unknown_to_model = [&](std::string_view w) { return !model->source_vocabulary().contains(w); };
  const eval::DecodeFn decode = [&](const std::string& text) {
    std::string utterance = normalize ? text::normalize_anonymized(text)
                            : tidy    ? nn::tidied_utterance(text, *tidy)
                                      : text;
    if (word_map && !slots) utterance = word_map->map_unknown(utterance, unknown_to_model);
    if (robot_constraint)
      return frontend::decode_anonymized(utterance, anonymized_context(utterance), *model, *schema,
                                         frontend::Options{c.decoding.beam, c.max_length, true});
    if (!slots)
      return grammar ? translate_under(*model, *grammar, utterance, options) : model->translate(utterance, options);
    const nn::RareWordSlots::Slotted slotted =
        slots->slot_unknown(word_map ? slots->read_through(*word_map, utterance) : utterance);
    return nn::RareWordSlots::restore(grammar ? translate_under(*model, *grammar, slotted.text, options)
                                              : model->translate(slotted.text, options),
                                      slotted.words);
  };
  const eval::ExactMatchReport report = eval::exact_match(*corpus, *schema, decode, c.errors);
  std::cout << eval::format_exact_match(report);

  if (!c.predictions.empty()) {
    // One line per line of the input, so predictions line up with it; lines
    // that held no usable example stay empty.
    int lines = 0;
    try {
      const std::string text = read_file(c.input);
      for (char ch : text) lines += ch == '\n';
      if (!text.empty() && text.back() != '\n') ++lines;
    } catch (const IoError&) {
    }
    try {
      write_file_atomically(c.predictions, eval::predictions_by_line(report, lines));
    } catch (const IoError& e) {
      cli::report_error(e.what());
      return kExitUsage;
    }
  }
  return kExitOk;
}

namespace {

// "600", "90s", "10m", "1h" -> seconds; nullopt for anything else.
std::optional<double> parse_budget(const std::string& text) {
  if (text.empty()) return std::nullopt;
  double unit = 1;
  std::string number = text;
  switch (text.back()) {
    case 's': unit = 1; number.pop_back(); break;
    case 'm': unit = 60; number.pop_back(); break;
    case 'h': unit = 3600; number.pop_back(); break;
    default: break;
  }
  if (number.empty() || number.find_first_not_of("0123456789.") != std::string::npos) return std::nullopt;
  try {
    const double value = std::stod(number) * unit;
    return value > 0 ? std::optional<double>(value) : std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// One setting to try: a name for the table and a change to the base options.
struct Trial {
  std::string settings;
  std::function<void(nn::TrainOptions&)> apply;
};

// In order of expected value per CPU minute (measured on dev splits of
// GeoQuery and of the robot corpus: the model size and the two dropouts move
// exact match most; the base settings first so there is always a baseline).
std::vector<Trial> tune_trials() {
  return {
      {"(base settings)", [](nn::TrainOptions&) {}},
      {"--dropout 0.3", [](nn::TrainOptions& o) { o.dropout = 0.3; }},
      {"--embedding-dropout 0.2", [](nn::TrainOptions& o) { o.embedding_dropout = 0.2; }},
      {"--hidden 300 --embedding 300", [](nn::TrainOptions& o) { o.model.hidden = o.model.embedding = 300; }},
      {"--epochs 60", [](nn::TrainOptions& o) { o.epochs = 60; }},
      {"--lr 0.005", [](nn::TrainOptions& o) { o.learning_rate = 0.005; }},
      {"--hidden 128 --embedding 128", [](nn::TrainOptions& o) { o.model.hidden = o.model.embedding = 128; }},
      {"--layers 2", [](nn::TrainOptions& o) { o.model.layers = 2; }},
      {"--unidirectional", [](nn::TrainOptions& o) { o.model.bidirectional = false; }},
      // Measured level or behind on average (README), but ahead where they apply: copying on a corpus whose
      // outputs repeat its input's values, unknown-word dropout for single models. A corpus decides.
      {"--copy", [](nn::TrainOptions& o) { o.model.copy = true; }},
      {"--unk-rate 0.5", [](nn::TrainOptions& o) { o.unk_rate = 0.5; }},
      // Polyak averaging of the weights (an average, not the last weights, is kept); a corpus decides.
      {"--average-decay 0.998", [](nn::TrainOptions& o) { o.average_decay = 0.998; }},
  };
}

// Rough training cost relative to the base settings: epochs x (layers x size^2 x gate blocks).
double relative_cost(const nn::TrainOptions& o, const nn::TrainOptions& base) {
  auto cost = [](const nn::TrainOptions& x) {
    const double h = x.model.hidden, e = x.model.embedding;
    const double gates = x.model.cell == nn::Cell::lstm ? 4.0 / 3.0 : 1.0;  // an LSTM has 4 gate blocks, a GRU 3
    return static_cast<double>(x.epochs) * x.model.layers * (h * h + h * e) * x.ensemble * gates;
  };
  return cost(o) / std::max(1.0, cost(base));
}

std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f%%", 100.0 * fraction);
  return buffer;
}

}  // namespace

int run_tune(const TuneCommand& c) {
  const std::optional<double> budget = parse_budget(c.budget);
  if (!budget) {
    cli::report_error("--budget: expected seconds (600, 90s), minutes (10m) or hours (1h), found '" + c.budget + "'");
    return kExitUsage;
  }
  TrainCommand command = c.base;
  if (command.dev.empty() && command.dev_split <= 0) command.dev_split = 0.1;
  std::optional<TrainingData> data = load_training_data(command);
  if (!data) return kExitUsage;
  if (data->dev.empty()) {
    cli::report_error(command.train + ": too few examples for a dev split");
    return kExitUsage;
  }
  // The final model learns from the dev split too.
  std::vector<nn::TrainingPair> everything = data->train;
  if (data->dev_is_split) everything.insert(everything.end(), data->dev.begin(), data->dev.end());
  const std::string table_path = c.table.empty() ? command.out + ".tune.tsv" : c.table;

  nn::TrainOptions base = train_options(command);
  base.ensemble = 1;  // trials are single models; the final one may be an ensemble
  base.auto_dev = 0;
  const std::vector<Trial> trials = tune_trials();
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  std::cerr << "nlbtc tune: " << data->train.size() << " training and " << data->dev.size() << " dev examples, "
            << trials.size() << " settings to try, budget " << format_duration(*budget) << "\n";

  struct Row {
    std::string settings;
    std::optional<double> dev;
    double seconds = 0;
    std::string note;
  };
  std::vector<Row> rows;
  double base_seconds = 0;  // a base model's time (the probe's, then the first trial's): what the others are estimated from
  std::optional<std::size_t> best;
  std::vector<nn::TrainOptions> tried;
  const double full_ratio = static_cast<double>(everything.size()) / static_cast<double>(data->train.size());
  // A corpus with an output grammar is scored as `nlbtc eval` will score the final model: under it.
  const std::optional<nn::OutputGrammar> trial_grammar = output_grammar_of(data->train, data->robot_corpus);
  const Recombined trial_recombined = recombined_for(data->train, trial_grammar, command);
  // One epoch of the base settings tells what a trial costs before one is spent. A budget that cannot hold
  // two trials and the final ensemble goes to the final ensemble alone: a lone trial has nothing to beat, so
  // it could not change the final model's settings.
  {
    nn::TrainOptions probe = base;
    probe.epochs = std::min(base.epochs, 1);
    probe.augmentation = trial_recombined.augmentation();
    ProgressReporter silent(true, false);
    const auto probe_start = clock::now();
    if (!train_model(data->train, {}, probe, silent)) return kExitUsage;
    base_seconds = std::chrono::duration<double>(clock::now() - probe_start).count() * std::max(1, base.epochs);
  }
  const bool try_settings = elapsed() + base_seconds * (2 + full_ratio * c.max_ensemble) <= *budget;
  if (!try_settings) {
    std::cerr << "nlbtc tune: a model takes about " << format_duration(base_seconds)
              << ": the budget holds the final ensemble, not two trials before it\n";
    for (const Trial& trial : trials) rows.push_back({trial.settings, std::nullopt, 0, "not tried: over budget"});
    best = 0;
    tried.push_back(base);
  }
  for (std::size_t t = 0; try_settings && t < trials.size(); ++t) {
    nn::TrainOptions o = base;
    trials[t].apply(o);
    tried.push_back(o);
    // Leave room for the final model of the best settings so far as a whole ensemble (--max-ensemble): on
    // GeoQuery's CV an ensemble of 3 is 4 points ahead of its single members, while a trial's lead on a
    // dev split of a few dozen pairs is a pair or two (README), so the ensemble comes before more trials.
    const double final_estimate =
        base_seconds * full_ratio * (best ? relative_cost(tried[*best], base) : 1.0) * c.max_ensemble;
    const double estimate = base_seconds * relative_cost(o, base);
    // A trial the trainer refuses with these base settings (--copy with --label-smoothing) is skipped; the base
    // settings themselves were checked before any trial.
    if (const std::optional<std::string> why = nn::refusal(o); t > 0 && why) {
      rows.push_back({trials[t].settings, std::nullopt, 0, "not tried: " + *why});
      continue;
    }
    if (t > 0 && elapsed() + estimate + final_estimate > *budget) {
      rows.push_back({trials[t].settings, std::nullopt, 0, "not tried: over budget"});
      continue;
    }
    char line[256];
    std::snprintf(line, sizeof line, "nlbtc tune: trial %zu/%zu  %s  (elapsed %s)\n", t + 1, trials.size(),
                  trials[t].settings.c_str(), format_duration(elapsed()).c_str());
    std::cerr << line;
    const auto trial_start = clock::now();
    ProgressReporter reporter(command.quiet, false);
    // No dev set given to the trainer: the trial is scored on its last epoch, as the final model will be.
    o.augmentation = trial_recombined.augmentation();
    std::optional<nn::Model> model = train_model(data->train, {}, o, reporter);
    if (!model) return kExitUsage;
    const double seconds = std::chrono::duration<double>(clock::now() - trial_start).count();
    if (t == 0) base_seconds = seconds;
    const double score = trial_grammar ? dev_exact_match(*model, *trial_grammar, data->dev, o.max_output_length)
                                       : nn::exact_match(*model, data->dev, o.max_output_length);
    if (!best || score > *rows[*best].dev) best = rows.size();
    rows.push_back({trials[t].settings, score, seconds, ""});
    std::snprintf(line, sizeof line, "nlbtc tune: trial %zu/%zu  dev exact match %s in %s  (best %s: %s)\n", t + 1,
                  trials.size(), percent(score).c_str(), format_duration(seconds).c_str(),
                  percent(*rows[*best].dev).c_str(), rows[*best].settings.c_str());
    std::cerr << line;
  }

  // The final model: the best settings on every example, as large an
  // ensemble as the rest of the budget allows.
  nn::TrainOptions final_options = tried[*best];
  const double one = base_seconds * full_ratio * relative_cost(final_options, base);
  final_options.ensemble = 1;
  while (final_options.ensemble < c.max_ensemble && elapsed() + one * (final_options.ensemble + 1) <= *budget)
    ++final_options.ensemble;
  rows[*best].note = std::string(rows[*best].dev ? "best; " : "not tried: over budget; ") + "final model: all " +
                     std::to_string(everything.size()) + " examples" +
                     (final_options.ensemble > 1 ? ", an ensemble of " + std::to_string(final_options.ensemble) : "");
  std::cerr << "nlbtc tune: training the final model (" << rows[*best].settings << ", " << everything.size()
            << " examples, ensemble " << final_options.ensemble << ")\n";
  ProgressReporter reporter(command.quiet, false);
  const std::optional<nn::OutputGrammar> grammar = output_grammar_of(everything, data->robot_corpus);
  const Recombined recombined = recombined_for(everything, grammar, command);
  final_options.augmentation = recombined.augmentation();
  std::optional<nn::Model> model = train_model(everything, {}, final_options, reporter);
  if (!model) return kExitUsage;
  model->set_metadata(model->metadata() + "tuned=" + rows[*best].settings + "\n" + preparation_metadata(command, *data));
  record_output_grammar(*model, grammar);
  recombined.record(*model);
  if (!save_model(*model, command.out)) return kExitUsage;

  std::string table = "trial\tsettings\tdev_exact_match\tseconds\tnote\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", rows[i].seconds);
    table += std::to_string(i + 1) + "\t" + rows[i].settings + "\t" + (rows[i].dev ? percent(*rows[i].dev) : "-") +
             "\t" + (rows[i].dev ? seconds : "-") + "\t" + rows[i].note + "\n";
  }
  try {
    write_file_atomically(table_path, table);
  } catch (const IoError& e) {
    cli::report_error(e.what());
    return kExitUsage;
  }
  std::cout << table;
  std::cerr << "nlbtc tune: wrote " << command.out << " and " << table_path << " after "
            << format_duration(elapsed()) << "\n";
  return kExitOk;
}

}  // namespace nlbtc
