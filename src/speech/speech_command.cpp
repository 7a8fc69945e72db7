// The compiler as a judge of the recognizer's hypotheses (include/nlbtc/speech_command.hpp).
#include "nlbtc/speech_command.hpp"

#include <string>

namespace nlbtc::speech {

HeardCommand choose_command(const Compiler& compiler, const Transcript& heard, double min_confidence,
                            std::string_view source_name) {
  HeardCommand out;
  out.heard = heard;
  if (heard.alternatives.empty() || heard.hearing == Hearing::Silence) return out;
  const std::string name = std::string(source_name) + " (heard)";
  std::optional<CompileResult> best_result;  // the best hypothesis compiled, when it was a candidate
  for (std::size_t k = 0; k < heard.alternatives.size(); ++k) {
    if (heard.alternatives[k].confidence < min_confidence) continue;
    CompileResult result = compiler.compile_text(heard.alternatives[k].command, name);
    if (result.ok() && result.has_output()) {
      out.chosen = k;
      out.heard = choose(heard, k, min_confidence);
      out.result = std::move(result);
      return out;
    }
    if (k == 0) best_result = std::move(result);
  }
  // None compiles: the best hypothesis, refused when unsure, else compiled to show its errors.
  out.chosen = 0;
  out.heard = choose(heard, 0, min_confidence);
  if (out.heard.usable()) out.result = std::move(best_result);
  return out;
}

HeardCommand hear_command(const Recognizer& recognizer, const Compiler& compiler, const Audio& audio,
                          std::string_view name) {
  return choose_command(compiler, recognizer.transcribe(audio), recognizer.options().min_confidence, name);
}

HeardCommand hear_command(const Recognizer& recognizer, const Compiler& compiler, std::string_view wav_bytes,
                          std::string_view name) {
  return hear_command(recognizer, compiler, decode_wav(wav_bytes, name), name);
}

}  // namespace nlbtc::speech
