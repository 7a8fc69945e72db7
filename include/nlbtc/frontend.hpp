// The natural-language front end: text stage -> model (constrained beam
// search) -> LF parser -> placeholder binding -> validation. One command per
// line; a file of commands is a mission.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/ast.hpp"
#include "nlbtc/nn.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::frontend {

// What an utterance makes available to the decoder: which values it holds
// (and whether each is a number), the repeat/retry counts it mentions, and how
// many known routines (r0, r1, ...) it names.
struct DecodeContext {
  std::vector<bool> value_is_number;  // value_is_number[k] for placeholder s<k>
  bool value_types_known = true;      // false for already anonymised text (eval): any port takes any value
  std::vector<long long> counts;
  int routines = 0;
  // A number said with its unit ("20 degrees", "3 feet"): never a string port's value. The text stage
  // reads names and speech as strings, so only a misheard or garbled command ("do loop 20 degrees")
  // puts a measurement where an object belongs (a search for a thing named "20 deg").
  std::vector<bool> value_is_measurement;  // empty: none is
};

// Builds the beam-search constraint for one utterance: the next token must keep
// the output a viable prefix of the LF grammar (asked of the Bison automaton,
// see analyze_lf_prefix) and of the schema — only action names at action
// positions, only the current action's unused parameters (its ports' LF names
// and the direction names of its axes, one parameter per axis), a lambda variable
// $k only for an unused value of the port's type and then exactly s<k>, only
// counts the utterance mentions, and </s> only once every value is used.
std::shared_ptr<const nn::Constraint> make_constraint(const nn::Vocabulary& target_vocabulary, const Schema& schema,
                                                      const DecodeContext& context);

struct Options {
  int beam = 5;
  int max_length = 0;  // 0: automatic (nn::DecodeOptions::max_length)
  bool constrained = true;
};

// Compiles every command of `file` (one per line; blank lines and '#' comments
// skipped; "name: command" defines a routine that other lines call by name).
// Every failing line is reported as FILE:LINE:COL with the utterance; lines that
// compiled are returned as forms whose range begins on their own line, so the
// XML back end names their trees Line<N>.
ast::Program compile_commands(const SourceFile& file, const nn::Model& model, const Schema& schema,
                              const Options& options, DiagnosticList& diagnostics);

// The decoded, still anonymised LF of one utterance (for eval and debugging);
// empty when decoding found nothing.
std::string decode_anonymized(std::string_view anonymized_utterance, const DecodeContext& context,
                              const nn::Model& model, const Schema& schema, const Options& options);

}  // namespace nlbtc::frontend
