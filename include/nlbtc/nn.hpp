// The neural front end: a GRU (or LSTM) encoder-decoder with dot attention (Dong &
// Lapata 2016) that maps an anonymized utterance to a logical form, its
// trainer, beam search with an optional constraint, and the model file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace nlbtc::nn {

// Every failure to load or save a model; what() reads "PATH: reason".
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Splits on runs of ASCII whitespace.
std::vector<std::string> tokenize(std::string_view text);
// The form with every "(" and ")" a token of its own and one space between
// tokens: "(find (at $1 l0))" -> "( find ( at $1 l0 ) )". A corpus that writes
// its s-expressions without spaces is then learned as s-expressions (an output
// grammar, recombination) rather than as tokens like "(find" and "l0))".
std::string spaced_parentheses(std::string_view form);
// An utterance as people write it, made into words as a corpus's forms use them: the punctuation at either end
// of a word (. , ; : ! ? and double quotes) a token of its own, so "galley." is the word "galley" that
// "( goto galley )" repeats, then one space between tokens; with `lowercase`, ASCII letters lowercased ("Go" is
// "go"). Punctuation inside a word stays ("2.5", "e.g", "robot's").
std::string tidied_utterance(std::string_view utterance, bool lowercase);

// Token <-> id. Ids 0..3 are always <pad>, <unk>, <s>, </s>.
class Vocabulary {
 public:
  static constexpr int kPad = 0, kUnknown = 1, kBegin = 2, kEnd = 3;

  Vocabulary();
  // Tokens seen at least `min_frequency` times, most frequent first (ties by
  // byte order), so the same corpus always gives the same ids.
  static Vocabulary build(std::span<const std::vector<std::string>> sentences, int min_frequency);
  // From a stored token list; throws std::invalid_argument unless it starts
  // with the four special tokens and has no duplicates.
  static Vocabulary from_tokens(std::vector<std::string> tokens);

  int id(std::string_view token) const;  // kUnknown when absent
  bool contains(std::string_view token) const;
  const std::string& token(int id) const;
  int size() const { return static_cast<int>(tokens_.size()); }
  const std::vector<std::string>& tokens() const { return tokens_; }

 private:
  std::vector<std::string> tokens_;
  std::map<std::string, int, std::less<>> ids_;
};

// The recurrent cell of every encoder and decoder layer.
enum class Cell { gru, lstm };

struct Hyperparameters {
  int embedding = 200;
  int hidden = 200;            // decoder state; each encoder direction gets hidden/2 when bidirectional
  // Chosen on a dev split of the robot corpus: 92% vs 19% exact match after 30 epochs.
  bool bidirectional = true;
  // Stacked recurrent layers in the encoder and in the decoder (the paper: 1).
  int layers = 1;
  static constexpr int kMaxLayers = 8;
  // GRU (the default) or LSTM, whose memory cell is carried like the state:
  // each decoder layer starts from its encoder layer's final state and cell.
  Cell cell = Cell::gru;
  // Input feeding (Luong et al. 2015): the first decoder layer also reads the
  // previous step's attentional vector, so attention informs what comes next.
  bool input_feeding = false;
  // A copy mechanism (pointer-generator, See et al. 2017): a gate mixes the
  // output softmax with the attention weights scattered onto the target
  // tokens equal to the source words, so a word the output repeats from the
  // input can be copied rather than generated.
  bool copy = false;
};

struct TrainingPair {
  std::string source;  // whitespace-tokenized utterance
  std::string target;  // whitespace-tokenized logical form
};

