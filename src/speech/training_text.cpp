// The LM's training text: corpus utterances with their placeholders filled by
// values of the right kind, plus the operator phrase patterns, each filled
// several times. A seeded generator of our own (not <random>'s distributions,
// whose output differs between standard libraries) keeps it deterministic.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "nlbtc/speech_model.hpp"
#include "split_words.hpp"

namespace nlbtc::speech {
namespace {

// splitmix64: small, fast, the same everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }

 private:
  std::uint64_t state_;
};

using detail::split_words;

std::string located(const SourceFile& file, int line, int column, const std::string& message) {
  return file.name() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + message;
}

bool is_class_name(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isupper(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

bool is_index_token(std::string_view w, char prefix) {
  if (w.size() < 2 || w[0] != prefix) return false;
  for (std::size_t i = 1; i < w.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(w[i]))) return false;
  return true;
}

// A value class is a list of alternatives, each a list of words and $CLASS references.
using Alternatives = std::vector<std::vector<std::string>>;

// A value's weight, written last ("go *4": drawn four times as often as a value without one), taken off `words`
// (the words of `value`, which starts at `column` of `line`).
std::size_t take_weight(std::vector<std::string>& words, std::string_view value, const SourceFile& values, int line,
                        int column) {
  if (words.empty() || words.back()[0] != '*') return 1;
  const std::string& mark = words.back();
  column += static_cast<int>(value.rfind('*'));
  std::size_t weight = 0;
  const bool digits = mark.size() > 1 && mark.size() <= 4 &&
                      std::all_of(mark.begin() + 1, mark.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  if (digits) weight = std::stoul(mark.substr(1));
  if (weight < 1 || weight > 100)
    throw SpeechModelError(located(values, line, column, "expected a weight *N with N from 1 to 100, found '" + mark + "'"));
  words.pop_back();
  return weight;
}

class Filler {
 public:
  Filler(const SourceFile& values, std::uint64_t seed) : rng_(seed) {
    std::istringstream in(values.text());
    int number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      const std::size_t first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      const std::size_t colon = line.find(':');
      const std::string name = colon == std::string::npos ? "" : line.substr(first, colon - first);
      if (!is_class_name(name))
        throw SpeechModelError(located(values, number, static_cast<int>(first) + 1,
                                       "expected 'CLASS: value | value' with CLASS in capitals, found '" + line + "'"));
      Alternatives& alternatives = classes_[name];
      std::string rest = line.substr(colon + 1);
      std::size_t at = 0;
      while (at <= rest.size()) {
        const std::size_t bar = std::min(rest.find('|', at), rest.size());
        const std::string_view value = std::string_view(rest).substr(at, bar - at);
        std::vector<std::string> words = split_words(value);
        const int column = static_cast<int>(colon + 2 + at);
        const std::size_t weight = take_weight(words, value, values, number, column);
        if (words.empty()) throw SpeechModelError(located(values, number, column, "empty value in class " + name));
        // Drawn uniformly from the list, so a value of weight N is listed N times.
        alternatives.insert(alternatives.end(), weight, words);
        at = bar + 1;
      }
    }
  }

  bool defines(const std::string& name) const { return name == "NUMBER" || classes_.count(name) != 0; }

  // Whether `word` alone is one of class `name`'s values.
  bool has_value(const std::string& name, const std::string& word) const {
    const auto found = classes_.find(name);
    return found != classes_.end() && std::any_of(found->second.begin(), found->second.end(),
                                                  [&](const std::vector<std::string>& v) { return v == std::vector{word}; });
  }

  // Appends one filling of `pattern` (words and $CLASS) to `out`.
  void fill(const std::vector<std::string>& pattern, std::vector<std::string>& out, int depth = 0) {
    for (const std::string& token : pattern) {
      if (token.size() < 2 || token[0] != '$') {
        out.push_back(token);
        continue;
      }
      const std::string name = token.substr(1);
      if (name == "NUMBER") {
        for (std::string& w : split_words(random_number())) out.push_back(std::move(w));
        continue;
      }
      const auto found = classes_.find(name);
      if (found == classes_.end() || depth > 8) throw SpeechModelError("value class $" + name + " is " +
                                                        (depth > 8 ? "defined in terms of itself" : "not defined"));
      fill(found->second[rng_.below(found->second.size())], out, depth + 1);
    }
  }

 private:
  // Numbers as operators say them: mostly small, some round tens, some larger, some decimals.
  std::string random_number() {
    const std::size_t kind = rng_.below(100);
    std::string digits;
    // The teens get a share of their own, half of each round ten's: with none, "fifteen" was ten times less
    // likely than "fifty" and "nose up fifteen degrees" was heard as fifty (8 wrong trees on the Klatt bench);
    // an equal share made "ninety" heard as "nineteen" (bench/speech/README.md).
    if (kind < 41) {
      digits = std::to_string(1 + rng_.below(12));
    } else if (kind < 45) {
      digits = std::to_string(13 + rng_.below(8));
    } else if (kind < 65) {
      digits = std::to_string(10 * (1 + rng_.below(18)));
    } else if (kind < 75) {
      digits = std::to_string(13 + rng_.below(90));
    } else if (kind < 80) {
      digits = std::to_string(100 + 5 * rng_.below(60));
    } else if (kind < 95) {
      // Two draws in two statements: the operands of one `+` may be evaluated in either order, and
      // compilers for other CPUs choose differently (aarch64 wrote another LM than x86-64).
      const std::size_t whole = rng_.below(10);
      const std::size_t tenths = 1 + rng_.below(9);
      digits = std::to_string(whole) + "." + std::to_string(tenths);
    } else {
      digits = "-" + std::to_string(1 + rng_.below(10));
    }
    return number_to_words(digits);
  }

  std::map<std::string, Alternatives> classes_;
  Rng rng_;
};

// The class of placeholder `placeholder` (s0, s1 ...) in a logical form, from the
// schema port it fills: ( ACTION ( PARAM lambda ( $k ( sN ) ) ) ).
std::string placeholder_class(const std::vector<std::string>& lf, const std::string& placeholder, const Schema& schema) {
  for (std::size_t i = 0; i < lf.size(); ++i) {
    if (lf[i] != placeholder) continue;
    std::size_t lambda = i;
    while (lambda > 0 && lf[lambda] != "lambda") --lambda;
    if (lambda < 3) break;
    const std::string& param = lf[lambda - 1];
    const ActionSpec* action = schema.find_by_lf_name(lf[lambda - 3]);
    if (!action) break;
    const PortSpec* port = action->find_port_by_lf_name(param);
    if (action->find_direction_param(param) || (port && port->type != PortType::String)) return "$NUMBER";
    // The say action's words are messages; every other string names an object.
    return action->lf_name == "say" ? "$MESSAGE" : "$OBJECT";
  }
  return "$OBJECT";
}

bool is_plain_word(std::string_view w) {
  for (char c : w)
    if (!((c >= 'a' && c <= 'z') || c == '\'')) return false;
  return !w.empty();
}

std::vector<std::string> normalized_words(std::string_view utterance) {
  std::string text;
  for (char c : utterance) {
    const unsigned char u = static_cast<unsigned char>(c);
    text += std::isalnum(u) || c == '\'' || c == '.' ? static_cast<char>(std::tolower(u)) : ' ';
  }
  return split_words(text);
}

void add_filled(Filler& filler, const std::vector<std::string>& pattern, int samples, std::vector<WeightedSentence>& out) {
  const bool has_slot = std::any_of(pattern.begin(), pattern.end(), [](const std::string& w) { return w[0] == '$'; });
  if (!has_slot) {
    std::vector<std::string> words;
    filler.fill(pattern, words);
    out.push_back({std::move(words), static_cast<std::uint32_t>(samples)});
    return;
  }
  for (int k = 0; k < samples; ++k) {
    WeightedSentence sentence;
    filler.fill(pattern, sentence.words);
    out.push_back(std::move(sentence));
  }
}

}  // namespace

std::vector<WeightedSentence> speech_training_text(const SpeechModelSources& sources, const Schema& schema,
                                                   const PronouncingDictionary* known, std::size_t* dropped) {
  Filler filler(sources.values, sources.seed);
  for (const char* needed : {"MESSAGE", "OBJECT", "ROUTINE"})
    if (!filler.defines(needed))
      throw SpeechModelError(sources.values.name() + ": error: the value class " + needed +
                             " is not defined (corpus placeholders are filled from it)");
  std::vector<WeightedSentence> out;
  for (const Corpus& corpus : sources.corpora) {
    for (const Example& example : corpus.examples) {
      const std::vector<std::string> lf = split_words(example.logical_form);
      std::vector<std::string> pattern;
      for (const std::string& w : normalized_words(example.utterance)) {
        if (is_index_token(w, 's')) {
          std::string kind = placeholder_class(lf, w, schema);
          // The corpora write "grab s0" where an operator says "grab the net": without the article the LM
          // preferred "grab blue net" to what was said (bench/speech/README.md).
          if (kind == "$OBJECT" && filler.defines("OBJECT_SAID") &&
              (pattern.empty() || !filler.has_value("OBJECT_LEAD", pattern.back())))
            kind = "$OBJECT_SAID";
          pattern.push_back(std::move(kind));
        } else if (is_index_token(w, 'r')) {
          pattern.push_back("$ROUTINE");
        } else if (std::isdigit(static_cast<unsigned char>(w[0])) || w[0] == '.') {
          for (std::string& spoken : split_words(spoken_form(w))) pattern.push_back(std::move(spoken));
        } else {
          pattern.push_back(w);
        }
      }
      const bool unknown_word = known && std::any_of(pattern.begin(), pattern.end(), [known](const std::string& w) {
                                  return w[0] != '$' && !known->contains(w);
                                });
      if (unknown_word && dropped) ++*dropped;
      if (!pattern.empty() && !unknown_word) add_filled(filler, pattern, sources.samples_per_corpus_line, out);
    }
  }
  std::istringstream in(sources.phrases.text());
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const std::vector<std::string> pattern = split_words(line);
    if (pattern.empty() || pattern[0][0] == '#') continue;
    for (const std::string& w : pattern) {
      if (w[0] == '$' ? filler.defines(w.substr(1)) : is_plain_word(w)) continue;
      throw SpeechModelError(located(sources.phrases, number, static_cast<int>(line.find(w)) + 1,
                                     w[0] == '$' ? "the value class " + w + " is not defined in " + sources.values.name()
                                                 : "expected a lower-case word or $CLASS, found '" + w + "'"));
    }
    add_filled(filler, pattern, sources.samples_per_phrase, out);
  }
  return out;
}

