// Text stage: turns what a person types into the anonymized token sequence the
// model was trained on ("move s0 feet in the x direction then say s1"), and
// remembers each value it took out (s0 -> 2.5, s1 -> "gate passed") with the
// bytes it came from. No dependency on the model.
//
// The word tables (spelling fixes, polite prefixes, connectors, trigger verbs)
// are documented in src/text/lexicon.cpp; every choice there was checked
// against the seed utterances.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/source.hpp"
#include "nlbtc/value.hpp"

namespace nlbtc::text {

// Half-open byte range [begin, end) into the text given to anonymize().
struct ByteRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  friend bool operator==(const ByteRange&, const ByteRange&) = default;
};

// One value taken out of the utterance; the k-th value is placeholder s<k>.
// Numbers keep the user's digits (a leading '+' dropped); number words get
// digits ("twenty five" -> 25, spelling "25"). Quoted strings are taken
// verbatim; unquoted phrases keep the user's case with spaces collapsed.
struct ExtractedValue {
  BoundValue value;
  ByteRange source;  // the whole value as written, quotes included
  // Numbers: the unit written with it, canonical ("m", "cm", "ft", "deg", "rad" ...;
  // empty: none or "units"), and the motion it was said with: the contract's
  // direction parameter ("forward", "down", "turn_left" ...; empty: none) and
  // whether the clause also named the axis ("move back 2 in the x direction").
  std::string unit;
  std::string direction;
  bool axis_named = false;
  // A pronoun ("grab it") read as a copy of the object named before it.
  bool from_pronoun = false;
};

// A run of tokens the model reads on its own: one step of a sequence, or the
// steps a construct binds together ("A otherwise B", "keep trying to A up to
// 3 times"). [begin, end) indexes Utterance::tokens; connectors between groups
// are in no group.
struct ClauseGroup {
  std::size_t begin = 0;
  std::size_t end = 0;
};

// "repeat 3 times: A, B, C" -- the count applies to every group from
// first_group to the end (the trailing body takes the rest of the command).
struct RepeatTail {
  long long count = 0;
  std::size_t first_group = 0;
  ByteRange source;
};

// "3 times", "twice": the count of a repeat/retry. How it reaches the model is
// AnonymizeOptions::counts; it is always listed here with its source.
struct RepeatCount {
  long long count = 0;
  ByteRange source;
};

struct TextError {
  std::size_t offset = 0;  // byte offset into the text; column = offset + 1
  std::string message;
};

enum class CountStyle {
  Literal,      // "3 times" stays the tokens "3 times" (number words -> digits)
  Placeholder,  // the count becomes a Number value too: "s1 times"
};

// A defined routine named in an utterance ("do patrol"): the model reads r<k>
// instead, k in order of first appearance in this utterance.
struct RoutineCall {
  std::string name;  // as defined (lower case)
  ByteRange source;  // the first mention
};

struct AnonymizeOptions {
  CountStyle counts = CountStyle::Literal;
  // "or else", "if that fails", "else", ... all become "otherwise".
  bool canonical_fallback = true;
  // "find the orange buoy": keep the article as the token "the" ("find the
  // s0", as in the seed's "go find the s0 in the pool"; "a"/"an" also read
  // "the"); the value never includes it. Off: "find s0".
  bool keep_articles = true;
  // Routine names defined so far (labels of earlier or later lines), lower case.
  std::vector<std::string> routines;
};

struct Utterance {
  std::vector<std::string> tokens;      // what the model reads
  std::vector<ExtractedValue> values;   // values[k] is s<k>
  std::vector<RepeatCount> counts;      // in order of appearance
  std::vector<RoutineCall> routines;    // routines[k] is r<k>
  std::optional<std::string> label;     // "patrol: ..." defines routine "patrol"
  ByteRange label_source;
  std::vector<ByteRange> token_sources;  // token_sources[i]: the text tokens[i] was read from
  // The clause groups in the order they run ("before you X, Y" runs Y first).
  std::vector<ClauseGroup> groups;
  std::optional<RepeatTail> repeat_tail;

  std::string joined() const;                  // tokens separated by single spaces
  std::vector<BoundValue> bound_values() const;  // for nlbtc::bind_placeholders
};

struct AnonymizeResult {
  Utterance utterance;  // best effort even when there are errors
  std::vector<TextError> errors;
  // Warnings: what a misspelt word was read as ("read \"mvoe\" as \"move\"").
  std::vector<TextError> notes;
  bool ok() const { return errors.empty(); }
};

// Never throws on bad input, linear in the input size. Errors: invalid UTF-8,
// control characters, unterminated quotes, numbers out of range.
AnonymizeResult anonymize(std::string_view text, const AnonymizeOptions& options = {});

// The same word normalization applied to an already anonymized utterance
// (its s<k> tokens are kept as they are): run it over training utterances so
// that the model trains on exactly what anonymize() produces at run time.
std::string normalize_anonymized(std::string_view utterance, const AnonymizeOptions& options = {});

// The text stage's verb table (src/text/lexicon.cpp), for the front end's
// refusal check: does a token the text stage produced name something a schema
// action does ("move", "find", "do" ...; not "open", "touch"); and all such
// verbs, for did-you-mean suggestions.
bool is_action_verb(std::string_view word);
std::vector<std::string> action_verbs();
// For a verb that moves or turns the robot ("dive", "surface", "rotate"), the
// words `said` with it completed by a distance or an angle ("pitch up" -> "pitch
// up 30 degrees"; a bare verb gets a direction where it needs one: "tilt" ->
// "tilt up 30 degrees"); nullopt for any other word. The front end's advice
// when such a verb comes without a number.
std::optional<std::string> motion_example(std::string_view verb, std::string_view said);
// Whether the model reads `token` as a unit: the text stage writes every unit as one of the seed's words
// ("meters", "feet", "inches", "degrees", "units").
bool is_unit_token(std::string_view token);

// Adds each error as a diagnostic on `line` of a file (column = offset + 1 +
// column_offset, for text that starts mid-line).
void report(const std::vector<TextError>& errors, int line, DiagnosticList& diagnostics,
            int column_offset = 0);

}  // namespace nlbtc::text
