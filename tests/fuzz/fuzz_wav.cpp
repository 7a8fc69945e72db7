// libFuzzer target for the WAV reader behind `nlbtc listen` and POST /api/transcribe
// (see README.md in this folder): any bytes either decode to 16 kHz samples or
// raise AudioError naming the input; nothing else may escape, and what decodes
// must survive encode_wav/decode_wav unchanged.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "nlbtc/speech.hpp"

namespace {

void check(bool condition) {
  if (!condition) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const nlbtc::speech::Audio audio = nlbtc::speech::decode_wav(bytes, "fuzz.wav");
    check(audio.source_rate >= 8000 && audio.source_rate <= 48000);
    const nlbtc::speech::Audio again = nlbtc::speech::decode_wav(nlbtc::speech::encode_wav(audio), "again.wav");
    check(again.samples == audio.samples && again.source_rate == nlbtc::speech::kSampleRate);
  } catch (const nlbtc::speech::AudioError& e) {
    check(std::string_view(e.what()).starts_with("fuzz.wav: "));
  }
  return 0;
}
