// Recording a spoken command from a microphone (ALSA), for `nlbtc listen --mic`.
//
//   std::unique_ptr<FrameSource> mic = open_microphone("default");   // throws MicrophoneError
//   const Audio audio = record(*mic, rule);                          // 16 kHz mono 16-bit
//   recognizer.transcribe_wav(encode_wav(audio), "microphone")       // the same path as a WAV file
//
// ALSA (Debian: libasound2-dev) is optional at build time: without it
// microphone_available() is false and open_microphone throws saying what to
// install. record() works on any FrameSource, so tests feed it recorded frames.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "nlbtc/speech.hpp"

namespace nlbtc::speech {

class MicrophoneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where recorded samples come from: a capture device, or (tests) audio already recorded.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Fills the front of `samples` with 16 kHz mono samples, blocking until some
  // are there; returns how many (0: the source has ended). Throws MicrophoneError.
  virtual std::size_t read(std::span<std::int16_t> samples) = 0;
};

// Whether this build can record from ALSA.
bool microphone_available();
// The ALSA capture device `device` ("default", "null", "hw:1,0", "plughw:1", a PCM
// of ~/.asoundrc) at 16 kHz mono 16-bit, converted by ALSA where the hardware
// differs. Throws MicrophoneError naming the device and ALSA's reason.
std::unique_ptr<FrameSource> open_microphone(const std::string& device);

// When a recording ends. It always ends at `max_seconds`, when the source ends,
// or when `stop_requested` (polled about every 50 ms of audio) returns true.
struct RecordingRule {
  double max_seconds = 15;
  // Also end at the first pause of `pause_seconds` after speech began (no
  // terminal to press Enter at: record until the speaker stops).
  bool stop_at_pause = false;
  double pause_seconds = 1.0;
  std::function<bool()> stop_requested;
};

// Reads `source` until the rule ends the recording.
Audio record(FrameSource& source, const RecordingRule& rule);

// A FrameSource over samples already recorded (tests; a file replayed as if spoken).
class RecordedFrames : public FrameSource {
 public:
  explicit RecordedFrames(std::vector<std::int16_t> samples, std::size_t chunk = kSampleRate / 100)
      : samples_(std::move(samples)), chunk_(chunk) {}
  std::size_t read(std::span<std::int16_t> out) override;

 private:
  std::vector<std::int16_t> samples_;
  std::size_t chunk_;  // at most this many per read, as a device delivers periods
  std::size_t at_ = 0;
};

}  // namespace nlbtc::speech
