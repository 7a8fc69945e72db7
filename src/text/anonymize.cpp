// From typed text to the seed's anonymized form. Decisions (see also lexicon.cpp):
// - Numbers are always values, wherever they stand, except a repeat count
//   ("3 times", "twice"), which AnonymizeOptions::counts controls.
// - After a speech verb (say, speak, tell me, utter, ...) the value is the
//   phrase up to the next connector; numbers and number words inside it are
//   text ("say 3 cheers" -> "3 cheers"). Articles belong to speech.
// - After find / bring / grab / clean verbs the value is the object phrase
//   without a leading article and without a tail the seed keeps as words
//   ("in the pool", "to me", a final "up" / "object").
// - Speech ends before an addressee, as in the seed: "say hi to the judges"
//   -> "hi". To say "welcome to the pool", quote it.
// - "and", "after", "next", "or" end a phrase only before a command verb, so
//   "say salt and pepper then ..." keeps "salt and pepper" (quote to be sure).
// - A comma, semicolon or sentence end before a command verb reads as "then",
//   before a number as "and" ("move 1 in the x direction, 2 in the y direction").
// - Quoted text is one value, never split, never lower-cased.
#include <algorithm>
#include <charconv>
#include <span>

#include "canonical.hpp"
#include "lexer.hpp"
#include "lexicon.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/text.hpp"

