#include "train_eval.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include "nlbtc/dataset.hpp"
#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/text.hpp"
#include "nlbtc/nn.hpp"
#include "nlbtc/source.hpp"
#ifdef NLBTC_HAVE_BACKEND
#include "nlbtc/parser.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/sema.hpp"
#endif

namespace nlbtc {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;

// A corpus with its corrections applied; diagnostics (malformed lines with
// their line numbers, correction mismatches) go to stderr. nullopt when a
// file cannot be read.
// The file as a SourceFile, or nullopt (reported) when it cannot be read.
std::optional<SourceFile> read_source(const std::string& path) {
  try {
    return SourceFile(path, read_file(path));
  } catch (const IoError& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return std::nullopt;
  }
}

std::optional<Corpus> load_corpus(const std::string& path, const std::string& corrections_path) {
  const std::optional<SourceFile> source = read_source(path);
  if (!source) return std::nullopt;
  DiagnosticList diagnostics;
  Corpus corpus = read_corpus(*source, diagnostics);
  std::cerr << render_all(diagnostics, *source);
  if (!corrections_path.empty()) {
    const std::optional<SourceFile> corrections_source = read_source(corrections_path);
    if (!corrections_source) return std::nullopt;
    DiagnosticList correction_diagnostics;
    const std::vector<Correction> corrections = read_corrections(*corrections_source, correction_diagnostics);
    const int applied = apply_corrections(corpus, corrections, *corrections_source, correction_diagnostics);
    std::cerr << render_all(correction_diagnostics, *corrections_source);
    std::cerr << "nlbtc: " << corrections_path << ": applied " << applied << " of " << corrections.size()
              << " corrections to " << path << "\n";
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

std::string percent(std::size_t hits, std::size_t total) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%zu/%zu = %.1f%%", hits, total,
                total == 0 ? 0.0 : 100.0 * static_cast<double>(hits) / static_cast<double>(total));
  return buffer;
}

// A live bar on a terminal (redrawn in place, at most ~10 times a second),
// one line per epoch otherwise (logs, CI).
class ProgressReporter {
 public:
  explicit ProgressReporter(bool quiet) : quiet_(quiet), live_(!quiet && ::isatty(STDERR_FILENO) == 1) {}