struct TrainOptions {
  Hyperparameters model;
  int epochs = 90;
  int batch_size = 20;
  double learning_rate = 0.01;
  double learning_rate_decay = 0.98;  // multiplied in after every epoch
  double rmsprop_alpha = 0.95;
  double rmsprop_epsilon = 1e-8;
  double clip_norm = 5.0;             // global gradient norm; <= 0 disables
  double dropout = 0.5;               // on the attentional layer, before the softmax (as the paper)
  double embedding_dropout = 0.0;     // on encoder and decoder input embeddings
  bool bucket_by_length = true;       // batches of similar target length (less padding)
  double init_scale = 0.08;           // parameters start uniform in [-s, s]
  int min_frequency = 1;
  // Unknown-word dropout: each occurrence of a source word seen at most
  // unk_max_count times in training becomes <unk> with probability unk_rate,
  // drawn again every epoch, so the <unk> embedding that unseen words map to
  // at test time is trained. The vocabulary keeps those words. 0: off.
  double unk_rate = 0.0;
  int unk_max_count = 1;
  // Polyak averaging: an exponential moving average of the weights with this
  // decay, updated after every batch (debiased, so the random start weighs
  // nothing); the average, not the last weights, is what a dev set scores and
  // what is kept. Its span is about 1 / (1 - decay) batches. 0: off.
  double average_decay = 0.0;
  // Label smoothing: the loss's target puts this share of its mass evenly on
  // every output token and the rest on the right one. 0: plain cross-entropy.
  double label_smoothing = 0.0;
  std::uint64_t seed = 1;
  int threads = 2;                    // data-parallel workers per batch
  int eval_every = 1;                 // epochs between dev evaluations (with a dev set)
  int max_output_length = 0;          // for dev decoding; 0: automatic (see DecodeOptions)
  // Members of an ensemble, trained one after the other with seeds seed,
  // seed + 1, ...; decoding averages their log-probabilities. 1: one model.
  int ensemble = 1;
  static constexpr int kMaxEnsemble = 16;
  // With no dev set: hold out this fraction of the training set (member k its
  // own slice) and keep each member's best epoch on it. 0: keep the last epoch.
  double auto_dev = 0.0;
  // Extra pairs (recombined ones, say) drawn afresh every epoch: each epoch
  // trains on the training set plus `per_epoch` pairs of `pool` taken without
  // replacement, so the network sees many more of them than an epoch's worth
  // at an epoch's cost. per_epoch 0, or the whole pool: all of them every
  // epoch. The pool is not owned: it must outlive train(). Its words join the
  // vocabularies.
  struct Augmentation {
    std::span<const TrainingPair> pool;
    std::size_t per_epoch = 0;
  } augmentation;
};

// Called after every batch and after every epoch (epoch_done).
struct TrainingProgress {
  int epoch = 0, epochs = 0;      // 1-based epoch
  int batch = 0, batches = 0;     // 1-based batch within the epoch
  bool epoch_done = false;
  double loss = 0;                // mean cross-entropy per target token so far this epoch
  double tokens_per_second = 0;   // target tokens this epoch / seconds
  double elapsed_seconds = 0;     // since training started
  double learning_rate = 0;
  std::optional<double> dev_exact_match;  // at evaluated epochs, in [0, 1]
  bool new_best = false;
  int member = 1, members = 1;    // 1-based ensemble member being trained
};
using ProgressFn = std::function<void(const TrainingProgress&)>;

// Decides which output ids may follow a hypothesis, keeping what it knows of
// each hypothesis in a State of its own, so no step re-reads a whole prefix
// (as grammar-constrained decoders keep a parser state per hypothesis). Beam
// search asks start() for the empty hypothesis's state and, for every
// extension it keeps, advance()s a clone() of the parent's state by the new id:
// a hypothesis that branches gets one copy per branch.
//
// allow(): `allowed` arrives sized to the output vocabulary and all zero; set
// allowed[id] = 1 for each permitted id (Vocabulary::kEnd to allow stopping).
// Everything else gets probability zero. A hypothesis with nothing allowed is
// dropped.
class Constraint {
 public:
  class State {
   public:
    virtual ~State() = default;
    virtual std::unique_ptr<State> clone() const = 0;
  };
  virtual ~Constraint() = default;
  virtual std::unique_ptr<State> start() const = 0;
  virtual void allow(const State& state, std::vector<std::uint8_t>& allowed) const = 0;
  virtual void advance(State& state, int id) const = 0;
};

// A constraint that only needs the prefix (output ids so far, without <s>):
// its state is the prefix itself. For tests and simple rules.
using ConstraintFn = std::function<void(std::span<const int> prefix, std::vector<std::uint8_t>& allowed)>;
std::shared_ptr<const Constraint> prefix_constraint(ConstraintFn allow);

