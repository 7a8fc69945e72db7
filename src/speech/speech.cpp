// The parts of speech input that do not need PocketSphinx.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "nlbtc/speech.hpp"
#include "silence.hpp"

namespace nlbtc::speech {
namespace {

// The RMS level of each whole frame of `frame` samples.
std::vector<double> frame_levels(const Audio& audio, std::size_t frame) {
  std::vector<double> levels;
  for (std::size_t at = 0; at + frame <= audio.samples.size(); at += frame) {
    double energy = 0;
    for (std::size_t i = at; i < at + frame; ++i) energy += static_cast<double>(audio.samples[i]) * audio.samples[i];
    levels.push_back(std::sqrt(energy / static_cast<double>(frame)));
  }
  return levels;
}

}  // namespace

std::string default_acoustic_model() { return "/usr/share/pocketsphinx/model/en-us/en-us"; }

std::optional<std::string> silence_problem(const Audio& audio) {
  if (audio.seconds() < 0.2) return "the recording is too short to hold a command (" +
                                    std::to_string(static_cast<int>(audio.seconds() * 1000)) + " ms)";
  // The loudest 25 ms frame: below about -50 dBFS nothing was said.
  const std::vector<double> levels = frame_levels(audio, kSampleRate / 40);
  const double loudest = levels.empty() ? 0 : *std::max_element(levels.begin(), levels.end());
  if (loudest < 100) return "no speech heard: the recording is silent";
  return std::nullopt;
}

Audio with_silence_around(const Audio& audio, double seconds) {
  if (seconds <= 0) return audio;
  constexpr std::size_t kFrame = kSampleRate / 100;
  const std::vector<double> levels = frame_levels(audio, kFrame);
  const double loudest = levels.empty() ? 0 : *std::max_element(levels.begin(), levels.end());
  const double quiet = loudest * std::pow(10.0, -40.0 / 20);
  const auto is_quiet = [&](double level) { return level <= quiet; };
  const auto quiet_frames_first = static_cast<std::size_t>(
      std::find_if_not(levels.begin(), levels.end(), is_quiet) - levels.begin());
  const auto quiet_frames_last = static_cast<std::size_t>(
      std::find_if_not(levels.rbegin(), levels.rend(), is_quiet) - levels.rbegin());
  const auto wanted = static_cast<std::size_t>(std::lround(seconds * kSampleRate));
  const auto missing = [&](std::size_t quiet_frames) {
    const std::size_t have = quiet_frames * kFrame;
    return have >= wanted ? std::size_t{0} : wanted - have;
  };
  const std::size_t before = missing(quiet_frames_first), after = missing(quiet_frames_last);
  if (before == 0 && after == 0) return audio;
  Audio out;
  out.source_rate = audio.source_rate;
  out.samples.reserve(audio.samples.size() + before + after);
  out.samples.assign(before, 0);
  out.samples.insert(out.samples.end(), audio.samples.begin(), audio.samples.end());
  out.samples.resize(out.samples.size() + after, 0);
  return out;
}

Audio with_noise_floor(const Audio& audio, double below_db) {
  if (below_db <= 0 || audio.samples.empty()) return audio;
  double total = 0;
  for (const std::int16_t s : audio.samples) total += static_cast<double>(s) * s;
  const double level = std::sqrt(total / static_cast<double>(audio.samples.size()));
  const double wanted = level * std::pow(10.0, -below_db / 20);
  std::vector<double> levels = frame_levels(audio, kSampleRate / 50);
  double floor = 0;
  if (!levels.empty()) {
    const auto tenth = levels.begin() + static_cast<std::ptrdiff_t>(levels.size() / 10);
    std::nth_element(levels.begin(), tenth, levels.end());
    floor = *tenth;
  }
  const double missing = wanted * wanted - floor * floor;
  if (missing < 0.25) return audio;  // under half a least significant bit
  // Uniform noise of that RMS: half-width sqrt(3) times it. splitmix64 from a fixed seed.
  const double half_width = std::sqrt(3 * missing);
  std::uint64_t state = 0x6e6c6274636e6f69ULL;
  const auto next_unit = [&state] {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;  // [0, 1)
  };
  Audio out = audio;
  for (std::int16_t& s : out.samples) {
    const double noisy = std::round(s + (2 * next_unit() - 1) * half_width);
    s = static_cast<std::int16_t>(std::clamp(noisy, -32768.0, 32767.0));
  }
  return out;
}

Transcript choose(const Transcript& heard, std::size_t k, double min_confidence) {
  Transcript out = heard;
  const Hypothesis& chosen = heard.alternatives.at(k);
  out.words = chosen.words;
  out.command = chosen.command;
  out.confidence = chosen.confidence;
  if (out.confidence < min_confidence) {
    out.hearing = Hearing::LowConfidence;
    char percent[16];
    std::snprintf(percent, sizeof percent, "%.0f%%", out.confidence * 100);
    out.problem = std::string("not sure what was said (confidence ") + percent + ", below " +
                  std::to_string(static_cast<int>(min_confidence * 100)) + "%); say it again";
  } else {
    out.hearing = Hearing::Command;
    out.problem.clear();
  }
  return out;
}

Transcript Recognizer::transcribe_wav(std::string_view bytes, std::string_view name) const {
  return transcribe(decode_wav(bytes, name));
}

}  // namespace nlbtc::speech