namespace nlbtc::text {
namespace {

using detail::Item;
using detail::ItemKind;
using lexicon::ConnectorStrength;
using lexicon::ValueKind;

enum class Mode {
  Anonymize,      // typed text: take values out
  NormalizeOnly,  // already anonymized text: s<k> stay, nothing is taken out
};

bool is_placeholder_word(std::string_view word) { return classify_lf_token(word) == Terminal::Placeholder; }

bool is_connector_token(std::string_view token) {
  for (const auto& connector : lexicon::connectors())
    if (connector.canonical == token || connector.words == token) return true;
  return token == "addition";
}

bool is_ascii_identifier(std::string_view word) {
  if (word.empty()) return false;
  return std::all_of(word.begin(), word.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// Built by append: GCC 12 -O3 warns (-Wrestrict, a false positive) on "-" + s.
std::string negated(const std::string& spelling) {
  std::string out;
  out.reserve(spelling.size() + 1);
  out.push_back('-');
  out.append(spelling);
  return out;
}

struct NumberWords {
  std::size_t consumed = 0;
  double value = 0.0;
  std::string spelling;
};

class Scanner {
 public:
  Scanner(std::string_view text, const AnonymizeOptions& options, Mode mode)
      : text_(text), options_(options), mode_(mode) {}

  AnonymizeResult run() {
    detail::ErrorSink sink(result_.errors);
    detail::LexedText lexed = detail::lex(text_, sink);
    unusable_ = std::move(lexed.unusable);
    items_ = std::move(lexed.items);
    respell_words();
    if (mode_ == Mode::Anonymize) merge_number_words();
    detail::fix_typos(items_, result_.notes);
    detail::canonicalize(items_, mode_ == Mode::NormalizeOnly);
    std::size_t i = take_label();
    while (i < items_.size()) {
      current_source_ = items_[i].source;
      i = step(i);
    }
    segment();
    return std::move(result_);
  }

 private:
  // ---- preparation -------------------------------------------------------

  void respell_words() {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      Item& item = items_[i];
      if (item.kind != ItemKind::Word) continue;
      const bool after_number = i > 0 && items_[i - 1].kind == ItemKind::Number;
      const std::string_view fixed = lexicon::respell(item.text, after_number);
      if (fixed != item.text) item.text = std::string(fixed);
    }
  }

  bool word_is(std::size_t k, std::string_view word) const {
    return k < items_.size() && items_[k].kind == ItemKind::Word && items_[k].text == word;
  }

  std::optional<int> small_at(std::size_t k) const {
    if (k >= items_.size() || items_[k].kind != ItemKind::Word) return std::nullopt;
    return lexicon::small_number_word(items_[k].text);
  }

  std::optional<int> tens_at(std::size_t k) const {
    if (k >= items_.size() || items_[k].kind != ItemKind::Word) return std::nullopt;
    return lexicon::tens_word(items_[k].text);
  }

  // zero .. one hundred, "a hundred", "twenty five", "two point five", "half",
  // "two and a half", "minus three", "minus 3".
  std::optional<NumberWords> number_words_at(std::size_t i) const {
    std::size_t k = i;
    const bool negative = word_is(k, "minus") || word_is(k, "negative");
    if (negative) ++k;
    if (negative && k < items_.size() && items_[k].kind == ItemKind::Number && items_[k].text[0] != '-')
      return NumberWords{2, -items_[k].number, negated(items_[k].text)};
    std::string spelling;
    if ((word_is(k, "a") || word_is(k, "one")) && word_is(k + 1, "hundred")) {
      spelling = "100", k += 2;
    } else if (word_is(k, "hundred")) {
      spelling = "100", k += 1;
    } else if (word_is(k, "half") && (word_is(k + 1, "a") || word_is(k + 1, "an")) && k + 2 < items_.size() &&
               unit_word_for_one(items_[k + 2].text)) {
      spelling = "0.5", k += 2;  // "dive half a meter"
    } else if ((word_is(k, "a") || word_is(k, "an")) && k + 1 < items_.size() && unit_word_for_one(items_[k + 1].text)) {
      spelling = "1", k += 1;  // "go up a meter", "turn an extra degree": one of the unit
    } else if (word_is(k, "a") && word_is(k + 1, "half")) {
      spelling = "0.5", k += 2;
    } else if (word_is(k, "half")) {
      spelling = "0.5", k += 1;
    } else if (auto tens = tens_at(k)) {
      int value = *tens;
      ++k;
      if (auto unit = small_at(k); unit && *unit >= 1 && *unit <= 9) value += *unit, ++k;
      spelling = std::to_string(value);
    } else if (auto small = small_at(k)) {
      spelling = std::to_string(*small);
      ++k;
    } else {
      return std::nullopt;
    }
    if (spelling != "0.5") {
      if (word_is(k, "point") && small_at(k + 1).value_or(10) <= 9) {
        spelling.push_back('.');
        ++k;
        while (small_at(k).value_or(10) <= 9) spelling += std::to_string(*small_at(k++));
      } else if (word_is(k, "and") && word_is(k + 1, "a") && word_is(k + 2, "half")) {
        spelling += ".5";
        k += 3;
      }
    }
    if (negative) spelling = negated(spelling);
    double value = 0.0;
    std::from_chars(spelling.data(), spelling.data() + spelling.size(), value);
    return NumberWords{k - i, value, spelling};
  }

  // Unit words that "a" / "an" may count: spelled out, so "a m" or "an in" is no number.
  static bool unit_word_for_one(std::string_view word) {
    for (std::string_view unit : {"meters", "meter", "metre", "foot", "feet", "yard", "inches", "inch", "degrees",
                                  "radian", "centimeters", "centimeter", "centimetre", "millimeter", "millimetre",
                                  "kilometer", "kilometre"})
      if (word == unit) return true;
    return false;
  }

  void merge_number_words() {
    std::vector<Item> merged;
    merged.reserve(items_.size());
    for (std::size_t i = 0; i < items_.size();) {
      if (auto number = number_words_at(i)) {
        const std::size_t last = i + number->consumed - 1;
        Item merged_number;
        merged_number.kind = ItemKind::Number;
        merged_number.text = number->spelling;
        merged_number.number = number->value;
        merged_number.source = ByteRange{items_[i].source.begin, items_[last].source.end};
        merged.push_back(std::move(merged_number));
        i += number->consumed;
        if (i < items_.size() && items_[i].kind == ItemKind::Word)  // "a foot": the unit's spelling after a number
          items_[i].text = std::string(lexicon::respell(items_[i].text, true));
      } else {
        merged.push_back(std::move(items_[i++]));
      }
    }
    items_ = std::move(merged);
  }

  // "patrol: move 5 feet ..." names a routine; the label is not for the model.
  std::size_t take_label() {
    if (items_.size() < 3 || items_[0].kind != ItemKind::Word || items_[1].kind != ItemKind::Punct ||
        items_[1].text != ":")
      return 0;
    // "say: hello" is speech, not a routine named "say"; "search: ..." may name one.
    const std::string& word = items_[0].text;
    std::size_t length = 0;
    const auto* trigger = trigger_at(0, length);
    const bool speech = trigger != nullptr && trigger->kind == ValueKind::Words;
    if (!is_ascii_identifier(word) || speech || connector_at(0, length) != nullptr || is_placeholder_word(word))
      return 0;
    result_.utterance.label = word;
    result_.utterance.label_source = items_[0].source;
    return 2;
  }

  // ---- matching ----------------------------------------------------------

  // How many items the words of `pattern` cover at k, or 0.
  std::size_t match(std::size_t k, std::string_view pattern) const {
    std::size_t count = 0;
    while (!pattern.empty()) {
      const std::size_t space = pattern.find(' ');
      const std::string_view word = pattern.substr(0, space);
      if (!word_is(k + count, word)) return 0;
      ++count;
      pattern = space == std::string_view::npos ? std::string_view{} : pattern.substr(space + 1);
    }
    return count;
  }

  template <typename Range>
  std::size_t longest_match(std::size_t k, const Range& patterns) const {
    std::size_t best = 0;
    for (std::string_view pattern : patterns) best = std::max(best, match(k, pattern));
    return best;
  }

  // The first entry of a longest-first table whose words stand at k.
  template <typename Entry>
  const Entry* first_match(std::size_t k, std::span<const Entry> table, std::size_t& length) const {
    for (const Entry& entry : table)
      if (std::size_t n = match(k, entry.words)) {
        length = n;
        return &entry;
      }
    return nullptr;
  }

  const lexicon::Connector* connector_at(std::size_t k, std::size_t& length) const {
    return first_match(k, lexicon::connectors(), length);
  }

  const lexicon::Trigger* trigger_at(std::size_t k, std::size_t& length) const {
    return first_match(k, lexicon::triggers(), length);
  }

  // Looks past at most a few polite words ("and please could you say"), so a
  // megabyte of "please" stays linear.
  bool starts_command(std::size_t k) const {
    for (int skipped = 0; skipped < 4; ++skipped) {
      if (k >= items_.size() || items_[k].kind != ItemKind::Word) return false;
      if (lexicon::is_command_verb(items_[k].text)) return true;
      const std::size_t n = longest_match(k, lexicon::polite_prefixes());
      if (n == 0) return false;
      k += n;
    }
    return false;
  }

  // The seed runs commands together without a connector ("say s3 do the goal
  // task", "say s3 bring thing s4"); inside a phrase only these shapes end it:
  // a command verb before a number ("say hello move 3 feet"), a task
  // ("do the gate task"), an object verb with its seed qualifier ("bring thing").
  bool unmistakable_command_at(std::size_t k) const {
    const std::string& word = items_[k].text;
    if (!lexicon::is_command_verb(word)) return false;
    if (k + 1 < items_.size() && items_[k + 1].kind == ItemKind::Number) return true;
    if (word == "do" || word == "perform" || word == "execute" || word == "complete") {
      const std::size_t task = word_is(k + 1, "the") ? k + 2 : k + 1;
      for (std::string_view name : {"gate", "goal", "competition", "pool", "flatten", "move"})
        if (word_is(task, name)) return true;
      return false;
    }
    std::size_t length = 0;
    const auto* trigger = trigger_at(k, length);
    if (trigger == nullptr || trigger->kind == ValueKind::Words) return false;
    for (std::string_view qualifier : {"thing", "item", "object", "the thing", "target", "obj", "area"})
      if (match(k + length, qualifier)) return true;
    return false;
  }

  // A verb that takes an object, followed by one ("grab it", "find the red
  // buoy"), inside an object's name: the speaker (or the recognizer) left out
  // the "and". "find the marker grab it" is two steps, not an object named
  // "marker grab it"; a verb not followed by an article or a pronoun stays part
  // of the name ("find the grab handle").
  bool verb_and_object_at(std::size_t k) const {
    if (k >= items_.size() || items_[k].kind != ItemKind::Word || !lexicon::is_command_verb(items_[k].text))
      return false;
    std::size_t length = 0;
    const auto* trigger = trigger_at(k, length);
    if (trigger == nullptr || trigger->kind == ValueKind::Words) return false;
    const std::size_t next = k + length;
    if (next >= items_.size() || items_[next].kind != ItemKind::Word) return false;
    return lexicon::is_pronoun(items_[next].text) || lexicon::is_article(items_[next].text);
  }

  // After a weak connector: does a new clause start here ("and say ...",
  // "and if that fails ...")?
  bool clause_follows(std::size_t k) const {
    if (starts_command(k)) return true;
    // "find the buoy and photograph it": a word and a pronoun read as a verb and
    // its object, so the clause is one of its own (and refused if the verb is unknown)
    // instead of part of the name.
    if (k + 1 < items_.size() && items_[k].kind == ItemKind::Word && !lexicon::is_article(items_[k].text) &&
        !lexicon::is_pronoun(items_[k].text) && (word_is(k + 1, "it") || word_is(k + 1, "them")) && boundary_at(k + 2))
      return true;
    std::size_t length = 0;
    const auto* connector = connector_at(k, length);
    return connector != nullptr && connector->strength == ConnectorStrength::Strong;
  }

  // Does a clause boundary stand at k (end, punctuation, connector, command)?
  bool boundary_at(std::size_t k) const {
    for (int skipped = 0; skipped < 4 && k < items_.size(); ++skipped) {
      const std::size_t n = longest_match(k, lexicon::filler_words());
      if (n == 0) break;
      k += n;
    }
    if (k >= items_.size()) return true;
    const Item& item = items_[k];
    if (item.kind == ItemKind::Punct || item.kind == ItemKind::Quoted) return true;
    if (item.kind != ItemKind::Word) return count_at(k).has_value();
    std::size_t length = 0;
    if (const auto* connector = connector_at(k, length))
      return connector->strength == ConnectorStrength::Strong || clause_follows(k + length);
    return starts_command(k) || count_at(k).has_value();
  }

  struct Count {
    long long count = 0;
    std::size_t items = 0;  // items covered before "times" (or the word "twice")
    bool word_form = false;
  };

  std::optional<Count> count_at(std::size_t k) const {
    if (k >= items_.size()) return std::nullopt;
    const Item& item = items_[k];
    if (item.kind == ItemKind::Number) {
      if (!word_is(k + 1, "times")) return std::nullopt;
      if (item.text.find_first_not_of("0123456789") != std::string::npos || item.number > 1e9) return std::nullopt;
      return Count{static_cast<long long>(item.number), 1, false};
    }
    if (word_is(k, "twice")) return Count{2, 1, true};
    if (word_is(k, "thrice")) return Count{3, 1, true};
    return std::nullopt;
  }

  // ---- emission ----------------------------------------------------------

  void push_token(std::string token) {
    result_.utterance.tokens.push_back(std::move(token));
    result_.utterance.token_sources.push_back(current_source_);
  }

  void pop_token() {
    result_.utterance.tokens.pop_back();
    result_.utterance.token_sources.pop_back();
  }

  void emit_token(std::string token) {
    auto& tokens = result_.utterance.tokens;
    const bool command = lexicon::is_command_verb(token);
    if (pending_break_ && !tokens.empty() && !is_connector_token(tokens.back()) && command)
      push_token(std::string(next_step_connector()));
    if (clause_start_ || pending_break_) clause_opened_by_command_ = command;
    pending_break_ = false;
    clause_start_ = false;
    push_token(std::move(token));
  }

  // A motion or wait that has said all it needs ("move s0 in the x direction",
  // "yaw s0 degrees", "wait s0 seconds") followed by a command with no connector: the speaker
  // (or the recognizer, which hears no commas) ran two steps together. Only a
  // clause a command opened counts, so "within s0 seconds find ..." and
  // "every s0 seconds say ..." keep their prefix.
  bool step_complete_before(std::size_t k) const {
    const auto& tokens = result_.utterance.tokens;
    if (!clause_opened_by_command_ || tokens.empty() || !starts_command(k)) return false;
    const std::string& last = tokens.back();
    for (std::string_view end : {"direction", "axis", "degrees", "degree", "radians", "seconds", "second"})
      if (last == end) return true;
    return false;
  }

  void emit_value(BoundValue value, ByteRange source, const Item* number = nullptr, bool from_pronoun = false) {
    auto& utterance = result_.utterance;
    // "move 1 in the x direction, 2 in the y direction": the seed says "... and s1 in the y direction".
    if (pending_break_ && std::holds_alternative<ast::Number>(value) && !utterance.tokens.empty() &&
        !is_connector_token(utterance.tokens.back()))
      push_token("and");
    if (clause_start_) clause_opened_by_command_ = false;
    pending_break_ = false;
    clause_start_ = false;
    current_source_ = source;
    push_token(lf::placeholder_token(static_cast<int>(utterance.values.size())));
    ExtractedValue extracted;
    extracted.value = std::move(value);
    extracted.source = source;
    if (number != nullptr) {
      if (auto* bound = std::get_if<ast::Number>(&extracted.value)) bound->unit = number->unit;
      extracted.unit = number->unit;
      extracted.direction = number->direction;
      extracted.axis_named = number->axis_named;
    }
    extracted.from_pronoun = from_pronoun;
    utterance.values.push_back(std::move(extracted));
  }

  void emit_routine(const Item& item) {
    auto& routines = result_.utterance.routines;
    std::size_t index = 0;
    while (index < routines.size() && routines[index].name != item.text) ++index;
    if (index == routines.size()) routines.push_back(RoutineCall{item.text, item.source});
    emit_token(lf::routine_token(static_cast<int>(index)));
  }

  void emit_words(std::size_t k, std::size_t count) {
    for (std::size_t n = 0; n < count; ++n) {
      current_source_ = items_[k + n].source;
      emit_token(items_[k + n].text);
    }
  }

  std::size_t emit_count(std::size_t k, const Count& count) {
    const Item& item = items_[k];
    result_.utterance.counts.push_back(RepeatCount{count.count, item.source});
    if (options_.counts == CountStyle::Placeholder) {
      emit_value(ast::Number{static_cast<double>(count.count), std::to_string(count.count)}, item.source);
    } else {
      emit_token(std::to_string(count.count));
    }
    if (count.word_form) emit_token("times");
    return k + count.items;
  }

  // ---- scanning ----------------------------------------------------------

  std::size_t step(std::size_t i) {
    const Item& item = items_[i];
    switch (item.kind) {
      case ItemKind::Punct:
        if (item.text != ":") pending_break_ = true;
        clause_start_ = true;
        return i + 1;
      case ItemKind::Quoted:
        if (mode_ == Mode::NormalizeOnly) {
          emit_token(item.text);
        } else {
          emit_value(ast::String{item.text}, item.source);
        }
        return i + 1;
      case ItemKind::Number:
        if (auto count = count_at(i)) return emit_count(i, *count);
        if (mode_ == Mode::NormalizeOnly) {
          emit_token(item.text);
        } else {
          emit_value(ast::Number{item.number, item.text}, item.source, &item);
        }
        return i + 1;
      case ItemKind::Word:
        break;
    }
    if (std::find(options_.routines.begin(), options_.routines.end(), item.text) != options_.routines.end()) {
      emit_routine(item);
      return i + 1;
    }
    if (is_placeholder_word(item.text)) {
      if (mode_ == Mode::NormalizeOnly) {
        emit_token(item.text);
      } else {  // typed "s4" must not pose as a placeholder: it is a value of its own
        emit_value(ast::String{std::string(text_.substr(item.source.begin, item.source.end - item.source.begin))},
                   item.source);
      }
      return i + 1;
    }
    if (clause_start_) {
      if (std::size_t kept = longest_match(i, lexicon::kept_polite_openings())) {
        emit_words(i, kept - 1);  // the verb itself is read by the next step
        return i + kept - 1;
      }
      if (std::size_t n = longest_match(i, lexicon::polite_prefixes())) return i + n;
      if (std::size_t n = longest_match(i, lexicon::failure_condition_prefixes())) {
        failure_condition_ = true;
        return i + n;
      }
    }
    if (std::size_t n = longest_match(i, lexicon::filler_words())) return i + n;
    if (!clause_start_ && step_complete_before(i)) pending_break_ = true;
    std::size_t length = 0;
    if (const auto* connector = connector_at(i, length)) {
      const bool weak_fallback = connector->strength == ConnectorStrength::Weak && connector->fallback;
      if (!weak_fallback || clause_follows(i + length)) {
        const bool canonical = !connector->fallback || options_.canonical_fallback;
        if (canonical) {
          emit_connector(connector->canonical);
        } else {
          for (std::size_t n = 0; n < length; ++n) emit_connector(items_[i + n].text);
        }
        return i + length;
      }
    }
    if (auto count = count_at(i)) return emit_count(i, *count);
    if (const auto* trigger = trigger_at(i, length)) {
      emit_words(i, length);
      verb_source_ = ByteRange{items_[i].source.begin, items_[i + length - 1].source.end};
      // "pick the sample up" reads as the seed's "pick up the sample".
      const bool pick = trigger->words == "pick";
      if (pick) emit_token("up");
      return value_after(trigger->kind, i + length, pick);
    }
    emit_token(item.text);
    return i + 1;
  }

  // Connectors in a row say one thing: "if that fails then" -> "otherwise",
  // "and if it fails" -> "otherwise", ", and then" -> "then".
  // "then" after "if you can't A" reads "otherwise".
  std::string_view next_step_connector() {
    if (!failure_condition_) return "then";
    failure_condition_ = false;
    return "otherwise";
  }

  void emit_connector(std::string_view words) {
    auto& tokens = result_.utterance.tokens;
    if (words == "then") words = next_step_connector();
    const bool after_connector = !tokens.empty() && is_connector_token(tokens.back());
    if (words == "then" && after_connector) {
      pending_break_ = false;
      clause_start_ = true;
      return;
    }
    if (words == "otherwise" && after_connector && (tokens.back() == "and" || tokens.back() == "then"))
      pop_token();
    std::string_view rest = words;
    while (!rest.empty()) {
      const std::size_t space = rest.find(' ');
      push_token(std::string(rest.substr(0, space)));
      rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space + 1);
    }
    pending_break_ = false;
    clause_start_ = true;
  }

  bool phrase_stop(std::size_t k, ValueKind kind, std::size_t phrase_begin) const {
    if (k >= items_.size()) return true;
    const Item& item = items_[k];
    switch (item.kind) {
      case ItemKind::Quoted:
        return true;
      case ItemKind::Punct:
        return boundary_at(k + 1);
      case ItemKind::Number:
        return count_at(k).has_value();
      case ItemKind::Word:
        break;
    }
    std::size_t length = 0;
    if (const auto* connector = connector_at(k, length))
      if (connector->strength == ConnectorStrength::Strong || clause_follows(k + length)) return true;
    if (k > phrase_begin && unmistakable_command_at(k)) return true;
    if (count_at(k) && boundary_at(k + 1)) return true;
    for (std::string_view limit : {"up to", "at most"})
      if (std::size_t n = match(k, limit); n > 0 && count_at(k + n)) return true;
    if (std::size_t n = longest_match(k, lexicon::filler_words()); n > 0 && boundary_at(k + n)) return true;
    if (kind == ValueKind::Words) return k > phrase_begin && longest_match(k, lexicon::speech_tails()) > 0;
    if (k > phrase_begin && verb_and_object_at(k)) return true;
    if (longest_match(k, lexicon::object_tails()) > 0) return true;
    return k > phrase_begin && longest_match(k, lexicon::object_final_words()) > 0 && boundary_at(k + 1);
  }

  bool particle_at(std::size_t k, bool pick) const {
    for (std::string_view word : {"back", "off", "out", "away"})
      if (word_is(k, word)) return true;
    return pick && word_is(k, "up");
  }

  // No words, quote or number follow a speech verb (end of the command or a
  // clause boundary right after it).
  bool nothing_to_say_at(std::size_t j) const {
    if (j >= items_.size()) return true;
    if (items_[j].kind == ItemKind::Quoted || items_[j].kind == ItemKind::Number) return false;
    return phrase_stop(j, ValueKind::Words, j);
  }

  // After the object: "bring the sample back", "pick it up".
  // A particle ends the object when the phrase would end after it anyway
  // ("bring the sample back up to 4 times", "bring the net back to me").
  bool final_particle_at(std::size_t k, bool pick) const {
    return particle_at(k, pick) && (boundary_at(k + 1) || phrase_stop(k + 1, ValueKind::Object, k + 1));
  }

  std::size_t skip_final_particle(std::size_t k, bool pick) const {
    if (final_particle_at(k, pick)) return k + 1;
    return k;
  }

  std::size_t value_after(ValueKind kind, std::size_t j, bool pick = false) {
    // "bring back the sample", "clean off the lens": the particle belongs to the verb.
    if (kind != ValueKind::Words && particle_at(j, false) && !boundary_at(j + 1)) ++j;
    if (kind != ValueKind::Words && mode_ == Mode::Anonymize && j < items_.size() &&
        items_[j].kind == ItemKind::Word && lexicon::is_pronoun(items_[j].text) && last_object_ &&
        (phrase_stop(j + 1, kind, j + 1) || particle_at(j + 1, pick) || verb_and_object_at(j + 1))) {
      // "find the red buoy then grab it": "it" is a copy of the last object named.
      emit_value(last_object_->value, items_[j].source, nullptr, true);
      return skip_final_particle(j + 1, pick);
    }
    for (int round = 0; round < 3; ++round) {
      const std::size_t n = longest_match(j, lexicon::qualifiers(kind));
      if (n == 0) break;
      emit_words(j, n);
      j += n;
    }
    if (mode_ == Mode::NormalizeOnly) return j;
    while (j < items_.size() && items_[j].kind == ItemKind::Punct && !boundary_at(j + 1)) ++j;  // "say: hi"
    // "clean, up": a pause the recognizer wrote as a comma keeps "up" the verb's, not an object named "up".
    if (kind != ValueKind::Words && j > 0 && items_[j - 1].kind == ItemKind::Punct && j < items_.size() &&
        (word_is(j, "up") || particle_at(j, false))) {
      if (result_.utterance.tokens.empty() || result_.utterance.tokens.back() != items_[j].text) emit_words(j, 1);
      if (boundary_at(j + 1)) return j + 1;
      ++j;
    }
    // "seek 0.5 meters", "grab three feet" (a misheard "sink", "go back"): a
    // measurement is no object; the tree would look for a thing named "0.5 meters".
    if (kind != ValueKind::Words && j < items_.size() && items_[j].kind == ItemKind::Number && items_[j].has_unit) {
      const bool unit_word = j + 1 < items_.size() && items_[j + 1].kind == ItemKind::Word &&
                             detail::unit_of(items_[j + 1].text).has_value();
      const std::size_t end = unit_word ? items_[j + 1].source.end : items_[j].source.end;
      result_.errors.push_back(TextError{
          items_[j].source.begin,
          "\"" + std::string(text_.substr(items_[j].source.begin, end - items_[j].source.begin)) +
              "\" is a measurement, not something to " +
              std::string(text_.substr(verb_source_.begin, verb_source_.end - verb_source_.begin)) +
              ": name the object, or use a motion verb to move (\"dive 2 meters\")"});
    }
    if (kind == ValueKind::Words && nothing_to_say_at(j)) {
      // A bare "say" gave the model nothing to place and it guessed another
      // action: a wrong tree that looks right. Ask for the words instead.
      const std::size_t at = j > 0 ? items_[j - 1].source.begin : 0;
      result_.errors.push_back(TextError{at, "nothing to say: put the words after it, e.g. say \"ready\""});
    }
    if (j >= items_.size()) return j;
    if (kind != ValueKind::Words && items_[j].kind == ItemKind::Word && lexicon::is_article(items_[j].text)) {
      const bool quote_follows = j + 1 < items_.size() && items_[j + 1].kind == ItemKind::Quoted;
      if (!quote_follows && phrase_stop(j + 1, kind, j + 1)) {  // "find the": no value
        emit_token(items_[j].text);
        return j + 1;
      }
      if (options_.keep_articles) emit_token("the");  // the seed has "the s0", never "a s0" / "an s0"
      ++j;
    }
    if (phrase_stop(j, kind, j)) return j;  // no phrase: a quote, a number, or nothing at all
    if (kind != ValueKind::Words && items_[j].kind == ItemKind::Word && lexicon::is_pronoun(items_[j].text))
      return j;  // "bring it back": no value, the words stay
    std::size_t k = j;
    while (!phrase_stop(k, kind, j) && !(kind != ValueKind::Words && k > j && final_particle_at(k, pick)))
      ++k;
    std::size_t last = k - 1;
    while (last > j && items_[last].kind == ItemKind::Punct) --last;
    const ByteRange source{items_[j].source.begin, items_[last].source.end};
    emit_value(ast::String{detail::collapse_spaces(text_, unusable_, source.begin, source.end)}, source);
    if (kind != ValueKind::Words) {
      last_object_ = result_.utterance.values.back();
      k = skip_final_particle(k, pick);
      // "before you grab the net find the red buoy": the next step starts here, as if after a comma.
      if (verb_and_object_at(k)) pending_break_ = true;
    }
    return k;
  }

  // ---- segmentation -------------------------------------------------------

  static bool is_count_token(const std::vector<std::string>& tokens, std::size_t k) {
    return k + 1 < tokens.size() && !tokens[k].empty() &&
           tokens[k].find_first_not_of("0123456789") == std::string::npos && tokens[k + 1] == "times";
  }

  static bool starts_step(const std::vector<std::string>& tokens, std::size_t k) {
    if (k >= tokens.size()) return false;
    const std::string& word = tokens[k];
    if (lf::parse_routine(word)) return true;
    return lexicon::is_command_verb(word) || word == "before" || word == "once" || word == "when";
  }

  // Splits the tokens into clause groups at the sequence connectors; see
  // ClauseGroup. "A otherwise B" and "keep trying to A ... up to N times" stay
  // one group; "before you X, Y" runs Y first; "repeat N times A, B" repeats
  // every group after it.
  void segment() {
    Utterance& u = result_.utterance;
    const std::vector<std::string>& t = u.tokens;
    enum class Order { Natural, RunsAfterNext, RunsBeforePrevious };
    struct Raw {
      std::size_t begin, end;
      Order order;
    };
    std::vector<Raw> raw;
    std::size_t start = 0;
    Order order = Order::Natural;
    bool after_connector = true;
    std::size_t suppress_until = 0;
    auto close = [&](std::size_t end) {
      if (end > start) raw.push_back(Raw{start, end, order});
      order = Order::Natural;
    };
    for (std::size_t p = 0; p < t.size(); ++p) {
      if (p == start && (t[p] == "keep" || t[p] == "try" || t[p] == "retry")) {
        for (std::size_t c = p + 1; c < t.size(); ++c)
          if (is_count_token(t, c)) {
            suppress_until = c + 2;
            break;
          }
      }
      const bool subordinate = (t[p] == "before" || t[p] == "after" || t[p] == "once" || t[p] == "when") &&
                               p + 1 < t.size() && t[p + 1] == "you";
      if (subordinate && p >= suppress_until) {
        const bool leading = after_connector;
        close(p);
        start = p + 2;
        if (t[p] == "before" && leading) order = Order::RunsAfterNext;
        if (t[p] == "after" && !leading) order = Order::RunsBeforePrevious;
        after_connector = false;
        ++p;
        continue;
      }
      std::size_t width = 0;
      if (t[p] == "then" || t[p] == "afterwards" || t[p] == "subsequently" || t[p] == "next" || t[p] == "after")
        width = 1;
      else if (t[p] == "and" && starts_step(t, p + 1))
        width = 1;
      else if (t[p] == "in" && p + 1 < t.size() && t[p + 1] == "addition")
        width = 2;
      if (width > 0 && p >= suppress_until) {
        close(p);
        start = p + width;
        p += width - 1;
        after_connector = true;
        continue;
      }
      after_connector = false;
    }
    close(t.size());

    std::vector<ClauseGroup> groups;
    for (std::size_t g = 0; g < raw.size(); ++g) {
      const ClauseGroup group{raw[g].begin, raw[g].end};
      if (raw[g].order == Order::RunsAfterNext && g + 1 < raw.size()) {
        groups.push_back(ClauseGroup{raw[g + 1].begin, raw[g + 1].end});
        groups.push_back(group);
        ++g;
      } else if (raw[g].order == Order::RunsBeforePrevious && !groups.empty()) {
        groups.insert(groups.end() - 1, group);
      } else {
        groups.push_back(group);
      }
    }
    // "repeat 3 times: A, B" / "repeat the following 3 times A then B": the body is the rest.
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::size_t k = groups[g].begin;
      if (!(t[k] == "repeat" || (t[k] == "do" && k + 2 < t.size() && t[k + 1] == "the" && t[k + 2] == "following")))
        continue;
      ++k;
      while (k < groups[g].end && (t[k] == "the" || t[k] == "following" || t[k] == "this" || t[k] == "these" ||
                                   t[k] == "steps" || t[k] == "sequence"))
        ++k;
      if (k >= groups[g].end || !is_count_token(t, k)) continue;
      const std::size_t body = k + 2;
      const bool body_here = body < groups[g].end;
      if (!body_here && g + 1 >= groups.size()) continue;
      std::size_t count_index = 0;
      for (std::size_t c = 0; c < groups[g].begin; ++c) count_index += is_count_token(t, c) ? 1 : 0;
      RepeatTail tail;
      tail.count = std::stoll(t[k]);
      tail.source = count_index < u.counts.size() ? u.counts[count_index].source : u.token_sources[k];
      if (body_here) {
        groups[g].begin = body;
        tail.first_group = g;
      } else {
        groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(g));
        tail.first_group = g;
      }
      u.repeat_tail = tail;
      break;
    }
    u.groups = std::move(groups);
  }

