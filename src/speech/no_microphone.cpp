// Recording in a build without ALSA: every use says what is missing.
#include "nlbtc/microphone.hpp"

namespace nlbtc::speech {

bool microphone_available() { return false; }

std::unique_ptr<FrameSource> open_microphone(const std::string&) {
  throw MicrophoneError(
      "this nlbtc was built without ALSA, so it cannot record (Debian: apt-get install libasound2-dev, then "
      "configure again); or record with another program and pipe the WAV in: arecord -f S16_LE -r 16000 -c 1 "
      "-t wav -d 5 - | nlbtc listen -");
}

}  // namespace nlbtc::speech
