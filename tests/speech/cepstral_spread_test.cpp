// The acoustic model's cepstral spread, read from its Gaussian files, and a recording's wider one narrowed to it.
#include "cepstral_spread.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/scratch_dir.hpp"
#include "nlbtc/speech.hpp"

namespace nlbtc::speech {
namespace {

constexpr std::size_t kCodebooks = 2, kDensities = 3;
const std::vector<std::size_t> kStreams = {13, 13};  // the static cepstra, then a stream that must be ignored

double mean_of(std::size_t codebook, std::size_t stream, std::size_t density, std::size_t c) {
  return stream == 0 ? 0.5 * static_cast<double>((codebook * kDensities + density) * c) - 2.0 : 1000.0;
}
double variance_of(std::size_t codebook, std::size_t stream, std::size_t density, std::size_t c) {
  return stream == 0 ? 1.0 + static_cast<double>(c + density + 2 * codebook) : 5000.0;
}

void put32(std::string& s, std::uint32_t v, bool big_endian) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * (big_endian ? 3 - i : i))) & 0xFF);
}

// A Sphinx-3 Gaussian file as sphinxtrain writes one: header, byte-order mark, counts, floats, checksum.
std::string gaussian_file(double (*value)(std::size_t, std::size_t, std::size_t, std::size_t), bool big_endian = false,
                          std::vector<std::size_t> streams = kStreams) {
  std::string s = "s3\nversion 1.0\nchksum0 yes\nendhdr\n";
  put32(s, 0x11223344u, big_endian);
  put32(s, kCodebooks, big_endian);
  put32(s, static_cast<std::uint32_t>(streams.size()), big_endian);
  put32(s, kDensities, big_endian);
  std::size_t width = 0;
  for (const std::size_t n : streams) {
    put32(s, static_cast<std::uint32_t>(n), big_endian);
    width += n;
  }
  put32(s, static_cast<std::uint32_t>(kCodebooks * kDensities * width), big_endian);
  for (std::size_t g = 0; g < kCodebooks; ++g)
    for (std::size_t f = 0; f < streams.size(); ++f)
      for (std::size_t d = 0; d < kDensities; ++d)
        for (std::size_t c = 0; c < streams[f]; ++c)
          put32(s, std::bit_cast<std::uint32_t>(static_cast<float>(value(g, f, d, c))), big_endian);
  put32(s, 0, big_endian);  // the checksum, unread
  return s;
}

// Each test a folder of its own: ctest runs them side by side.
class CepstralSpreadFiles : public nlbtc::test::ScratchDirTest {
 protected:
  CepstralSpreadFiles() : ScratchDirTest("cepstral-spread") {}
  std::string error() {
    try {
      acoustic_model_spread(dir().string(), path("means"));
    } catch (const SpeechError& e) {
      return e.what();
    }
    return "(read)";
  }
};

// The definition, written out: all Gaussians of the first stream mixed with equal weights.
std::array<double, 12> expected_spread() {
  std::array<double, 12> out{};
  const double n = kCodebooks * kDensities;
  for (std::size_t c = 1; c <= 12; ++c) {
    double mean = 0, second_moment = 0;
    for (std::size_t g = 0; g < kCodebooks; ++g)
      for (std::size_t d = 0; d < kDensities; ++d) {
        const double m = static_cast<float>(mean_of(g, 0, d, c)), v = static_cast<float>(variance_of(g, 0, d, c));
        mean += m / n;
        second_moment += (v + m * m) / n;
      }
    out[c - 1] = second_moment - mean * mean;
  }
  return out;
}

TEST_F(CepstralSpreadFiles, IsTheVarianceOfAllFirstStreamGaussiansMixedInEitherByteOrder) {
  for (const bool big_endian : {false, true}) {
    write("means", gaussian_file(mean_of, big_endian));
    write("variances", gaussian_file(variance_of, big_endian));
    const CepstralSpread spread = acoustic_model_spread(dir().string(), path("means"));
    const std::array<double, 12> expected = expected_spread();
    for (std::size_t c = 0; c < 12; ++c) EXPECT_NEAR(spread.variance[c], expected[c], 1e-9 * expected[c]) << c + 1;
  }
}

