// Speech subcommands (issue 13): `nlbtc listen` hears a WAV and compiles what was
// said; `nlbtc speech-model` writes the domain language model beside the model.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "nlbtc/speech.hpp"
#include "nlbtc/speech_model.hpp"

namespace CLI {
class App;
class Option;
}

namespace nlbtc::cli {

struct ListenCommand {
  std::string input;  // WAV file, "-": stdin
  std::string emit = "xml";
  std::string format = "v4";
  std::string output = "-";
  DecodingFlags decoding;
  std::string language_model;  // empty: beside the model (robot.lm)
  std::string dictionary;      // empty: beside the model (robot.dic)
  std::string acoustic_model;  // empty: PocketSphinx's en-us
  std::string acoustic_means;  // empty: beside the model (robot.means) where it exists; "none": the model's own
  double min_confidence = speech::RecognizerOptions{}.min_confidence;
  double noise_floor_db = speech::RecognizerOptions{}.noise_floor_db;
  double rewarp_below = speech::RecognizerOptions{}.rewarp_below;
  bool vtln = false;  // RecognizerOptions::vtln_warps = kVtlnWarps
  bool narrow_cepstral_spread = speech::RecognizerOptions{}.narrow_cepstral_spread;
  double silence_around_seconds = speech::RecognizerOptions{}.silence_around_seconds;
  int alternatives = 10;  // N-best hypotheses judged by the compiler
  std::vector<std::string> decoder_settings;  // NAME=VALUE
  bool heard_only = false;  // print the transcript, compile nothing
  // --mic: record the command from ALSA instead of reading `input`.
  bool mic = false;
  std::string device = "default";
  double seconds = 15;  // longest recording
  std::string save_recording;  // also write the recording here (a WAV), to replay or report it
};

struct SpeechModelCommand {
  std::vector<std::string> corpora = {"data/seed/train_data.txt", "data/generated/train.tsv"};
  // Applied to the first corpus, as `nlbtc train --corrections` to --train: a mislabelled LF gives its placeholder
  // the wrong kind (the seed's "say s3" labelled as a bring was said "say the small net"). Empty: none.
  std::string corrections = "data/corrections/train.tsv";
  std::string phrases = "data/speech/phrases.txt";
  std::string values = "data/speech/values.txt";
  std::vector<std::string> dictionaries = {"data/speech/names.dict",
                                           "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict"};
  std::string schema;
  std::string model;  // the model the LM goes beside (empty: the default model)
  std::string output;  // path stem (empty: beside the model): STEM.lm, STEM.dic
  int order = 3;
  bool british_variants = true;
  // Defaults of speech::SpeechModelSources.
  int samples_per_line = speech::SpeechModelSources{}.samples_per_corpus_line;
  int samples_per_phrase = speech::SpeechModelSources{}.samples_per_phrase;
  std::uint64_t fill_seed = speech::SpeechModelSources{}.seed;
};

struct SpeechCommands {
  CLI::App* listen_app = nullptr;
  CLI::App* model_app = nullptr;
  ListenCommand listen;
  SpeechModelCommand model;
};

void add_speech_commands(CLI::App& app, SpeechCommands& commands);
// The exit status when one of the speech subcommands was given, else nullopt.
std::optional<int> run_speech_command(const SpeechCommands& commands);

int run_listen(const ListenCommand& command);

// --mic, --device, --seconds (listen_mic.cpp); --mic excludes `input`.
void add_microphone_options(CLI::App& listen, ListenCommand& command, CLI::Option* input);
// The command recorded from the microphone as WAV bytes (push-to-talk at a terminal, else until a pause after
// speech), or nullopt after reporting why not.
std::optional<std::string> record_command(const ListenCommand& command);
int run_speech_model(const SpeechModelCommand& command);

}  // namespace nlbtc::cli