SpeechModel build_speech_model(const SpeechModelSources& sources, const Schema& schema) {
  SpeechModel model;
  PronouncingDictionary dictionary;
  for (const SourceFile& file : sources.dictionaries) dictionary.add_entries(file.text());
  const std::vector<WeightedSentence> text =
      speech_training_text(sources, schema, &dictionary, &model.dropped_utterances);
  model.sentences = text.size();
  model.arpa = witten_bell_arpa(text, sources.order);
  std::set<std::string> vocabulary;
  for (const WeightedSentence& s : text) vocabulary.insert(s.words.begin(), s.words.end());
  model.vocabulary_size = vocabulary.size();
  for (const std::string& word : vocabulary) {
    std::vector<std::string> pronunciations;
    if (const std::vector<std::string>* known = dictionary.find(word)) {
      pronunciations = *known;
    } else {
      model.guessed_words.push_back(word);
      pronunciations.push_back(guess_pronunciation(word, dictionary));
    }
    // After every listed pronunciation, so a team dictionary's first stays first.
    if (sources.british_variants)
      for (std::size_t k = 0, listed = pronunciations.size(); k < listed; ++k)
        if (std::string british = british_pronunciation(word, pronunciations[k]);
            std::find(pronunciations.begin(), pronunciations.end(), british) == pronunciations.end())
          pronunciations.push_back(std::move(british));
    for (std::size_t k = 0; k < pronunciations.size(); ++k)
      model.dictionary += word + (k ? "(" + std::to_string(k + 1) + ")" : "") + " " + pronunciations[k] + "\n";
  }
  return model;
}

SpeechModelPaths speech_model_paths(const std::string& model_path) {
  std::string stem = model_path;
  const std::size_t slash = stem.find_last_of('/');
  const std::size_t dot = stem.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) stem.erase(dot);
  return {stem + ".lm", stem + ".dic", stem + ".means"};
}

SpeechModelPaths speech_model_paths(SpeechModelPaths given, const std::string& model_path) {
  const SpeechModelPaths beside = speech_model_paths(model_path);
  if (given.language_model.empty()) given.language_model = beside.language_model;
  if (given.dictionary.empty()) given.dictionary = beside.dictionary;
  std::error_code ec;
  if (given.acoustic_means == "none")
    given.acoustic_means.clear();
  else if (given.acoustic_means.empty() && std::filesystem::exists(beside.acoustic_means, ec))
    given.acoustic_means = beside.acoustic_means;
  return given;
}

}  // namespace nlbtc::speech