TEST_F(CepstralSpreadFiles, BadFilesAreErrorsNamingTheFileAndTheFault) {
  const std::string means = path("means"), variances = path("variances");
  EXPECT_EQ(error(), means + ": cannot open the acoustic model's Gaussians (no such file)");
  const std::string good = gaussian_file(mean_of);
  write("means", good.substr(0, good.size() - 40));
  write("variances", gaussian_file(variance_of));
  EXPECT_EQ(error(), means + ": not a Sphinx-3 Gaussian file: truncated: fewer floats than it says it holds");
  write("means", "RIFF....WAVE");
  EXPECT_EQ(error(), means + ": not a Sphinx-3 Gaussian file: it does not start with the \"s3\" header");
  write("means", "s3\nversion 1.0\n");
  EXPECT_EQ(error(), means + ": not a Sphinx-3 Gaussian file: its header never ends (no \"endhdr\")");
  std::string bad_mark = good;
  bad_mark[bad_mark.find("endhdr\n") + 7] = 0x55;
  write("means", bad_mark);
  EXPECT_EQ(error(), means + ": not a Sphinx-3 Gaussian file: bad byte-order mark");
  write("means", gaussian_file(mean_of, false, {12, 13}));
  write("variances", gaussian_file(variance_of, false, {12, 13}));
  EXPECT_EQ(error(), means + ": the first stream has 12 coefficients, fewer than the 13 static cepstra");
  write("means", good);
  write("variances", gaussian_file(variance_of, false, {13, 12}));
  EXPECT_EQ(error(), variances + ": its shape is not that of " + means);
  write("variances", gaussian_file([](std::size_t, std::size_t, std::size_t d, std::size_t) { return d == 1 ? -1.0 : 1.0; }));
  EXPECT_EQ(error(), variances + ": a variance is negative or not a number");
}

// Adapted means (RecognizerOptions::acoustic_means) must be the model's shape: PocketSphinx would read others.
TEST_F(CepstralSpreadFiles, AdaptedMeansOfAnotherShapeAreAnErrorSayingBothShapes) {
  write("means", gaussian_file(mean_of));
  write("adapted", gaussian_file(variance_of));
  EXPECT_NO_THROW(require_means_of_model(path("adapted"), dir().string()));
  write("adapted", gaussian_file(mean_of, true, {13, 12}));
  try {
    require_means_of_model(path("adapted"), dir().string());
    ADD_FAILURE() << "a misshapen means file was taken";
  } catch (const SpeechError& e) {
    EXPECT_EQ(std::string(e.what()), path("adapted") + ": 2 codebooks of 3 Gaussians over 13+12 coefficients, where "
                                     "the acoustic model " + dir().string() + " has 2 codebooks of 3 Gaussians over "
                                     "13+13 coefficients");
  }
  write("adapted", "s3\nversion 1.0\n");
  EXPECT_THROW(require_means_of_model(path("adapted"), dir().string()), SpeechError);
}

// Frames with c0 .. c12 in a row each, all equally loud (c0 = 5): c_k of frame f follows a pattern of its own.
std::vector<std::vector<float>> frames_of(std::size_t count) {
  std::vector<std::vector<float>> frames(count, std::vector<float>(39, 0.0f));
  for (std::size_t f = 0; f < count; ++f) {
    frames[f][0] = 5.0f;
    for (std::size_t c = 1; c < 13; ++c)
      frames[f][c] = static_cast<float>(std::sin(0.7 * static_cast<double>(f) + static_cast<double>(c)) *
                                            static_cast<double>(c + 1) +
                                        static_cast<double>(c));
  }
  return frames;
}

std::vector<float*> pointers(std::vector<std::vector<float>>& frames) {
  std::vector<float*> out;
  for (std::vector<float>& frame : frames) out.push_back(frame.data());
  return out;
}

double moment(const std::vector<std::vector<float>>& frames, std::size_t c, bool variance) {
  double mean = 0;
  for (const std::vector<float>& frame : frames) mean += frame[c];
  mean /= static_cast<double>(frames.size());
  if (!variance) return mean;
  double v = 0;
  for (const std::vector<float>& frame : frames) v += (frame[c] - mean) * (frame[c] - mean);
  return v / static_cast<double>(frames.size());
}

