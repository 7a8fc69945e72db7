// Capture from an ALSA device (built only when ALSA is found).
#include <alsa/asoundlib.h>

#include "nlbtc/microphone.hpp"

namespace nlbtc::speech {
namespace {

// Latency ALSA may add between the microphone and us: short enough that a key
// press ends the recording promptly, long enough not to lose samples on a busy machine.
constexpr unsigned kLatencyMicroseconds = 200'000;

class AlsaCapture : public FrameSource {
 public:
  explicit AlsaCapture(const std::string& device) : device_(device) {
    if (const int e = snd_pcm_open(&pcm_, device.c_str(), SND_PCM_STREAM_CAPTURE, 0); e < 0)
      throw MicrophoneError("cannot open the ALSA capture device '" + device + "': " + snd_strerror(e) +
                            " (list them with `arecord -L`; choose one with --device)");
    // Resampling and channel mixing by ALSA's plug layer when the hardware records otherwise.
    if (const int e = snd_pcm_set_params(pcm_, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 1, kSampleRate,
                                         1, kLatencyMicroseconds);
        e < 0) {
      snd_pcm_close(pcm_);
      throw MicrophoneError("the ALSA device '" + device + "' cannot record 16 kHz mono 16-bit audio: " +
                            snd_strerror(e) + " (try plughw:CARD or default)");
    }
  }
  ~AlsaCapture() override { snd_pcm_close(pcm_); }
  AlsaCapture(const AlsaCapture&) = delete;
  AlsaCapture& operator=(const AlsaCapture&) = delete;

  std::size_t read(std::span<std::int16_t> samples) override {
    for (int attempt = 0; attempt < 3; ++attempt) {
      const snd_pcm_sframes_t got = snd_pcm_readi(pcm_, samples.data(), samples.size());
      if (got >= 0) return static_cast<std::size_t>(got);
      // An overrun (we were too slow) loses a few milliseconds; recover and go on.
      if (snd_pcm_recover(pcm_, static_cast<int>(got), 1) < 0)
        throw MicrophoneError("recording from '" + device_ + "' failed: " + snd_strerror(static_cast<int>(got)));
    }
    throw MicrophoneError("recording from '" + device_ + "' keeps failing (overruns)");
  }

 private:
  std::string device_;
  snd_pcm_t* pcm_ = nullptr;
};

}  // namespace

bool microphone_available() { return true; }

std::unique_ptr<FrameSource> open_microphone(const std::string& device) {
  return std::make_unique<AlsaCapture>(device);
}

}  // namespace nlbtc::speech