struct DecodeOptions {
  int beam_size = 1;       // 1 is greedy search
  int n_best = 1;          // how many hypotheses to return (at most beam_size)
  // Output tokens, </s> not counted; decoding stops here. 0 (the default) is
  // automatic: kTokensPerSourceToken per source token, at least
  // kMinimumAutomaticLength, so a long command is not cut off by a fixed cap
  // (the robot corpus's forms reach 97 tokens, about 4 per word); at most
  // kMaximumAutomaticLength, so a pathological input (a 100,000-word line)
  // cannot make a hypothesis that never ends run for minutes.
  int max_length = 0;
  static constexpr int kTokensPerSourceToken = 10;
  static constexpr int kMinimumAutomaticLength = 100;
  static constexpr int kMaximumAutomaticLength = 1000;
  int length_limit(std::size_t source_tokens) const;
  // Beam search ranks complete hypotheses by log_prob / tokens^length_normalization
  // (tokens: those scored, </s> included), in [0, 1]. 0 ranks by probability
  // itself; 1 by the mean per token, which favours long forms (README: on
  // GeoQuery's cross-validation 0 was ahead of 1, on the robot sets level).
  double length_normalization = 0;
  std::shared_ptr<const Constraint> constraint;  // null: unconstrained
};

// The shape of a corpus's logical forms when they are s-expressions of the
// GeoQuery/ATIS kind, learned from its training targets: which tokens head an
// application "( head arg ... )" and with how many arguments of which kinds
// (variable, constant, application, lambda term) in each position, what a
// "( lambda $k ... )" holds after its variable (GeoQuery: a body; ATIS-style
// forms also a type, "( lambda $0 e body )"), whether variables are numbered in the order the
// lambdas introduce them and only used where bound. Its constraint() keeps
// every hypothesis a prefix of a form of that shape, so a model cannot end
// with an unbalanced ")", an argmax of one argument or an unbound variable.
class OutputGrammar {
 public:
  static constexpr std::uint8_t kVariable = 1, kConstant = 2, kApplication = 4, kLambdaTerm = 8;
  struct Head {
    int min_arity = -1, max_arity = 0;
    std::vector<std::uint8_t> argument_kinds;  // per position, a set of the kinds above
  };
  struct Rules {
    std::uint8_t top_kinds = 0;
    Head lambda;  // what follows a lambda's variable
    bool variables_in_order = true, variables_bound = true;
    std::map<std::string, Head, std::less<>> heads;
    std::set<std::string, std::less<>> constants;
    // Constants seen in a target whose source did not hold them (GeoQuery's co0, "the country"); any other
    // constant is only ever copied from the source, so the constraint allows it only when the source has it.
    std::set<std::string, std::less<>> free_constants;
    // Every constant of every training source reappears in its target: so must the decoded form's.
    bool covers_source = true;
  };

  // nullopt unless every target is one well-formed s-expression.
  static std::optional<OutputGrammar> learn(std::span<const TrainingPair> pairs);
  // One line of words (the model file keeps it in its metadata); nullopt if malformed.
  std::string to_string() const;
  static std::optional<OutputGrammar> parse(std::string_view text);
  // Over `target`'s ids; tokens the grammar does not know are never allowed. With the source tokens of the
  // utterance, constants follow free_constants and covers_source; without, any constant may appear anywhere.
  std::shared_ptr<const Constraint> constraint(const Vocabulary& target,
                                               std::span<const std::string> source = {}) const;
  const Rules& rules() const { return rules_; }

 private:
  Rules rules_;
};

// Data recombination (Jia & Liang 2016, AbsWholePhrases) for a corpus of
// s-expression forms with anonymized entities ("s0", "c1": a type in letters,
// numbered per utterance): up to `count` new pairs, each an example with one
// named entity replaced, in the utterance by a whole noun phrase taken from an
// example whose entire form denotes an entity of that type ("what is the
// largest state" -> "the largest state") and in the form by that example's
// form, variables and entities renumbered as the corpus numbers them. A
// phrase's type is learned: the entity type whose argument slots its kind of
// form (its head and the predicates on its lambda variable) shares most. Never
// a pair already in the corpus, nor a form longer than its longest. Empty for
// a corpus it does not apply to. The same pairs, seed and count give the same
// pairs on every platform.
std::vector<TrainingPair> recombine(std::span<const TrainingPair> pairs, std::size_t count, std::uint64_t seed);

struct WordMap;

