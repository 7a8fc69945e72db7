// Recognizer in a build without PocketSphinx: every use says what is missing.
#include "nlbtc/speech.hpp"

namespace nlbtc::speech {

bool recognizer_available() { return false; }

struct Recognizer::Decoder {};

Recognizer Recognizer::load(const RecognizerOptions&) {
  throw SpeechError(
      "this nlbtc was built without PocketSphinx (Debian: apt-get install libpocketsphinx-dev libsphinxbase-dev "
      "pocketsphinx-en-us, then configure again)");
}

Transcript Recognizer::transcribe(const Audio&) const { throw SpeechError("no recognizer in this build"); }
std::vector<std::array<float, Recognizer::kCepstra>> Recognizer::cepstra(const Audio&) const {
  throw SpeechError("no recognizer in this build");
}

}  // namespace nlbtc::speech
