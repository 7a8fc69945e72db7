// The parts of speech input that do not need PocketSphinx.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nlbtc/speech.hpp"
#include "silence.hpp"

namespace nlbtc::speech {

std::string default_acoustic_model() { return "/usr/share/pocketsphinx/model/en-us/en-us"; }

std::optional<std::string> silence_problem(const Audio& audio) {
  if (audio.seconds() < 0.2) return "the recording is too short to hold a command (" +
                                    std::to_string(static_cast<int>(audio.seconds() * 1000)) + " ms)";
  // The loudest 25 ms frame: below about -50 dBFS nothing was said.
  constexpr std::size_t kFrame = kSampleRate / 40;
  double loudest = 0;
  for (std::size_t at = 0; at + kFrame <= audio.samples.size(); at += kFrame) {
    double energy = 0;
    for (std::size_t i = at; i < at + kFrame; ++i) energy += static_cast<double>(audio.samples[i]) * audio.samples[i];
    loudest = std::max(loudest, std::sqrt(energy / kFrame));
  }
  if (loudest < 100) return "no speech heard: the recording is silent";
  return std::nullopt;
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
