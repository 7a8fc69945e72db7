// `nlbtc train` and `nlbtc eval`: the CLI face of the neural front end.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "commands.hpp"

namespace nlbtc {

struct TrainCommand {
  std::string train;             // utterance<TAB>LF corpus
  std::string corrections;       // applied to --train
  std::vector<std::string> also; // more corpora added to the training set after any --dev-split
  bool normalize_text = false;   // run utterances through the robot text stage's normalisation
  std::string dev;               // optional dev corpus
  std::string dev_corrections;   // applied to --dev
  double dev_split = 0;          // with no --dev: hold out this fraction of --train
  std::uint64_t split_seed = 1;
  std::string out;
  int epochs = 90;
  int hidden = 200;
  int layers = 1;
  int embedding = 200;
  bool bidirectional = true;
  // lstm: ahead of gru on the dev splits of both corpora measured (README, issue 14); the library's
  // Hyperparameters default stays gru, the cell of the shipped model and of older files.
  std::string cell = "lstm";     // gru or lstm
  bool input_feeding = false;
  bool copy = false;             // the copy mechanism (issue 14)
  int batch = 20;
  double lr = 0.01;
  double lr_decay = 0.98;
  double rmsprop_alpha = 0.95;
  double clip = 5;
  double dropout = 0.5;
  double embedding_dropout = 0;
  bool no_bucketing = false;
  double init_scale = 0.08;
  int min_frequency = 1;
  double unk_rate = 0;      // source-word dropout to <unk> (issue 14)
  int unk_max_count = 1;
  double average_decay = 0;  // Polyak averaging of the weights (issue 14); 0: off
  double label_smoothing = 0;  // share of the loss's target spread evenly over the output tokens; 0: off
  // Recombined pairs per training pair (data recombination, issue 14): +31 of 600 on GeoQuery's 5-fold CV,
  // ahead in every fold (README); the robot corpus gets none (its forms are robot LFs). 0: off.
  double recombine = 1;
  // How many recombined pairs per training pair to draw from, afresh each epoch (at most --recombine's worth
  // per epoch); at --recombine or below, the same pairs every epoch. 10: GeoQuery's 5-fold CV 514 -> 518 of
  // 600 for the default ensemble, 499 -> 509 for one model, at the same cost per epoch (README).
  double recombine_pool = 10;
  // The recombined pairs' own seed, not --seed's: models trained apart with other seeds then share their pairs and
  // vocabularies, so they ensemble with --ensemble-with as the members of one --ensemble do.
  std::uint64_t recombine_seed = 1;
  std::uint64_t seed = 1;
  int threads = 2;
  int eval_every = 1;
  int max_length = 0;  // 0: automatic
  int ensemble = 3;  // measured on GeoQuery and robot dev splits (README, "Training")
  double auto_dev = 0;
  // Words a form repeats that are in at most this share of the training utterances and forms (at least one)
  // become numbered slots (issue 14, nn::RareWordSlots): values are in few, the words that build forms in many
  // (the robot corpus: values at most 1.4% of its utterances, "find" and "clean" at least 6.8%). A corpus
  // whose values are anonymized already is unchanged. 0: off.
  double rare_word_share = 0.02;
  // WordNet's files (nn::WordMap: words the training utterances lack read as words they hold). Empty: Debian's
  // wordnet-base where it is installed, else none with a note; "none": off.
  std::string wordnet;
  bool quiet = false;
};

struct EvalCommand {
  std::string input;        // utterance<TAB>LF corpus
  std::string corrections;  // applied to the input
  cli::DecodingFlags decoding;
  int max_length = 0;  // 0: automatic
  double length_normalization = 0;  // beam ranking: log-probability / tokens^this
  bool errors = false;
  std::string predictions;  // one predicted LF per input line
  std::vector<std::string> ensemble_with;  // more models averaged with --model at decode time
  bool no_word_map = false;  // decode unknown words as <unk> even when the model records a word map
};

// `nlbtc tune`: trials of settings around the training options, each trained
// on --train minus a dev split and scored on it, within a time budget; then
// the best trial's settings trained on everything.
struct TuneCommand {
  TrainCommand base;        // corpora and the settings every trial starts from
  std::string budget = "10m";
  std::string table;        // TSV of the trials (default: OUT.tune.tsv)
  int max_ensemble = 3;     // the final model: an ensemble of up to this many, as the budget allows
};

void add_train_command(CLI::App& app, TrainCommand& command);
void add_tune_command(CLI::App& app, TuneCommand& command);
int run_tune(const TuneCommand& command);
void add_eval_command(CLI::App& app, EvalCommand& command);
int run_train(const TrainCommand& command);
int run_eval(const EvalCommand& command);

}  // namespace nlbtc
