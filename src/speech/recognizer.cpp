// The PocketSphinx decoder behind Recognizer (built only when PocketSphinx is found).
#include <pocketsphinx.h>
#include <sphinxbase/err.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <vector>

#include "nlbtc/speech.hpp"
#include "nlbtc/speech_model.hpp"
#include "silence.hpp"

namespace nlbtc::speech {

bool recognizer_available() { return true; }

struct Recognizer::Decoder {
  std::mutex mutex;  // a ps_decoder_t is not reentrant
  ps_decoder_t* ps = nullptr;
  ~Decoder() {
    if (ps) ps_free(ps);
  }
};

namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

void require_file(const std::string& path, const std::string& what, const std::string& hint) {
  std::error_code ec;
  if (path.empty()) throw SpeechError("no " + what + " given");
  if (!std::filesystem::exists(path, ec))
    throw SpeechError(path + ": cannot open the " + what + " (no such file" + (hint.empty() ? "" : "; " + hint) + ")");
}

// A silence of this many 10 ms frames between two words is a comma (espeak-ng
// pauses about 230 ms at a comma and at most about 140 ms between other words).
constexpr int kPauseFrames = 18;

// Settings for whole recordings (not a live stream); bench/speech/README.md says how they were chosen.
const std::vector<std::pair<std::string, std::string>> kDecoderSettings = {};

// The lowest posterior probability of a word of the best hypothesis (fillers
// such as <sil> and [NOISE] left out). The sentence posterior (ps_get_prob) is
// no use here: with many near-equal paths it is small even when every word is
// right; the weakest word says whether the sentence can be trusted.
double word_confidence(ps_decoder_t* ps) {
  logmath_t* logmath = ps_get_logmath(ps);
  double lowest = 1.0;
  bool any = false;
  for (ps_seg_t* seg = ps_seg_iter(ps); seg; seg = ps_seg_next(seg)) {
    const std::string word = ps_seg_word(seg);
    if (word.empty() || word[0] == '<' || word[0] == '[') continue;
    std::int32_t acoustic = 0, language = 0, backoff = 0;
    lowest = std::min(lowest, logmath_exp(logmath, ps_seg_prob(seg, &acoustic, &language, &backoff)));
    any = true;
  }
  return any ? lowest : 0.0;
}

// The best hypothesis with a comma where the speaker paused between two words:
// people pause where they would type one ("go forward two meters, turn around"),
// and the text stage reads a comma as the end of a step.
std::string with_pauses(ps_decoder_t* ps) {
  std::string text;
  int pause_frames = 0;
  for (ps_seg_t* seg = ps_seg_iter(ps); seg; seg = ps_seg_next(seg)) {
    const std::string word = ps_seg_word(seg);
    int start = 0, end = 0;
    ps_seg_frames(seg, &start, &end);
    if (word.empty() || word[0] == '<' || word[0] == '[') {
      pause_frames += end - start + 1;
      continue;
    }
    if (!text.empty() && pause_frames >= kPauseFrames) text += " ,";
    // ps_seg_word spells alternative pronunciations "word(2)".
    text += (text.empty() ? "" : " ") + word.substr(0, word.find('('));
    pause_frames = 0;
  }
  return text;
}

}  // namespace

Recognizer Recognizer::load(const RecognizerOptions& given) {
  RecognizerOptions options = given;
  if (options.acoustic_model.empty()) options.acoustic_model = default_acoustic_model();
  require_file(options.acoustic_model + "/mdef", "acoustic model", "Debian: apt-get install pocketsphinx-en-us");
  require_file(options.language_model, "speech language model", "make it with `nlbtc speech-model`");
  require_file(options.dictionary, "pronunciation dictionary", "make it with `nlbtc speech-model`");
  err_set_logfp(nullptr);  // PocketSphinx logs every setting it reads; our errors say what matters
  std::vector<std::string> args = {"nlbtc",  "-hmm",   options.acoustic_model, "-lm",      options.language_model,
                                   "-dict",  options.dictionary, "-logfn", "/dev/null"};
  for (const auto& [name, value] : kDecoderSettings) {
    args.push_back(name);
    args.push_back(value);
  }
  for (const auto& [name, value] : options.decoder_settings) {
    args.push_back(name);
    args.push_back(value);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  cmd_ln_t* config = cmd_ln_parse_r(nullptr, ps_args(), static_cast<int>(argv.size()), argv.data(), FALSE);
  if (!config) throw SpeechError("PocketSphinx rejected its configuration");
  auto decoder = std::make_shared<Decoder>();
  decoder->ps = ps_init(config);
  cmd_ln_free_r(config);  // ps_init holds its own reference
  if (!decoder->ps)
    throw SpeechError("PocketSphinx could not load " + options.language_model + " with " + options.dictionary +
                      " and the acoustic model " + options.acoustic_model);
  return Recognizer(std::move(decoder), std::move(options));
}

Transcript Recognizer::transcribe(const Audio& audio) const {
  Transcript out;
  out.audio_seconds = audio.seconds();
  if (const std::optional<std::string> quiet = silence_problem(audio)) {
    out.hearing = Hearing::Silence;
    out.problem = *quiet;
    return out;
  }
  const std::lock_guard lock(decoder_->mutex);
  const double started = thread_cpu_seconds();
  ps_decoder_t* ps = decoder_->ps;
  if (ps_start_utt(ps) < 0 || ps_process_raw(ps, audio.samples.data(), audio.samples.size(), FALSE, TRUE) < 0 ||
      ps_end_utt(ps) < 0)
    throw SpeechError("PocketSphinx failed while decoding the audio");
  std::int32_t score = 0;
  const char* hypothesis = ps_get_hyp(ps, &score);
  out.words = hypothesis ? hypothesis : "";
  out.confidence = out.words.empty() ? 0.0 : word_confidence(ps);
  out.decode_seconds = thread_cpu_seconds() - started;
  out.command = words_to_numbers(with_pauses(ps));
  if (out.words.empty()) {
    out.hearing = Hearing::NothingHeard;
    out.problem = "no command heard (the audio has sound but no words the robot knows)";
  } else if (out.confidence < options_.min_confidence) {
    out.hearing = Hearing::LowConfidence;
    char percent[16];
    std::snprintf(percent, sizeof percent, "%.0f%%", out.confidence * 100);
    out.problem = std::string("not sure what was said (confidence ") + percent + ", below " +
                  std::to_string(static_cast<int>(options_.min_confidence * 100)) + "%); say it again";
  } else {
    out.hearing = Hearing::Command;
  }
  return out;
}

}  // namespace nlbtc::speech
