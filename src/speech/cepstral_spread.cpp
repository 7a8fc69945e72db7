#include "cepstral_spread.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "nlbtc/speech.hpp"

namespace nlbtc::speech {

namespace {

std::uint32_t reversed_bytes(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xFF00u) | ((v << 8) & 0xFF0000u) | (v << 24);
}

// A Sphinx-3 Gaussian parameter file (sphinxbase's bio/gauden format): a text header "s3" ... "endhdr\n", a
// 32-bit byte-order mark, the counts n_mgau, n_feat, n_density, one vector length per stream, the number of
// floats, the floats ([codebook][stream][density][coefficient]), and a checksum we do not need.
struct GaussianFile {
  std::size_t codebooks = 0, densities = 0;
  std::vector<std::size_t> stream_lengths;
  std::vector<float> values;
  std::size_t width() const {  // floats per (codebook, density) over all streams
    std::size_t sum = 0;
    for (const std::size_t n : stream_lengths) sum += n;
    return sum;
  }
};

GaussianFile read_gaussians(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpeechError(path + ": cannot open the acoustic model's Gaussians (no such file)");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  auto fail = [&](const std::string& what) -> SpeechError {
    return SpeechError(path + ": not a Sphinx-3 Gaussian file: " + what);
  };
  constexpr std::string_view kEnd = "endhdr\n";
  if (bytes.rfind("s3\n", 0) != 0) throw fail("it does not start with the \"s3\" header");
  const std::size_t end = bytes.find(kEnd);
  if (end == std::string::npos) throw fail("its header never ends (no \"endhdr\")");
  std::size_t at = end + kEnd.size();
  bool swapped = false;
  auto word = [&](const char* what) -> std::uint32_t {
    if (bytes.size() - at < 4) throw fail(std::string("truncated before ") + what);
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    at += 4;
    return swapped ? reversed_bytes(v) : v;
  };
  const std::uint32_t mark = word("the byte-order mark");
  if (mark == 0x44332211u) {
    swapped = true;
  } else if (mark != 0x11223344u) {
    throw fail("bad byte-order mark");
  }
  auto count = [&](const char* what, std::uint32_t most) -> std::size_t {
    const std::uint32_t v = word(what);
    if (v == 0 || v > most) throw fail(std::string("impossible ") + what + " " + std::to_string(v));
    return v;
  };
  GaussianFile g;
  g.codebooks = count("codebook count", 1u << 20);
  const std::size_t streams = count("stream count", 64);
  g.densities = count("density count", 1u << 16);
  for (std::size_t s = 0; s < streams; ++s) g.stream_lengths.push_back(count("vector length", 4096));
  const std::size_t expected = g.codebooks * g.densities * g.width();
  const std::uint32_t floats = word("the float count");
  if (floats != expected)
    throw fail("it holds " + std::to_string(floats) + " floats where its counts say " + std::to_string(expected));
  if ((bytes.size() - at) / 4 < expected) throw fail("truncated: fewer floats than it says it holds");
  g.values.resize(expected);
  for (std::size_t i = 0; i < expected; ++i) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at + 4 * i, 4);
    g.values[i] = std::bit_cast<float>(swapped ? reversed_bytes(v) : v);
  }
  return g;
}

std::string shape_of(const GaussianFile& g) {
  std::string streams;
  for (const std::size_t n : g.stream_lengths) streams += (streams.empty() ? "" : "+") + std::to_string(n);
  return std::to_string(g.codebooks) + " codebooks of " + std::to_string(g.densities) + " Gaussians over " + streams +
         " coefficients";
}

}  // namespace

void require_means_of_model(const std::string& means_path, const std::string& model_directory) {
  const GaussianFile given = read_gaussians(means_path);
  const GaussianFile own = read_gaussians(model_directory + "/means");
  if (given.codebooks != own.codebooks || given.densities != own.densities || given.stream_lengths != own.stream_lengths)
    throw SpeechError(means_path + ": " + shape_of(given) + ", where the acoustic model " + model_directory + " has " +
                      shape_of(own));
}

CepstralSpread acoustic_model_spread(const std::string& model_directory, const std::string& means_path) {
  const std::string variances_path = model_directory + "/variances";
  const GaussianFile means = read_gaussians(means_path);
  const GaussianFile variances = read_gaussians(variances_path);
  if (means.codebooks != variances.codebooks || means.densities != variances.densities ||
      means.stream_lengths != variances.stream_lengths)
    throw SpeechError(variances_path + ": its shape is not that of " + means_path);
  constexpr std::size_t kStatic = CepstralSpread::kCoefficients + 1;  // c0..c12
  if (means.stream_lengths.front() < kStatic)
    throw SpeechError(means_path + ": the first stream has " + std::to_string(means.stream_lengths.front()) +
                      " coefficients, fewer than the 13 static cepstra");
  // The files run [codebook][stream][density][coefficient]: density d of codebook k's first stream starts at
  // k * densities * width + d * (the first stream's length).
  std::vector<std::size_t> first_stream;
  for (std::size_t k = 0; k < means.codebooks; ++k)
    for (std::size_t d = 0; d < means.densities; ++d)
      first_stream.push_back(k * means.densities * means.width() + d * means.stream_lengths.front());
  const auto gaussians = static_cast<double>(first_stream.size());
  CepstralSpread spread;
  for (std::size_t c = 1; c < kStatic; ++c) {
    double mean = 0, mean_variance = 0;
    for (const std::size_t at : first_stream) {
      const float v = variances.values[at + c];
      if (!(v >= 0) || !std::isfinite(v))
        throw SpeechError(variances_path + ": a variance is negative or not a number");
      mean += means.values[at + c];
      mean_variance += v;
    }
    mean /= gaussians;
    double spread_of_means = 0;
    for (const std::size_t at : first_stream) spread_of_means += (means.values[at + c] - mean) * (means.values[at + c] - mean);
    spread.variance[c - 1] = (mean_variance + spread_of_means) / gaussians;
  }
  return spread;
}

void narrow_spread(std::span<float* const> frames, const CepstralSpread& target) {
  if (frames.size() < 2) return;
  // The spread is the speech's: the quietest 30% of frames by c0 (the energy) are left out of it, so that how
  // long a speaker waited before or after speaking does not change how the words are heard.
  std::vector<float> energies;
  for (const float* frame : frames) energies.push_back(frame[0]);
  const auto quiet = static_cast<std::ptrdiff_t>(energies.size() * 3 / 10);
  std::nth_element(energies.begin(), energies.begin() + quiet, energies.end());
  const float floor = energies[static_cast<std::size_t>(quiet)];
  std::vector<const float*> speech;
  for (const float* frame : frames)
    if (frame[0] >= floor) speech.push_back(frame);
  const auto n = static_cast<double>(speech.size());
  for (std::size_t c = 1; c <= CepstralSpread::kCoefficients; ++c) {
    double mean = 0;
    for (const float* frame : speech) mean += frame[c];
    mean /= n;
    double variance = 0;
    for (const float* frame : speech) variance += (frame[c] - mean) * (frame[c] - mean);
    variance /= n;
    if (!(variance > target.variance[c - 1])) continue;
    const double scale = std::sqrt(target.variance[c - 1] / variance);
    for (float* frame : frames) frame[c] = static_cast<float>(mean + scale * (frame[c] - mean));
  }
}

}  // namespace nlbtc::speech
