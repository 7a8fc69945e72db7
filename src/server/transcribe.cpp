// POST /api/transcribe and GET /api/speech: WAV bytes in, what was heard out,
// chosen among the recognizer's N best by the compiler as `nlbtc listen` does
// (speech::hear_command).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "nlbtc/server.hpp"
#include "nlbtc/speech_command.hpp"
#include "server_internal.hpp"

namespace nlbtc {
namespace {

using nlohmann::json;

// The name decode_wav's messages give the request body ("recording: truncated WAV: ...").
constexpr std::string_view kRecordingName = "recording";

bool is_wav_content_type(std::string_view content_type) {
  std::string lower(content_type.substr(0, content_type.find(';')));
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  while (!lower.empty() && lower.back() == ' ') lower.pop_back();
  return lower == "audio/wav" || lower == "audio/x-wav" || lower == "audio/wave" || lower == "audio/vnd.wave";
}

const char* hearing_name(speech::Hearing hearing) {
  switch (hearing) {
    case speech::Hearing::Command: return "command";
    case speech::Hearing::Silence: return "silence";
    case speech::Hearing::NothingHeard: return "nothing_heard";
    case speech::Hearing::LowConfidence: return "low_confidence";
  }
  return "nothing_heard";
}

// `value` to `per_unit` steps (1000: thousandths), so that the JSON says 1.91 and not 1.9100000000000001.
double rounded(double value, double per_unit) { return std::round(value * per_unit) / per_unit; }

std::string unavailable_reason(const SpeechInput& speech) {
  return speech.unavailable.empty() ? "this server was started without speech recognition" : speech.unavailable;
}

}  // namespace

ApiResponse api_speech(const SpeechInput& speech, const ServerOptions& options) {
  if (!speech.recognizer)
    return {200, json({{"available", false}, {"reason", unavailable_reason(speech)}}).dump() + "\n"};
  return {200, json({{"available", true},
                     {"sample_rate", speech::kSampleRate},
                     {"max_bytes", options.max_audio_bytes},
                     {"max_seconds", speech::kMaxSeconds}})
                       .dump() +
                   "\n"};
}

ApiResponse api_transcribe(const SpeechInput& speech, const Compiler& compiler, const ServerOptions& options,
                           std::string_view content_type, std::string_view body) {
  if (!speech.recognizer)
    return server::error_response(501, "no speech input on this server: " + unavailable_reason(speech));
  if (!is_wav_content_type(content_type))
    return server::error_response(415, "Content-Type must be audio/wav (a WAV recording; got \"" +
                                           std::string(content_type.substr(0, 100)) + "\")");
  if (body.size() > options.max_audio_bytes) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.0f", static_cast<double>(options.max_audio_bytes) / (2.0 * speech::kSampleRate));
    return server::error_response(413, "the recording is " + std::to_string(body.size()) + " bytes; at most " +
                                           std::to_string(options.max_audio_bytes) + " are allowed (" + seconds +
                                           " s of 16 kHz mono 16-bit audio)");
  }
  speech::HeardCommand chosen;
  try {
    chosen = speech::hear_command(*speech.recognizer, compiler, body, kRecordingName);
  } catch (const speech::AudioError& e) {
    return server::error_response(400, e.what());
  }
  const speech::Transcript& heard = chosen.heard;
  json out = {{"ok", heard.usable()},
              {"hearing", hearing_name(heard.hearing)},
              {"heard", heard.words},
              {"command", heard.command},
              {"confidence", rounded(heard.confidence, 1000)},
              {"seconds", rounded(heard.audio_seconds, 100)},
              {"hypothesis", chosen.chosen + 1}};  // 1: the recognizer's best; more: the best did not compile
  // Well-formed audio that holds no usable command is 422: the page shows why and compiles nothing.
  if (!heard.usable()) out["error"] = heard.problem;
  return {heard.usable() ? 200 : 422, out.dump(-1, ' ', false, json::error_handler_t::replace) + "\n"};
}

}  // namespace nlbtc