// Rare words as numbered slots, for corpora whose forms repeat names and
// numbers read in the utterance ("go to the galley" -> "( goto galley )"). Such
// a value is said in few utterances, so it cannot be learned as a word, and at
// test time most values were never seen at all. As "rare0", "rare1" (numbered
// per utterance, in order of appearance) on both sides, the model learns where
// a value goes instead of which one it is, and the decoded form gets the words
// back. A word is slotted in a training pair when the pair's form repeats it
// and it is in at most max_count utterances and as many forms (the words that
// build forms, "move" or "say", are in many), or when it is in one utterance
// and at most one form (so that at test time a word the model does not know,
// value or not, is slotted as in training). Words already anonymized by the
// corpus ("s0", "c1": letters then digits) are never slotted.
//
// A value the forms write as one token of several words the utterance says in a row ("dock at the charging
// station" -> "( dock charging_station )", joined by "_" or "-") is one slot too, when it is in at most max_count
// forms. At test time nothing says which unknown words make one value, so the training set decides: when it has
// more such compounds than values said side by side as separate slots, a run of unknown words is one value,
// restored joined (compound_joiner); otherwise each unknown word is a value of its own.
struct RareWordSlots {
  static constexpr std::string_view kPrefix = "rare";
  int max_count = 0;
  std::set<std::string, std::less<>> copied;      // slotted where the form repeats them
  std::set<std::string, std::less<>> once;        // slotted wherever they are
  std::set<std::string, std::less<>> compounds;   // form tokens of several utterance words, slotted as one
  std::set<std::string, std::less<>> known_words; // the words the slotted training utterances still hold
  std::string compound_joiner;  // non-empty: a run of unknown words at test time is one value, joined by it
  // Words after which the slotted training utterances seldom (under one time in ten) say a value that the form
  // copies ("then", the start: kStart): an unknown word there ("fetch") is more likely worded otherwise than a
  // value (read_through).
  std::set<std::string, std::less<>> plain_contexts;
  static constexpr std::string_view kStart = "<s>";

  // The slots a training set calls for: nullopt when max_count <= 0, when no
  // form repeats a word it would slot (nothing to copy: GeoQuery and the robot
  // corpus, whose values are anonymized already), or when the corpus already
  // has a token spelled like a slot.
  static std::optional<RareWordSlots> learn(std::span<const TrainingPair> train, int max_count);
  // A training pair, slotted by the rule above.
  TrainingPair slot_training(const TrainingPair& pair) const;
  // A dev or test utterance or pair: the words the model does not know are slotted (known_words, or at test
  // time the model's source vocabulary, which holds the same words).
  bool is_unknown(std::string_view word) const;
  TrainingPair slot_unknown(const TrainingPair& pair) const;

  using IsSlotted = std::function<bool(std::string_view word)>;
  struct Slotted {
    std::string text;                // the utterance with its slotted words replaced
    std::vector<std::string> words;  // words[k] is what "rare<k>" stands for
  };
  // A test utterance: its unknown words slotted (runs of them as one, with a compound_joiner).
  Slotted slot_unknown(std::string_view utterance) const;
  // The utterance with each unknown word that follows a plain context read through the map ("fetch the winch"
  // -> "bring the winch"), the others left to be slotted as values ("say fare" stays: after "say" comes what to
  // say). Before slot_unknown.
  std::string read_through(const WordMap& map, std::string_view utterance) const;
  // With a joiner, a run of slotted words is one slot, which stands for them joined by it.
  static Slotted slot(std::string_view utterance, const IsSlotted& is_slotted, std::string_view joiner = {});
  // The pair's utterance slotted, and the form's tokens that are slotted words replaced.
  static TrainingPair slot(const TrainingPair& pair, const IsSlotted& is_slotted, std::string_view joiner = {});
  // The decoded form with its slots replaced by the words they stand for (a slot past the utterance's stays).
  static std::string restore(std::string_view form, std::span<const std::string> words);
  // Whether a token is spelled like a slot ("rare" then digits).
  static std::optional<std::size_t> slot_index(std::string_view token);
};

