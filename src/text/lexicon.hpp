// The word tables of the text stage. Multi-word entries are written with single
// spaces ("or else") and matched word by word.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace nlbtc::text::lexicon {

// "ft" after a number, as in "3ft": the unit word the seed uses; empty if the
// suffix is no unit (then "3d" stays one word).
std::string_view unit_suffix(std::string_view suffix);

// A typed spelling -> the spelling of the seed vocabulary; the word itself if
// it needs no fix. `after_number` enables the short unit forms ("m", "ft").
std::string_view respell(std::string_view word, bool after_number);

// The verb table (lexicon.cpp): any verb that starts a command, and those that
// name something a schema action does.
bool is_command_verb(std::string_view word);
bool names_action(std::string_view word);
bool is_article(std::string_view word);

// zero..nineteen -> 0..19, twenty..ninety -> 20..90.
std::optional<int> small_number_word(std::string_view word);
std::optional<int> tens_word(std::string_view word);

enum class ConnectorStrength {
  Strong,  // always ends a phrase value ("then", "otherwise")
  Weak,    // ends a phrase value only before a command ("and", "after", "next")
};

struct Connector {
  std::string_view words;
  std::string_view canonical;  // what the model reads
  ConnectorStrength strength;
  bool fallback;               // canonical only under AnonymizeOptions::canonical_fallback
};
std::span<const Connector> connectors();

std::span<const std::string_view> polite_prefixes();
// A polite prefix followed by this word stays: the seed has exactly that phrase.
std::span<const std::string_view> kept_polite_openings();
std::span<const std::string_view> filler_words();  // dropped anywhere: "please", "thanks"
// "if you can't": the clause it opens is the first step of a fallback.
std::span<const std::string_view> failure_condition_prefixes();
bool is_pronoun(std::string_view word);

enum class ValueKind {
  Words,   // say: any phrase
  Object,  // find / bring / grab: articles are not part of the value
  Clean,   // clean: like Object, but "this thing" means no value at all
};

struct Trigger {
  std::string_view words;
  ValueKind kind;
};
std::span<const Trigger> triggers();
// Words between a trigger and its value that the seed keeps ("item", "the thing", "me").
std::span<const std::string_view> qualifiers(ValueKind kind);
// Words that end an object phrase: "in the pool", "from the pool", "to me", ...
std::span<const std::string_view> object_tails();
// Ends an object phrase only as its last word: "clean the tools up", "grab the net object".
std::span<const std::string_view> object_final_words();
// Ends a speech phrase (not as its first word): "say hi to the judges".
std::span<const std::string_view> speech_tails();

}  // namespace nlbtc::text::lexicon