  std::string_view text_;
  const AnonymizeOptions& options_;
  Mode mode_;
  std::vector<Item> items_;
  std::vector<bool> unusable_;
  AnonymizeResult result_;
  ByteRange current_source_;
  std::optional<ExtractedValue> last_object_;  // what "it" / "them" stands for
  bool pending_break_ = false;
  bool clause_start_ = true;
  bool clause_opened_by_command_ = false;
  ByteRange verb_source_;  // the verb whose value is being read, as written
  bool failure_condition_ = false;
};

}  // namespace

std::string Utterance::joined() const {
  std::string out;
  for (const std::string& token : tokens) {
    if (!out.empty()) out.push_back(' ');
    out += token;
  }
  return out;
}

std::vector<BoundValue> Utterance::bound_values() const {
  std::vector<BoundValue> out;
  out.reserve(values.size());
  for (const ExtractedValue& value : values) out.push_back(value.value);
  return out;
}

AnonymizeResult anonymize(std::string_view text, const AnonymizeOptions& options) {
  return Scanner(text, options, Mode::Anonymize).run();
}

std::string normalize_anonymized(std::string_view utterance, const AnonymizeOptions& options) {
  return Scanner(utterance, options, Mode::NormalizeOnly).run().utterance.joined();
}

void report(const std::vector<TextError>& errors, int line, DiagnosticList& diagnostics, int column_offset) {
  for (const TextError& error : errors) {
    const int column = static_cast<int>(error.offset) + 1 + column_offset;
    diagnostics.error(SourceRange{SourcePosition{line, column}, SourcePosition{line, column + 1}}, error.message);
  }
}

}  // namespace nlbtc::text
