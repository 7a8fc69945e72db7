// The speech recognizer's domain language model, generated from the robot's own
// language: the training corpora (utterance<TAB>LF, placeholders s0.. filled
// with values of the right kind), operator phrase patterns, and value classes
// (numbers said as words, units, objects, messages, routine names). Needs no
// recognizer: it writes an ARPA n-gram model and a pronunciation dictionary
// that PocketSphinx (include/nlbtc/speech.hpp) reads.
//
//   nlbtc::speech::SpeechModelSources sources = ...;       // corpora and files, read by the caller
//   nlbtc::speech::SpeechModel model = nlbtc::speech::build_speech_model(sources, schema);
//   write(model.arpa); write(model.dictionary);
//
// Deterministic: the same sources give byte-identical files.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/dataset.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::speech {

// A sentence of the LM's training text with how often it counts.
struct WeightedSentence {
  std::vector<std::string> words;
  std::uint32_t count = 1;
};

// An interpolated Witten-Bell n-gram model (order 1..4) over `sentences`,
// written as ARPA text: every seen n-gram with its interpolated probability and
// the back-off weight that makes the back-off form equal the interpolation.
// <s> and </s> are added around each sentence. Sorted, fixed precision:
// deterministic.
std::string witten_bell_arpa(const std::vector<WeightedSentence>& sentences, int order = 3);

// "250" -> "two hundred fifty", "2.5" -> "two point five", "-3" -> "minus three";
// digits only (and one '.', a leading '-'); anything else is returned unchanged.
std::string number_to_words(std::string_view number);
// The inverse over a transcript: runs of number words become digits
// ("dive two point five meters" -> "dive 2.5 meters", "a hundred" -> "100");
// every other word (and a "," for a pause) is kept as it is.
std::string words_to_numbers(std::string_view transcript);
// What a person says for a typed command: lower case, punctuation and quotes
// dropped, numbers as words, glued units split and spelled out ("250mm" ->
// "two hundred fifty millimeters", "°" / "deg" -> "degrees"). With `keep_pauses`,
// a comma or semicolon stays as a "," word: where a speaker pauses.
std::string spoken_form(std::string_view typed, bool keep_pauses = false);

// Pronunciations: a CMU-style dictionary ("word PH ON ES", "word(2) ..." variants).
class PronouncingDictionary {
 public:
  // Adds every entry of `text` (lines "word PHONES..."; ';;;' and '#' lines skipped);
  // an entry for a word already present adds a variant.
  void add_entries(std::string_view text);
  bool contains(const std::string& word) const { return entries_.count(word) != 0; }
  const std::vector<std::string>* find(const std::string& word) const;
  std::size_t size() const { return entries_.size(); }

 private:
  std::map<std::string, std::vector<std::string>> entries_;
};

// A pronunciation for a word no dictionary has: the word split into dictionary
// words ("declutter" -> "de" + "clutter"), else spelled by letter-to-sound rules.
std::string guess_pronunciation(const std::string& word, const PronouncingDictionary& dictionary);

// The pronunciation a speaker of southern British English gives a US (cmudict) one, or the same when it has
// none of their differences: no R after a vowel unless a vowel follows ("forward" F AO W AH D, "near" N IH AH),
// ER as AH, the nearest vowel without the R colouring ("meters" M IY T AH Z, "turn" T AH N), the LOT vowel AA
// as AO when no R follows ("stop" S T AO P), and for the BATH words ("after", "pass", "half", ...) AE as AA. PocketSphinx's en-us model was
// trained on US speech; a British speaker's words are matched better through these alternates, and a US
// speaker's still by the cmudict ones.
std::string british_pronunciation(const std::string& word, const std::string& phones);

struct SpeechModelSources {
  // Utterance / LF examples (seed, generated), read and corrected by the caller (read_corpus, apply_corrections):
  // a placeholder is filled by the kind of the port its LF gives it, so a mislabelled LF says it wrongly.
  std::vector<Corpus> corpora;
  SourceFile phrases;               // operator phrase patterns with $CLASS slots, one per line
  SourceFile values;                // "CLASS: value | value" lines ($CLASS allowed inside values)
  std::vector<SourceFile> dictionaries;  // team dictionaries first (they win), then PocketSphinx's cmudict
  int order = 3;
  // Fillings drawn per corpus utterance and per phrase pattern. Ten times stop 24's 2 and 200: with those,
  // another fill seed changed what 57-73 of 280 tuning recordings were heard as and could lose "dive two
  // meters"; with these, 30 (bench/speech/README.md).
  int samples_per_corpus_line = 20;
  int samples_per_phrase = 2000;
  std::uint64_t seed = 13;
  bool british_variants = true;      // each word also gets british_pronunciation's variant, when it differs
};

struct SpeechModel {
  std::string arpa;
  std::string dictionary;                  // one line per pronunciation of every LM word
  std::vector<std::string> guessed_words;  // words pronounced by guess_pronunciation (add them to a team dictionary)
  std::size_t vocabulary_size = 0;
  std::size_t sentences = 0;
  std::size_t dropped_utterances = 0;      // corpus utterances with a word no dictionary has
};

// A malformed phrase or values line; what() names FILE:LINE:COL.
class SpeechModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Builds the LM text from the sources (each placeholder of a corpus utterance
// filled by the kind of its LF parameter in `schema`: a number port -> $NUMBER,
// the say action's string -> $MESSAGE, any other string -> $OBJECT, or
// $OBJECT_SAID when the values define it and the word before is none of
// OBJECT_LEAD's ("grab s0" is said "grab the net", "the item s0" as it stands);
// r0.. -> $ROUTINE), then the model and the dictionary. With `known`, a corpus utterance
// holding a word it lacks is left out (the seed's typos: "foward", "pelase") and
// counted in `*dropped`; words of the phrases and values are always kept.
std::vector<WeightedSentence> speech_training_text(const SpeechModelSources& sources, const Schema& schema,
                                                   const PronouncingDictionary* known = nullptr,
                                                   std::size_t* dropped = nullptr);
SpeechModel build_speech_model(const SpeechModelSources& sources, const Schema& schema);

// The files of a speech model beside a model file: robot.nlbtc -> robot.lm / robot.dic / robot.means.
struct SpeechModelPaths {
  std::string language_model;
  std::string dictionary;
  std::string acoustic_means;  // RecognizerOptions::acoustic_means; empty: the acoustic model's own
};
SpeechModelPaths speech_model_paths(const std::string& model_path);
// `given` with each empty path taken from speech_model_paths(model_path): what
// --speech-lm / --speech-dict / --acoustic-means the user left out comes from
// beside the model. The means are optional: taken from beside the model only
// where that file exists, and "none" means the acoustic model's own (empty).
SpeechModelPaths speech_model_paths(SpeechModelPaths given, const std::string& model_path);

}  // namespace nlbtc::speech
