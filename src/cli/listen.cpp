// `nlbtc listen FILE.wav|-|--mic`: what was said, shown first, then compiled like a
// typed line. `nlbtc speech-model`: the recognizer's language model, generated
// from the robot's own language and written beside the model.
#include "listen.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <iterator>

#include "nlbtc/eval.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/resources.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/speech.hpp"
#include "nlbtc/speech_command.hpp"
#include "nlbtc/speech_model.hpp"

namespace nlbtc::cli {
void add_speech_commands(CLI::App& app, SpeechCommands& commands) {
  ListenCommand& l = commands.listen;
  CLI::App* listen = app.add_subcommand("listen", "Hear a spoken command (16 kHz mono WAV) and compile it");
  CLI::Option* input = listen->add_option("input", l.input, "WAV file ('-': standard input)");
  add_microphone_options(*listen, l, input);
  listen->add_option("--emit", l.emit, "what to write")
      ->capture_default_str()
      ->check(CLI::IsMember({"xml", "ast", "lf", "dot", "text"}));
  listen->add_option("--format", l.format, "BehaviorTree.CPP XML flavour")
      ->capture_default_str()
      ->check(CLI::IsMember({"v4", "v3"}));
  listen->add_option("-o,--output", l.output, "output file, written atomically ('-': stdout)")->capture_default_str();
  add_decoding_options(*listen, l.decoding);
  listen->add_option("--speech-lm", l.language_model, "speech language model (default: beside the model, robot.lm)");
  listen->add_option("--speech-dict", l.dictionary, "pronunciations (default: beside the model, robot.dic)");
  listen->add_option("--acoustic-model", l.acoustic_model, "PocketSphinx acoustic model directory (default: en-us)");
  listen->add_option("--acoustic-means", l.acoustic_means,
                     "Gaussian means in place of the acoustic model's (default: beside the model, robot.means, where it "
                     "exists; 'none': the model's own)");
  listen->add_option("--min-confidence", l.min_confidence, "below this confidence (0-1) nothing is compiled")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  listen->add_option("--noise-floor", l.noise_floor_db, "white noise up to a floor this many dB under the recording's level, as a real room has (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  listen->add_option("--rewarp-below", l.rewarp_below,
                     "decode again with a vocal-tract-length warp when the first pass is less sure than this (0: never)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  listen->add_option("--silence-around", l.silence_around_seconds,
                     "quiet (seconds) a recording gets at least at either end, silence added where it has less (0: as recorded)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));
  listen->add_flag("!--no-spread-narrowing", l.narrow_cepstral_spread,
                   "hear the cepstra as PocketSphinx makes them, without narrowing a spread wider than the acoustic model's");
  listen->add_flag("--vtln", l.vtln,
                   "decode again at the vocal-tract-length warp that best fits the words first heard (voices higher than the model's)");
  listen->add_option("--decoder-setting", l.decoder_settings,
                     "a PocketSphinx setting NAME=VALUE, for tuning (--decoder-setting -lw=8); repeatable");
  listen->add_option("--alternatives", l.alternatives,
                     "recognizer hypotheses the compiler judges: the best one that compiles is taken (1: the best)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  listen->add_flag("--heard-only", l.heard_only, "print what was heard (numbers as digits) and write no tree");
  commands.listen_app = listen;

  SpeechModelCommand& m = commands.model;
  CLI::App* model = app.add_subcommand(
      "speech-model", "Write the speech recognizer's language model (ARPA) and dictionary beside the model");
  model->add_option("--corpus", m.corpora, "utterance<TAB>LF corpora (placeholders filled by kind)")->capture_default_str();
  model->add_option("--corrections", m.corrections, "label corrections applied to the first --corpus ('': none)")
      ->capture_default_str();
  model->add_option("--phrases", m.phrases, "operator phrase patterns")->capture_default_str();
  model->add_option("--values", m.values, "value classes")->capture_default_str();
  model->add_option("--dict", m.dictionaries, "pronouncing dictionaries, the first that has a word wins")
      ->capture_default_str();
  add_schema_option(*model, m.schema);
  model->add_option("-m,--model", m.model, "the model the speech model goes beside (default: the shipped model)");
  model->add_option("-o,--output", m.output, "path stem of the files written: STEM.lm and STEM.dic");
  model->add_option("--order", m.order, "n-gram order")->capture_default_str()->check(CLI::Range(1, 4));
  model->add_option("--samples-per-line", m.samples_per_line, "fillings of its placeholders drawn per corpus utterance")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  model->add_option("--samples-per-phrase", m.samples_per_phrase, "fillings drawn per phrase pattern")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  model->add_option("--fill-seed", m.fill_seed, "seed of the fillings (the same seed writes the same files)")
      ->capture_default_str();
  model->add_flag("--british-variants,!--no-british-variants", m.british_variants,
                  "also give each word its southern British pronunciation (no R after a vowel, 'after' with the "
                  "vowel of 'father'), when it differs (default: on)");
  commands.model_app = model;
}

std::optional<int> run_speech_command(const SpeechCommands& commands) {
  if (commands.listen_app && commands.listen_app->parsed()) return run_listen(commands.listen);
  if (commands.model_app && commands.model_app->parsed()) return run_speech_model(commands.model);
  return std::nullopt;
}

namespace {

std::optional<std::string> default_model_path(const std::string& given) {
  try {
    return find_resource(kDefaultModel, given);
  } catch (const ResourceError& e) {
    report_error(e.what());
    return std::nullopt;
  }
}

std::string percent(double confidence) {
  char text[16];
  std::snprintf(text, sizeof text, "%.0f%%", confidence * 100);
  return text;
}

}  // namespace

int run_listen(const ListenCommand& command) {
  if (!speech::recognizer_available()) {
    try {
      (void)speech::Recognizer::load({});
    } catch (const speech::SpeechError& e) {
      report_error(e.what());
    }
    return kExitUsage;
  }
  if (!command.mic && command.input.empty()) {
    report_error("listen: give a WAV file, '-' (a WAV on standard input) or --mic (record from the microphone)");
    return kExitUsage;
  }
  const std::string name = command.mic ? "microphone (" + command.device + ")" : display_name(command.input);
  const std::optional<std::string> bytes = command.mic ? record_command(command) : read_input(command.input);
  if (!bytes) return kExitUsage;
  speech::Audio audio;
  try {
    audio = speech::decode_wav(*bytes, name);
  } catch (const speech::AudioError& e) {
    report_error(std::string(e.what()) + "; nothing compiled");
    return kExitInputErrors;
  }
  speech::RecognizerOptions options;
  options.acoustic_model = command.acoustic_model;
  options.min_confidence = command.min_confidence;
  options.noise_floor_db = command.noise_floor_db;
  options.rewarp_below = command.rewarp_below;
  options.narrow_cepstral_spread = command.narrow_cepstral_spread;
  options.silence_around_seconds = command.silence_around_seconds;
  if (command.vtln) options.vtln_warps.assign(std::begin(speech::kVtlnWarps), std::end(speech::kVtlnWarps));
  options.language_model = command.language_model;
  options.dictionary = command.dictionary;
  for (const std::string& setting : command.decoder_settings) {
    const std::size_t equals = setting.find('=');
    if (equals == std::string::npos || equals == 0) {
      report_error("--decoder-setting " + setting + ": expected NAME=VALUE (e.g. -lw=8)");
      return kExitUsage;
    }
    options.decoder_settings.emplace_back(setting.substr(0, equals), setting.substr(equals + 1));
  }
  options.acoustic_means = command.acoustic_means;
  // robot.means adapts en-us: another acoustic model hears with its own means unless told otherwise.
  if (!command.acoustic_model.empty() && options.acoustic_means.empty()) options.acoustic_means = "none";
  if (options.language_model.empty() || options.dictionary.empty() || options.acoustic_means.empty()) {
    const std::optional<std::string> model = default_model_path(command.decoding.model);
    if (!model) return kExitUsage;
    const speech::SpeechModelPaths paths = speech::speech_model_paths(
        {options.language_model, options.dictionary, options.acoustic_means}, *model);
    options.language_model = paths.language_model;
    options.dictionary = paths.dictionary;
    options.acoustic_means = paths.acoustic_means;
  }
  if (options.acoustic_means == "none") options.acoustic_means.clear();
  options.alternatives = command.alternatives;
  std::optional<speech::Recognizer> recognizer;
  try {
    recognizer = speech::Recognizer::load(options);
  } catch (const speech::SpeechError& e) {
    report_error(e.what());
    return kExitUsage;
  }
  if (audio.source_rate != speech::kSampleRate)
    std::cerr << "nlbtc: note: " << name << ": resampled from " << audio.source_rate << " Hz to 16000 Hz\n";
  // The compiler judges the recognizer's hypotheses (include/nlbtc/speech_command.hpp), so it is loaded first.
  CompilerOptions compiler_opts = compiler_options(command.decoding);
  compiler_opts.format = command.format == "v3" ? XmlFormat::V3 : XmlFormat::V4;
  const std::optional<Compiler> compiler = load_compiler(compiler_opts);
  if (!compiler) return kExitUsage;
  speech::HeardCommand chosen;
  try {
    chosen = speech::hear_command(*recognizer, *compiler, audio, name);
  } catch (const speech::SpeechError& e) {
    report_error(e.what());
    return kExitUsage;
  }
  const speech::Transcript& heard = chosen.heard;
  if (!heard.words.empty()) {
    std::cerr << (heard.usable() ? "heard: " : "heard (unsure): ") << printable(heard.words) << "  ("
              << percent(heard.confidence) << " confident";
    if (chosen.chosen > 0) {
      const speech::Hypothesis& best = heard.alternatives[0];
      std::cerr << "; hypothesis " << chosen.chosen + 1 << ": the best, '" << printable(best.words)
                << "', does not compile";
    }
    std::cerr << ")\n";
  }
  if (!heard.usable()) {
    report_error(name + ": " + heard.problem + "; nothing compiled");
    return kExitInputErrors;
  }
  if (command.heard_only) {
    std::cout << heard.command << "\n";
    return kExitOk;
  }
  return report_and_write(*chosen.result, command.output, command.emit, /*keep_going=*/false);
}

int run_speech_model(const SpeechModelCommand& command) {
  speech::SpeechModelSources sources;
  DiagnosticList corpus_diagnostics;
  int corrections_applied = 0;
  try {
    for (std::size_t i = 0; i < command.corpora.size(); ++i) {
      const SourceFile corpus(command.corpora[i], read_file(command.corpora[i]));
      if (i == 0 && !command.corrections.empty()) {
        const SourceFile corrections(command.corrections, read_file(command.corrections));
        sources.corpora.push_back(eval::read_corrected_corpus(corpus, &corrections, corpus_diagnostics, &corrections_applied));
      } else {
        sources.corpora.push_back(eval::read_corrected_corpus(corpus, nullptr, corpus_diagnostics));
      }
    }
    sources.phrases = SourceFile(command.phrases, read_file(command.phrases));
    sources.values = SourceFile(command.values, read_file(command.values));
    for (const std::string& path : command.dictionaries) sources.dictionaries.emplace_back(path, read_file(path));
  } catch (const IoError& e) {
    report_error(std::string(e.what()) +
                 "\n(the defaults are paths in the source tree: run from there, or name the files)");
    return kExitUsage;
  }
  std::cerr << render_all(corpus_diagnostics);
  if (corpus_diagnostics.has_errors()) return kExitInputErrors;
  if (!command.corrections.empty() && !command.corpora.empty())
    std::cerr << "nlbtc: " << command.corrections << ": applied " << corrections_applied << " corrections to "
              << command.corpora.front() << "\n";
  sources.order = command.order;
  sources.british_variants = command.british_variants;
  sources.samples_per_corpus_line = command.samples_per_line;
  sources.samples_per_phrase = command.samples_per_phrase;
  sources.seed = command.fill_seed;
  std::string schema_path;
  try {
    schema_path = find_resource(kDefaultSchema, command.schema);
  } catch (const ResourceError& e) {
    report_error(e.what());
    return kExitUsage;
  }
  const std::optional<std::string> schema_text = read_input(schema_path);
  if (!schema_text) return kExitUsage;
  DiagnosticList diagnostics;
  const SourceFile schema_file(schema_path, *schema_text);
  const std::optional<Schema> schema = load_schema(schema_file, diagnostics);
  if (!schema || diagnostics.has_errors()) {
    std::cerr << render_all(diagnostics);
    return kExitInputErrors;
  }
  std::string stem = command.output;
  if (stem.empty()) {
    const std::optional<std::string> model = default_model_path(command.model);
    if (!model) return kExitUsage;
    stem = *model;
  }
  const speech::SpeechModelPaths paths = command.output.empty()
                                             ? speech::speech_model_paths(stem)
                                             : speech::SpeechModelPaths{stem + ".lm", stem + ".dic", stem + ".means"};
  speech::SpeechModel model;
  try {
    model = speech::build_speech_model(sources, *schema);
  } catch (const speech::SpeechModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitInputErrors;
  }
  try {
    write_file_atomically(paths.language_model, model.arpa);
    write_file_atomically(paths.dictionary, model.dictionary);
  } catch (const IoError& e) {
    report_error(e.what());
    return kExitUsage;
  }
  std::cerr << "nlbtc: wrote " << paths.language_model << " (" << model.sentences << " sentences, "
            << model.vocabulary_size << " words, order " << command.order << ") and " << paths.dictionary << "\n";
  if (model.dropped_utterances)
    std::cerr << "nlbtc: note: " << model.dropped_utterances
              << " corpus utterance(s) left out: they hold a word no dictionary has (a typo of the corpus)\n";
  for (const std::string& word : model.guessed_words)
    std::cerr << "nlbtc: warning: no dictionary has '" << printable(word)
              << "'; its pronunciation is a guess (put the right one in data/speech/names.dict)\n";
  return kExitOk;
}

}  // namespace nlbtc::cli