// Odd coefficients spread twice as wide as the target: narrowed to it. Even ones half as wide: left alone.
TEST(NarrowSpread, NarrowsOnlyCoefficientsSpreadWiderThanTheTargetAboutTheirOwnMean) {
  std::vector<std::vector<float>> frames = frames_of(200);
  const std::vector<std::vector<float>> before = frames;
  CepstralSpread target;
  for (std::size_t c = 1; c <= 12; ++c) target.variance[c - 1] = moment(before, c, true) * (c % 2 == 1 ? 0.5 : 2.0);
  narrow_spread(pointers(frames), target);
  for (std::size_t c = 1; c <= 12; ++c) {
    const double expected = c % 2 == 1 ? target.variance[c - 1] : moment(before, c, true);
    EXPECT_NEAR(moment(frames, c, true), expected, 1e-4 * expected) << c;
    EXPECT_NEAR(moment(frames, c, false), moment(before, c, false), 1e-4) << c;
  }
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(frames[f][0], before[f][0]);  // the energy is left alone
    for (std::size_t c = 2; c <= 12; c += 2) EXPECT_EQ(frames[f][c], before[f][c]);
    for (std::size_t k = 13; k < 39; ++k) EXPECT_EQ(frames[f][k], before[f][k]);
  }
}

// Pauses and the silence around a command (the quietest 30% of frames by c0) do not count in its spread: the
// speech is narrowed the same with or without them.
TEST(NarrowSpread, TheQuietestFramesDoNotCountInTheSpread) {
  std::vector<std::vector<float>> speech = frames_of(140);
  std::vector<std::vector<float>> with_silence = speech;
  for (std::size_t f = 0; f < 60; ++f) {  // 30% of the 200
    std::vector<float> quiet(39, 0.0f);
    quiet[0] = -10.0f;
    for (std::size_t c = 1; c < 13; ++c) quiet[c] = static_cast<float>(40.0 * std::cos(static_cast<double>(f * c)));
    with_silence.push_back(quiet);
  }
  CepstralSpread target;
  target.variance.fill(0.5);
  narrow_spread(pointers(speech), target);
  narrow_spread(pointers(with_silence), target);
  for (std::size_t f = 0; f < speech.size(); ++f)
    for (std::size_t c = 0; c < 13; ++c) EXPECT_NEAR(with_silence[f][c], speech[f][c], 1e-4) << f << ", c" << c;
  // And the speech alone has the target spread.
  EXPECT_NEAR(moment(speech, 1, true), 0.5, 1e-4);
}

TEST(NarrowSpread, LeavesConstantCoefficientsAndSingleFramesAlone) {
  std::vector<std::vector<float>> frames = frames_of(50);
  for (std::vector<float>& frame : frames) frame[4] = 2.5f;
  CepstralSpread target;
  target.variance.fill(0.01);  // narrower than every coefficient but the constant one
  narrow_spread(pointers(frames), target);
  for (const std::vector<float>& frame : frames) EXPECT_EQ(frame[4], 2.5f);
  std::vector<std::vector<float>> one = frames_of(1);
  const std::vector<std::vector<float>> before = one;
  narrow_spread(pointers(one), target);
  EXPECT_EQ(one, before);
}

#if NLBTC_EXPECT_POCKETSPHINX
// The model nlbtc listen hears with: readable, and every coefficient spread (PocketSphinx's en-us model).
TEST(CepstralSpread, TheInstalledAcousticModelHasASpreadForEveryCoefficient) {
  const CepstralSpread spread = acoustic_model_spread(default_acoustic_model(), default_acoustic_model() + "/means");
  for (std::size_t c = 0; c < 12; ++c) {
    EXPECT_TRUE(std::isfinite(spread.variance[c])) << c + 1;
    EXPECT_GT(spread.variance[c], 0.0) << c + 1;
  }
}
#endif

}  // namespace
}  // namespace nlbtc::speech