  void operator()(const nn::TrainingProgress& p) {
    if (quiet_) return;
    const double done = (static_cast<double>(p.epoch - 1) * p.batches + p.batch) /
                        std::max(1.0, static_cast<double>(p.epochs) * p.batches);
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
      std::snprintf(line, sizeof line, "\repoch %d/%d [%s] batch %d/%d  loss %.4f  %.0f tok/s  ETA %s\033[K",
                    p.epoch, p.epochs, bar.c_str(), p.batch, p.batches, p.loss, p.tokens_per_second,
                    format_duration(eta).c_str());
      std::cerr << line << std::flush;
      return;
    }
    if (!p.epoch_done) return;
    char line[256];
    std::snprintf(line, sizeof line, "%sepoch %d/%d  loss %.4f  lr %.5f  %.0f tok/s  elapsed %s  ETA %s",
                  live_ ? "\r\033[K" : "", p.epoch, p.epochs, p.loss, p.learning_rate, p.tokens_per_second,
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
  std::chrono::steady_clock::time_point last_draw_{};
};

// Number of actions of a gold LF: the children of its top-level seq (1 for
// anything else), for the breakdown; corpus-agnostic.
int action_count(const std::string& lf) {
  const std::vector<std::string> tokens = nn::tokenize(lf);
  if (tokens.size() < 2 || tokens[0] != "(" || tokens[1] != "seq") return 1;
  int depth = 0, children = 0;
  for (const std::string& t : tokens) {
    if (t == "(") {
      if (depth == 1) ++children;
      ++depth;
    } else if (t == ")") {
      --depth;
    }
  }
  return std::max(1, children);
}

// Gold length bucket for corpora that are not robot LFs: "1-10", "11-20", ...
int length_bucket(const std::string& lf) { return static_cast<int>((nn::tokenize(lf).size() + 9) / 10); }

std::string normalized(const std::string& text) {
  std::string out;
  for (const std::string& t : nn::tokenize(text)) out += (out.empty() ? "" : " ") + t;
  return out;
}

}  // namespace

void add_train_command(CLI::App& app, TrainCommand& c) {
  CLI::App* sub = app.add_subcommand("train", "Train a seq2seq model on utterance<TAB>logical-form lines");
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
  sub->add_option("--layers", c.layers, "Stacked GRU layers in the encoder and in the decoder")
      ->capture_default_str()
      ->check(CLI::Range(1, nn::Hyperparameters::kMaxLayers));
  sub->add_option("--embedding", c.embedding, "Token embedding size")->capture_default_str();
  sub->add_flag("--bidirectional,!--unidirectional", c.bidirectional,
                "Bidirectional encoder (the default) or a unidirectional one");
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
  sub->add_option("--seed", c.seed, "Random seed (initialization, shuffling, dropout)")->capture_default_str();
  sub->add_option("--threads", c.threads, "Worker threads (results depend on seed and thread count)")
      ->capture_default_str();
  sub->add_option("--eval-every", c.eval_every, "Epochs between dev evaluations")->capture_default_str();
  sub->add_option("--max-length", c.max_length,
                  "Longest decoded output during dev evaluation (0: 10 per source token, 100 to 1000)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--quiet,-q", c.quiet, "No progress output");
}

void add_eval_command(CLI::App& app, EvalCommand& c) {
  CLI::App* sub = app.add_subcommand("eval", "Exact match of a model on an utterance<TAB>LF corpus");
  sub->add_option("input", c.input, "Corpus to evaluate")->required();
  sub->add_option("--model,-m", c.model, "Model file (default: the shipped model/robot.nlbtc)");
  sub->add_option("--corrections", c.corrections, "Label corrections applied to the corpus");
  sub->add_option("--schema", c.schema, "Action schema for the compile check (default: data/schema/robot.xml)");
  sub->add_option("--beam", c.beam, "Beam width (1: greedy)")->capture_default_str()->check(CLI::Range(1, 100));
  sub->add_option("--max-length", c.max_length, "Longest decoded output (0: 10 per source token, 100 to 1000)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--errors", c.errors, "List every miss: utterance, gold, prediction");
  sub->add_option("--predictions", c.predictions, "Write one predicted LF per input line, in order");
  sub->add_flag("--constrained", c.constrained, "Decode under the LF grammar and schema constraint");
}

int run_train(const TrainCommand& c) {
  std::optional<Corpus> train_corpus = load_corpus(c.train, c.corrections);
  if (!train_corpus) return kExitUsage;
  std::vector<nn::TrainingPair> train = to_pairs(*train_corpus);
  std::vector<nn::TrainingPair> dev;
  if (!c.dev.empty()) {
    std::optional<Corpus> dev_corpus = load_corpus(c.dev, c.dev_corrections);
    if (!dev_corpus) return kExitUsage;
    dev = to_pairs(*dev_corpus);
  } else if (c.dev_split > 0) {
    // A seeded shuffle, then the first fraction is dev: the split is reproducible and independent of --seed.
    std::mt19937_64 rng(c.split_seed);
    std::vector<std::size_t> order(train.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    for (std::size_t i = order.size(); i > 1; --i) {
      const std::uint64_t limit = UINT64_MAX - UINT64_MAX % i;
      std::uint64_t x;
      do x = rng(); while (x >= limit);
      std::swap(order[i - 1], order[x % i]);
    }
    const std::size_t dev_size = static_cast<std::size_t>(std::llround(c.dev_split * static_cast<double>(train.size())));
    std::vector<nn::TrainingPair> rest;
    for (std::size_t i = 0; i < order.size(); ++i) (i < dev_size ? dev : rest).push_back(train[order[i]]);
    train = std::move(rest);
  }
  for (const std::string& path : c.also) {
    std::optional<Corpus> extra = load_corpus(path, "");
    if (!extra) return kExitUsage;
    const std::vector<nn::TrainingPair> pairs = to_pairs(*extra);
    train.insert(train.end(), pairs.begin(), pairs.end());
  }
  if (c.normalize_text) {
    normalize_utterances(train);
    normalize_utterances(dev);
  }
  if (train.empty()) {
    std::cerr << "nlbtc: error: " << c.train << ": no usable training examples\n";
    return kExitUsage;
  }

  nn::TrainOptions o;
  o.model.hidden = c.hidden;
  o.model.layers = c.layers;
  o.model.embedding = c.embedding;
  o.model.bidirectional = c.bidirectional;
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
  o.seed = c.seed;
  o.threads = c.threads;
  o.eval_every = c.eval_every;
  o.max_output_length = c.max_length;
  if (!c.quiet) {
    std::cerr << "nlbtc: training on " << train.size() << " examples" << (dev.empty() ? "" : ", dev ")
              << (dev.empty() ? std::string() : std::to_string(dev.size())) << ", " << o.epochs << " epochs, "
              << o.threads << " threads\n";
  }
  const auto start = std::chrono::steady_clock::now();
  ProgressReporter reporter(c.quiet);
  std::optional<nn::Model> model;
  try {
    model.emplace(nn::train(train, dev, o, [&](const nn::TrainingProgress& p) { reporter(p); }));
  } catch (const std::invalid_argument& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return kExitUsage;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (c.normalize_text) model->set_metadata(model->metadata() + kNormalizedMetadata + "\n");
  try {
    model->save(c.out);
  } catch (const nn::ModelError& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (!c.quiet) {
    char line[256];
    std::snprintf(line, sizeof line, "nlbtc: wrote %s (%zu parameters, vocabularies %d/%d) after %.1f s\n",
                  c.out.c_str(), model->parameters().size(), model->source_vocabulary().size(),
                  model->target_vocabulary().size(), seconds);
    std::cerr << line;
  }
  return kExitOk;
}

int run_eval(const EvalCommand& c) {
  const std::string model_path = c.model.empty() ? std::string(NLBTC_SOURCE_DIR) + "/model/robot.nlbtc" : c.model;
  std::optional<nn::Model> model;
  try {
    model.emplace(nn::Model::load(model_path));
  } catch (const nn::ModelError& e) {
    std::cerr << "nlbtc: error: " << e.what() << "\n";
    return kExitUsage;
  }
  std::optional<Corpus> corpus = load_corpus(c.input, c.corrections);
  if (!corpus) return kExitUsage;

#ifdef NLBTC_HAVE_BACKEND
  const std::string schema_path =
      c.schema.empty() ? std::string(NLBTC_SOURCE_DIR) + "/data/schema/robot.xml" : c.schema;
  const std::optional<SourceFile> schema_source = read_source(schema_path);
  if (!schema_source) return kExitUsage;
  DiagnosticList schema_diagnostics;
  const std::optional<Schema> schema = load_schema(*schema_source, schema_diagnostics);
  std::cerr << render_all(schema_diagnostics, *schema_source);
  if (!schema) return kExitUsage;
#endif

  nn::DecodeOptions options;
  options.beam_size = c.beam;
  options.max_length = c.max_length;
  std::size_t hits = 0, compiles = 0, gold_compiles = 0;
  std::map<int, std::pair<std::size_t, std::size_t>> by_actions;  // actions -> (hits, total)
  std::map<int, std::pair<std::size_t, std::size_t>> by_length;   // gold length / 10 -> (hits, total)
  std::map<int, std::string> predictions;                          // file line -> prediction
  std::ostringstream errors;
  const bool normalize = model_wants_normalized_text(*model);
  for (const Example& e : corpus->examples) {
    const std::string utterance = normalize ? text::normalize_anonymized(e.utterance) : e.utterance;
#ifdef NLBTC_HAVE_BACKEND
    const std::string predicted =
        c.constrained ? frontend::decode_anonymized(utterance, anonymized_context(utterance), *model, *schema,
                                                   frontend::Options{c.beam, c.max_length, true})
                      : model->translate(utterance, options);
#else
    const std::string predicted = model->translate(utterance, options);
#endif
    const std::string gold = normalized(e.logical_form);
    const bool hit = predicted == gold;
    hits += hit;
    auto& bucket = by_actions[action_count(gold)];
    bucket.first += hit;
    ++bucket.second;
    auto& length = by_length[length_bucket(gold)];
    length.first += hit;
    ++length.second;
    predictions[e.line] = predicted;
#ifdef NLBTC_HAVE_BACKEND
    auto compiles_under_schema = [&](const std::string& lf) {
      if (lf.empty()) return false;
      SourceFile lf_source(c.input + ":" + std::to_string(e.line), lf);
      DiagnosticList lf_diagnostics;
      const ast::Program program = parse_lf(lf_source, lf_diagnostics);
      if (!lf_diagnostics.has_errors()) validate(program, *schema, lf_diagnostics);
      return !lf_diagnostics.has_errors();
    };
    compiles += compiles_under_schema(predicted);
    gold_compiles += compiles_under_schema(gold);
#endif
    if (!hit && c.errors) {
      errors << c.input << ":" << e.line << ": miss\n  utterance: " << e.utterance << "\n  gold:      " << gold
             << "\n  predicted: " << predicted << "\n";
    }
  }
  const std::size_t total = corpus->examples.size();
  std::cout << errors.str();
  std::cout << "exact match: " << percent(hits, total) << "\n";
  // A corpus in another meaning language (GeoQuery, ATIS, ...) has no
  // actions and nothing to compile: its breakdown is by gold length instead.
  bool robot_corpus = true;
#ifdef NLBTC_HAVE_BACKEND
  robot_corpus = gold_compiles > 0;
  if (robot_corpus)
    std::cout << "compiles under the schema: " << percent(compiles, total) << "\n";
  else
    std::cout << "compiles under the schema: not applicable (no gold form of this corpus is a robot LF)\n";
#else
  std::cout << "compiles under the schema: not checked (built without the LF parser and validator)\n";
#endif
  if (robot_corpus) {
    std::cout << "by number of actions:\n";
    for (const auto& [actions, counts] : by_actions)
      std::cout << "  " << actions << (actions == 1 ? " action:  " : " actions: ")
                << percent(counts.first, counts.second) << "\n";
  } else {
    std::cout << "by gold length:\n";
    for (const auto& [bucket, counts] : by_length)
      std::cout << "  " << (bucket == 0 ? 0 : bucket * 10 - 9) << "-" << bucket * 10 << " tokens: "
                << percent(counts.first, counts.second) << "\n";
  }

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
    std::string out;
    for (int line = 1; line <= lines; ++line) {
      const auto it = predictions.find(line);
      if (it != predictions.end()) out += it->second;
      out += '\n';
    }
    try {
      write_file_atomically(c.predictions, out);
    } catch (const IoError& e) {
      std::cerr << "nlbtc: error: " << e.what() << "\n";
      return kExitUsage;
    }
  }
  return kExitOk;
}

}  // namespace nlbtc
