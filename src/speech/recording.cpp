// When a recording from a microphone ends: a key, a pause after speech, or the
// time limit. Independent of the device, so tests replay recorded frames.
#include <algorithm>
#include <cmath>

#include "nlbtc/microphone.hpp"

namespace nlbtc::speech {
namespace {

constexpr std::size_t kBlock = kSampleRate / 50;  // 20 ms: the unit the pause detector looks at
constexpr std::size_t kRead = kSampleRate / 20;   // 50 ms per read: how often a key press is noticed
// A block louder than this (about -40 dBFS), and four times the quietest block
// so far (the room's noise), is speech; three in a row begin an utterance, so
// a click does not.
constexpr double kSpeechRms = 300;
constexpr int kBlocksToBegin = 3;

double rms(std::span<const std::int16_t> block) {
  double energy = 0;
  for (const std::int16_t s : block) energy += static_cast<double>(s) * s;
  return block.empty() ? 0 : std::sqrt(energy / static_cast<double>(block.size()));
}

// Follows the recording block by block and says when the speaker has stopped.
class PauseDetector {
 public:
  explicit PauseDetector(double pause_seconds)
      : pause_blocks_(static_cast<std::size_t>(std::ceil(pause_seconds * kSampleRate / kBlock))) {}

  // true once a pause of the rule's length follows speech.
  bool add(std::span<const std::int16_t> block) {
    const double level = rms(block);
    noise_ = std::min(noise_, level);
    const bool loud = level > std::max(kSpeechRms, 4 * noise_);
    loud_run_ = loud ? loud_run_ + 1 : 0;
    if (loud_run_ >= kBlocksToBegin) speaking_ = true;
    quiet_run_ = loud ? 0 : quiet_run_ + 1;
    return speaking_ && quiet_run_ >= pause_blocks_;
  }

 private:
  std::size_t pause_blocks_;
  double noise_ = 1e9;
  int loud_run_ = 0;
  std::size_t quiet_run_ = 0;
  bool speaking_ = false;
};

}  // namespace

Audio record(FrameSource& source, const RecordingRule& rule) {
  Audio audio;
  const std::size_t limit = static_cast<std::size_t>(std::max(0.0, rule.max_seconds) * kSampleRate);
  PauseDetector pauses(rule.pause_seconds);
  std::size_t examined = 0;  // samples already given to the pause detector
  std::vector<std::int16_t> buffer(kRead);
  while (audio.samples.size() < limit) {
    if (rule.stop_requested && rule.stop_requested()) break;
    const std::size_t wanted = std::min(kRead, limit - audio.samples.size());
    const std::size_t got = source.read(std::span(buffer.data(), wanted));
    if (got == 0) break;
    audio.samples.insert(audio.samples.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(got));
    bool paused = false;
    while (examined + kBlock <= audio.samples.size() && !paused) {
      paused = pauses.add(std::span(audio.samples).subspan(examined, kBlock));
      examined += kBlock;
    }
    if (rule.stop_at_pause && paused) break;
  }
  return audio;
}

std::size_t RecordedFrames::read(std::span<std::int16_t> out) {
  const std::size_t n = std::min({out.size(), chunk_, samples_.size() - at_});
  std::copy_n(samples_.begin() + static_cast<std::ptrdiff_t>(at_), n, out.begin());
  at_ += n;
  return n;
}

}  // namespace nlbtc::speech
