// Speech to a compiled command: the recognizer's N best hypotheses
// (include/nlbtc/speech.hpp) judged by the compiler (include/nlbtc/compiler.hpp).
// A library above both, so that the recognizer never depends on the compiler.
//
//   const nlbtc::speech::Recognizer recognizer = nlbtc::speech::Recognizer::load(options);  // options.alternatives = 10
//   const nlbtc::speech::HeardCommand heard = nlbtc::speech::hear_command(recognizer, compiler, bytes, "command.wav");
//   show(heard.heard.words);
//   if (!heard.heard.usable()) refuse(heard.heard.problem);  else if (heard.result->ok()) write(heard.result->xml);
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

#include "nlbtc/compiler.hpp"
#include "nlbtc/speech.hpp"

namespace nlbtc::speech {

struct HeardCommand {
  // The chosen hypothesis. When a tree was chosen, heard.confidence is how sure that tree is: the summed
  // confidence of every hypothesis that compiles to it (the chosen words' own confidence is
  // heard.alternatives[chosen].confidence; heard.alternatives lists them all).
  Transcript heard;
  std::size_t chosen = 0;               // its index in heard.alternatives
  std::optional<CompileResult> result;  // the chosen hypothesis compiled; nullopt unless heard.usable()
};

// Chooses what was said among the hypotheses of `heard`: the best one the
// compiler compiles without an error (a hypothesis the text stage refuses, or
// with a unit that does not fit, is far more often a misrecognition than what
// the operator meant), when its tree is at least `min_confidence` sure counting
// every hypothesis that compiles to the same tree. Else nothing is compiled: the
// best hypothesis is Hearing::LowConfidence when it (or, if it compiles, its
// tree) is less than `min_confidence` sure, and otherwise compiled to show its
// errors; a later hypothesis whose tree is unsure is never taken in its place.
// A transcript that is not a command (silence, nothing heard) is returned as it is.
HeardCommand choose_command(const Compiler& compiler, const Transcript& heard, double min_confidence,
                            std::string_view source_name);

// Recognizes a WAV and chooses (throws AudioError for bytes that are not a WAV
// it reads, SpeechError if the decoder fails): the one call for a server.
HeardCommand hear_command(const Recognizer& recognizer, const Compiler& compiler, std::string_view wav_bytes,
                          std::string_view name);
HeardCommand hear_command(const Recognizer& recognizer, const Compiler& compiler, const Audio& audio,
                          std::string_view name);

}  // namespace nlbtc::speech
