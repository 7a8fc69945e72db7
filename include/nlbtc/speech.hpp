// Speech input: WAV audio -> what was said, offline, with CMU PocketSphinx and
// the domain language model of include/nlbtc/speech_model.hpp.
//
//   const nlbtc::speech::Recognizer recognizer = nlbtc::speech::Recognizer::load(options);  // throws SpeechError
//   const nlbtc::speech::Transcript heard = recognizer.transcribe_wav(bytes, "command.wav"); // throws AudioError
//   if (heard.usable()) compile(heard.command);  else show(heard.problem);
//
// PocketSphinx is optional at build time: without it recognizer_available() is
// false and Recognizer::load throws SpeechError saying so; WAV decoding works
// either way.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace nlbtc::speech {

inline constexpr int kSampleRate = 16000;  // what the acoustic model was trained on
inline constexpr double kMaxSeconds = 120;  // longer audio is refused, not recognized

// 16 kHz mono 16-bit samples.
struct Audio {
  std::vector<std::int16_t> samples;
  int source_rate = kSampleRate;  // the rate of the file it came from (resampled when not 16 kHz)
  double seconds() const { return static_cast<double>(samples.size()) / kSampleRate; }
};

// The bytes are not a WAV nlbtc can read; what() names the input and says what
// was expected and what was found ("command.wav: truncated WAV: ...").
class AudioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// RIFF/WAVE with PCM 8/16/24/32-bit or 32-bit float samples, any channel count
// (mixed down) and any rate from 8 to 48 kHz (resampled to 16 kHz). A data size
// of 0 or 0xFFFFFFFF (a recorder writing to a pipe) means "up to the end".
Audio decode_wav(std::string_view bytes, std::string_view name);
// 16-bit mono 16 kHz WAV bytes of `audio` (tests, --mic recordings).
std::string encode_wav(const Audio& audio);

// `audio` with white noise added up to a floor `below_db` decibels under its
// overall level, unless its quietest frames (the 10th percentile of 20 ms
// frames) are already that loud. The en-us acoustic model was trained on
// recorded speech, which always has a noise floor; synthesized voices, and
// microphones whose noise suppression gates pauses to digital silence, have
// none, and the model then hears whole phrases wrong (espeak-ng's formant
// voices: 26-54% word errors, 8-23% with the floor: README "How well it
// hears"). Deterministic: the noise comes from a fixed seed. below_db <= 0:
// `audio` unchanged.
Audio with_noise_floor(const Audio& audio, double below_db);

// `audio` with digital silence added at either end that has less than `seconds`
// of quiet (10 ms frames 40 dB or more under its loudest), up to `seconds`. A
// recording cut right at the first and last word (espeak-ng's own output, a
// push-to-talk released on the last syllable) leaves the decoder no silence to
// start and end in, and its cepstral means are then those of speech alone: on
// 480 recordings of four voices, 40 fewer right trees and 12 more wrong ones
// than the same recordings with 0.3 s around them (bench/speech/README.md).
// Topped up, not added: more silence where there is enough already changed
// which trees came out wrong. seconds <= 0: `audio` unchanged.
Audio with_silence_around(const Audio& audio, double seconds);

// Why nothing is compiled from some audio.
enum class Hearing {
  Command,        // words heard with enough confidence
  Silence,        // no speech: the audio is (nearly) silent
  NothingHeard,   // sound, but no word of the robot's language in it
  LowConfidence,  // words, but too unsure to act on
};

// One of the recognizer's N best hypotheses.
struct Hypothesis {
  std::string words;      // as the recognizer wrote them ("dive two point five meters")
  std::string command;    // numbers as digits, a pause as a comma ("dive 2.5 meters")
  double confidence = 0;  // 0..1: the lowest posterior probability of one of its words
};

struct Transcript {
  Hearing hearing = Hearing::NothingHeard;
  std::string words;      // what the recognizer heard, as it wrote it ("dive two point five meters")
  std::string command;    // the same with numbers as digits, ready for the compiler ("dive 2.5 meters")
  double confidence = 0;  // 0..1: the posterior probability of `words` given the audio
  std::string problem;    // why it is not usable (empty for Hearing::Command)
  double audio_seconds = 0;
  double decode_seconds = 0;  // CPU time spent recognizing
  double warp = 1;            // the vocal-tract-length warp of the pass heard (RecognizerOptions::warps)
  // RecognizerOptions::vtln_warps: each warp with the per-frame acoustic score of the first pass's best words
  // aligned to its features (-1e30: no alignment within the beams); empty when not tried.
  std::vector<std::pair<double, double>> alignment_scores;
  // The distinct hypotheses (RecognizerOptions::alternatives at most), best first: alternatives[0] is
  // words/command/confidence. Empty when nothing was heard. A caller that can tell a command from a
  // misrecognition (the compiler, include/nlbtc/speech_command.hpp) chooses among them with choose().
  std::vector<Hypothesis> alternatives;
  bool usable() const { return hearing == Hearing::Command; }
};

// `heard` with alternatives[k] as what was heard, its hearing and problem judged
// by `min_confidence` as Recognizer::transcribe does. k must be < alternatives.size().
Transcript choose(const Transcript& heard, std::size_t k, double min_confidence);