// Unknown words read as words of the training utterances, for utterances worded unlike the training set's
// ("states adjoining s0" where the corpus says "bordering"). Built at training time from WordNet's files
// (Debian wordnet-base) and the training pairs, and recorded in the model, so decoding needs no WordNet and
// gives the same output on every machine. An unknown word is read as the commonest training word that shares
// its lemma ("traversed" as "traverses"), else as one that is in a sense among its lemma's first three per part
// of speech ("adjoin" as "border"). Only words of three letters or more are mapped, onto words as long, never a
// comparative onto a superlative ("longer" is not "longest"), and only onto words that no training form repeats:
// a value the forms copy ("galley" in "( goto galley )") stands for itself, not for the value WordNet finds
// nearest.
struct WordMap {
  std::map<std::string, std::string, std::less<>> inflections;  // a lemma -> the training word of that lemma
  std::map<std::string, std::string, std::less<>> synonyms;     // a lemma -> a training word it shares a sense with

  // Throws WordNetError naming the file (and line) that is missing or malformed. `min_frequency`: a training
  // word counts as known when the model's vocabulary will hold it.
  static WordMap from_wordnet(const std::string& directory, std::span<const TrainingPair> train, int min_frequency);
  bool empty() const { return inflections.empty() && synonyms.empty(); }
  // The known word an unknown one is read as.
  std::optional<std::string> known_word_for(std::string_view word) const;
  // The utterance with every word the model lacks (is_unknown) replaced where the map has a known word for it.
  std::string map_unknown(std::string_view utterance, const std::function<bool(std::string_view)>& is_unknown) const;
  // Two metadata lines ("inflection_map=a>b c>d", "synonym_map=...") and back; nullopt when they are absent.
  std::string to_metadata() const;
  static std::optional<WordMap> from_metadata(std::string_view metadata);
};

class WordNetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Hypothesis {
  std::vector<int> tokens;  // output ids, without </s>
  double log_prob = 0;      // sum of token log-probabilities, </s> included when complete
  double score = 0;         // log_prob / scored tokens^DecodeOptions::length_normalization
  bool complete = false;    // false: cut off at max_length
};

class Model {
 public:
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  ~Model();

  // Throws ModelError ("PATH: truncated", "PATH: checksum mismatch — the file
  // is damaged", "PATH: not an nlbtc model (bad magic)", ...). Validates every
  // size before allocating.
  static Model load(const std::string& path);
  static Model from_bytes(std::string_view bytes, const std::string& name);
  // Atomic: a temporary file in the same directory, fsync, rename.
  void save(const std::string& path) const;
  std::string to_bytes() const;

  const Vocabulary& source_vocabulary() const;
  const Vocabulary& target_vocabulary() const;
  const Hyperparameters& hyperparameters() const;
  // Free-form "key=value" lines recorded by the trainer (seed, epochs, ...).
  const std::string& metadata() const;
  void set_metadata(std::string metadata);
  std::span<const float> parameters() const;  // of the first member

  // An ensemble of models trained on the same vocabularies with the same
  // hyperparameters (throws std::invalid_argument otherwise); the metadata is
  // the first model's. Members of members are flattened.
  static Model ensemble(std::vector<Model> members);
  int member_count() const;

  // Best first by score. Unknown source tokens map to <unk>. Thread-safe (const).
  std::vector<Hypothesis> decode(std::span<const std::string> source_tokens, const DecodeOptions& options = {}) const;
  // Best hypothesis as space-separated tokens ("" when nothing was decoded).
  std::string translate(std::string_view source, const DecodeOptions& options = {}) const;
  std::string join(const Hypothesis& hypothesis) const;

  struct Impl;

 private:
  explicit Model(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  friend struct ModelAccess;  // the trainer builds models from their parts
};

// Trains from scratch; with a non-empty dev set keeps the parameters of the
// epoch with the best dev exact match (greedy), otherwise the last epoch's
// (with average_decay > 0: the moving average's at that epoch).
// Deterministic for given data, options (seed) and thread count.
Model train(std::span<const TrainingPair> train_set, std::span<const TrainingPair> dev_set,
            const TrainOptions& options, const ProgressFn& progress = {});
// Why train() would refuse these options (its std::invalid_argument's message), or nullopt.
std::optional<std::string> refusal(const TrainOptions& options);

// Greedy exact match of `model` on `pairs`, in [0, 1] (0 for an empty set).
double exact_match(const Model& model, std::span<const TrainingPair> pairs, int max_length = 0);

}  // namespace nlbtc::nn
