// Narrowing a recording's cepstral spread to the acoustic model's.
//
// PocketSphinx's features are mean-normalized per recording (CMN) but not
// variance-normalized, so a voice whose spectrum is more peaked than the
// model's training speakers' reaches the model with cepstra spread wider than
// it has ever seen: espeak-ng's formant voices spread c3-c12 up to twice as
// wide as the model's Gaussians do (bench/speech/README.md). Scaling each
// coefficient's deviations from its mean down to the model's variance puts such
// a voice on the model's scale, without knowing the voice. A narrower spread
// (espeak-ng's Klatt voices) is left as it is: widening it too measured slightly
// worse on the tuning set.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>

namespace nlbtc::speech {

// The variance of each static cepstral coefficient c1..c12 (c0, the energy,
// is left alone) that the acoustic model's Gaussians describe, taken as a
// mixture of all of them with equal weights: the mean of their variances plus
// the variance of their means.
struct CepstralSpread {
  static constexpr std::size_t kCoefficients = 12;
  std::array<double, kCoefficients> variance{};
};

// Reads it from an acoustic model directory's `variances` and `means_path` (the
// directory's own `means`, or adapted ones: RecognizerOptions::acoustic_means),
// in the Sphinx-3 binary Gaussian format. Throws SpeechError naming the file and
// what is wrong with it (missing, truncated, not that format, fewer than 13
// coefficients in the first stream, the two files disagreeing in shape).
CepstralSpread acoustic_model_spread(const std::string& model_directory, const std::string& means_path);

// Throws SpeechError unless `means_path` is a Sphinx-3 Gaussian file of the
// shape of the model directory's own `means` (codebooks, streams, densities):
// PocketSphinx would read a misshapen one without a word.
void require_means_of_model(const std::string& means_path, const std::string& model_directory);

// Scales every frame's c1..c12 (frames[f][1..12]; each frame holds at least 13
// values) about the speech's mean so that each coefficient whose variance over
// the speech is above target's gets target's. The speech is every frame but the
// quietest 30% by c0 (frames[f][0]). The other coefficients, c0, and fewer than
// two frames are left alone.
void narrow_spread(std::span<float* const> frames, const CepstralSpread& target);

}  // namespace nlbtc::speech