class SpeechError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The warp grid of RecognizerOptions::vtln_warps that was measured (bench/speech/README.md): 1 and three
// steps of 6% either way.
inline constexpr double kVtlnWarps[] = {0.88, 0.94, 1.0, 1.06, 1.12, 1.18, 1.24};

struct RecognizerOptions {
  std::string acoustic_model;  // empty: PocketSphinx's en-us model (Debian: pocketsphinx-en-us)
  // Gaussian means in place of the acoustic model's own (PocketSphinx -mean): model/robot.means, the en-us
  // means MAP-adapted to the robot's commands (bench/speech/adapt.sh; bench/speech/README.md). Empty: its own.
  std::string acoustic_means;
  std::string language_model;  // ARPA file (nlbtc speech-model); required
  std::string dictionary;      // its pronunciations; required
  double min_confidence = 0.4; // below it a transcript is Hearing::LowConfidence (-ascale 14: recognizer.cpp; 0.4 with the adapted means: bench/speech)
  double noise_floor_db = 28;  // with_noise_floor before decoding; 0: off (chosen on espeak-ng voices: bench/speech)
  int alternatives = 1;        // how many distinct hypotheses (N-best) a Transcript lists, 1..64
  // Vocal-tract-length warps (frequencies divided by the factor before the mel filters; 0.5..2), each a pass of
  // its own, tried in order while the surest pass so far has a best hypothesis less than `rewarp_below` sure;
  // the surest pass is kept. For voices whose formants sit higher than the acoustic model's speakers' (women's,
  // synthesizers'): chosen on espeak-ng and flite voices, bench/speech/README.md. rewarp_below 0: never.
  // Off by default: at 0.5 it turned as many refusals into wrong trees as into right ones (bench/speech), and
  // a wrong tree is worse than a refusal; a team whose voices sit high turns it on (listen --rewarp-below 0.5).
  std::vector<double> warps = {1.2};
  double rewarp_below = 0;
  // Maximum-likelihood vocal-tract-length normalization: the plain pass's best words are aligned to the
  // features of each of these warps, and the recording decoded again at the warp that fits them best (when not
  // 1). Tried when the plain pass's best hypothesis is less than `vtln_below` sure (above 1: always); with
  // vtln_keep_surer the warped pass is kept only when its best hypothesis is surer. Empty: off, the default:
  // chosen on the tuning set (13 more right trees for no more wrong ones), it gave 16 more right trees for 19
  // more wrong ones on the README's held-out sets (bench/speech/README.md), and a wrong tree is worse than a
  // refusal.
  std::vector<double> vtln_warps;  // kVtlnWarps: the grid measured (listen/serve --vtln)
  double vtln_below = 2;
  bool vtln_keep_surer = false;
  bool vtln_decode_down = false;  // also decode again when a warp under 1 fits best (else those only vote "plain")
  // Scale down each of a recording's cepstra c1..c12 whose spread about its mean is wider than the acoustic
  // model's (the variance its Gaussians describe) to the model's: a voice whose spectrum is more peaked than
  // the model's speakers' is heard on the model's scale. Chosen on the tuning set, checked on voices never used
  // for a choice (bench/speech/README.md). Off: the cepstra as PocketSphinx makes them.
  bool narrow_cepstral_spread = true;
  // The quiet a recording gets at least at either end (with_silence_around), before the noise floor, which
  // then fills what was added with its noise: a recording with less is heard a second time so (unless the
  // first hearing held no word) and that hearing kept. 0: the recording as it is, heard once.
  double silence_around_seconds = 0.3;
  // PocketSphinx settings on top of nlbtc's (wider beams, "-lw" 9: recognizer.cpp), for tuning ({"-lw", "8"}).
  std::vector<std::pair<std::string, std::string>> decoder_settings;
};

// Whether this build has PocketSphinx.
bool recognizer_available();
// The en-us acoustic model directory of the Debian package.
std::string default_acoustic_model();

// Loads the acoustic model, the LM and the dictionary once. transcribe* may be
// called from several threads: a decoder is not reentrant, so calls take turns.
class Recognizer {
 public:
  static Recognizer load(const RecognizerOptions& options);
  Transcript transcribe(const Audio& audio) const;
  // decode_wav, then transcribe: the one call a server needs (throws AudioError).
  Transcript transcribe_wav(std::string_view bytes, std::string_view name) const;
  const RecognizerOptions& options() const { return options_; }
  // The static cepstra c0..c12 of each 10 ms frame as the decoder is given them (silence topped up, the noise
  // floor, the spread narrowed; before mean normalization): what adapting the acoustic model to recordings
  // must see (bench/speech/adapt.sh, speech_bench --cepstra-out).
  static constexpr std::size_t kCepstra = 13;
  std::vector<std::array<float, kCepstra>> cepstra(const Audio& audio) const;

 private:
  struct Decoder;
  explicit Recognizer(std::shared_ptr<Decoder> decoder, RecognizerOptions options)
      : decoder_(std::move(decoder)), options_(std::move(options)) {}
  std::shared_ptr<Decoder> decoder_;
  RecognizerOptions options_;
};

}  // namespace nlbtc::speech
