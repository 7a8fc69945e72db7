// The compiler as a judge of the recognizer's hypotheses (include/nlbtc/speech_command.hpp).
#include "nlbtc/speech_command.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace nlbtc::speech {

HeardCommand choose_command(const Compiler& compiler, const Transcript& heard, double min_confidence,
                            std::string_view source_name) {
  HeardCommand out;
  out.heard = heard;
  if (heard.alternatives.empty() || heard.hearing == Hearing::Silence) return out;
  const std::string name = std::string(source_name) + " (heard)";
  std::vector<std::optional<CompileResult>> compiled(heard.alternatives.size());
  std::optional<std::size_t> first_tree;  // the best hypothesis that compiles
  for (std::size_t k = 0; k < heard.alternatives.size(); ++k) {
    CompileResult result = compiler.compile_text(heard.alternatives[k].command, name);
    if (result.ok() && result.has_output()) {
      if (!first_tree) first_tree = k;
      compiled[k] = std::move(result);
    } else if (k == 0) {
      compiled[k] = std::move(result);  // kept to show its errors
    }
  }
  // What the robot would do is the tree, not the words: hypotheses that differ only where the tree does not
  // ("move one meter to the right" / "move one meters to the right") are one reading of the recording, so the
  // tree is as sure as all of them together. Measured on 2,540 espeak-ng and flite recordings
  // (bench/speech/README.md): 25 more right trees and 56 fewer wrong ones than judging each hypothesis alone.
  if (first_tree) {
    const std::string& tree = compiled[*first_tree]->xml;
    double tree_confidence = 0;
    for (std::size_t k = *first_tree; k < compiled.size(); ++k)
      if (compiled[k] && compiled[k]->ok() && compiled[k]->xml == tree) tree_confidence += heard.alternatives[k].confidence;
    tree_confidence = std::min(tree_confidence, 1.0);
    if (tree_confidence >= min_confidence) {
      out.chosen = *first_tree;
      out.heard = choose(heard, *first_tree, 0);
      out.heard.confidence = tree_confidence;
      out.result = std::move(compiled[*first_tree]);
      return out;
    }
    if (*first_tree == 0) {  // the best compiles but its tree is unsure: refused with the tree's confidence
      Transcript unsure = heard;
      unsure.alternatives[0].confidence = tree_confidence;
      out.heard = choose(unsure, 0, min_confidence);
      out.heard.alternatives = heard.alternatives;
      return out;
    }
  }
  // No sure tree: the best hypothesis, refused when unsure, else compiled to show its errors. A later
  // hypothesis that compiles only to an unsure tree is not taken in its place.
  out.chosen = 0;
  out.heard = choose(heard, 0, min_confidence);
  if (out.heard.usable()) out.result = std::move(compiled[0]);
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
