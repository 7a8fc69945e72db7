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
  std::optional<std::size_t> first_sure;
  std::optional<CompileResult> first_result;
  for (std::size_t k = 0; k < heard.alternatives.size(); ++k) {
    if (heard.alternatives[k].confidence < min_confidence) continue;
    CompileResult result = compiler.compile_text(heard.alternatives[k].command, name);
    if (result.ok() && result.has_output()) {
      out.chosen = k;
      out.heard = choose(heard, k, min_confidence);
      out.result = std::move(result);
      return out;
    }
    if (!first_sure) {
      first_sure = k;
      first_result = std::move(result);
    }
  }
  out.chosen = first_sure.value_or(0);
  out.heard = choose(heard, out.chosen, min_confidence);
  if (first_sure) out.result = std::move(first_result);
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
