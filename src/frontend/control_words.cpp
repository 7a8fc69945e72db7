#include "control_words.hpp"

#include <cctype>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <utility>

#include "nlbtc/nn.hpp"

// The word lists below are the control wording of notes/control.md (the lead's
// suggested mapping) and of issue 11 item 5, with the everyday variants operators
// use for each ("hold position for 30s", "give up after a minute", "till you find
// it", "no matter what"). The choices of scope are documented in data/eval/README.md
// (control_commands.tsv): a leading construct ("if", "after 3 seconds,", "within a
// minute,", "forever:") takes the rest of its sentence; a trailing modifier
// ("within 30 seconds", "only once", "even if it fails") the step it follows;
// "otherwise" binds the nearest steps, as the fallback of issue 10 does.

namespace nlbtc::frontend::control {
namespace {

enum class Kind { Word, Quoted, Comma, Stop };

struct Word {
  std::string text;  // lower case (quoted: as written, quotes included)
  std::size_t begin = 0;
  std::size_t end = 0;
  Kind kind = Kind::Word;
};
using Words = std::vector<Word>;

bool is_word_byte(unsigned char c) {
  return std::isalnum(c) != 0 || c == '\'' || c == '-' || c == '+' || c >= 0x80;
}

// One edit or one swap of neighbours apart.
bool one_edit_apart(std::string_view a, std::string_view b) {
  if (a == b) return false;
  if (a.size() == b.size()) {
    std::size_t first = 0;
    while (a[first] == b[first]) ++first;
    std::size_t last = a.size() - 1;
    while (a[last] == b[last]) --last;
    if (first == last) return true;  // one substitution
    return last == first + 1 && a[first] == b[last] && a[last] == b[first];  // "wiat"
  }
  if (a.size() + 1 != b.size() && b.size() + 1 != a.size()) return false;
  const std::string_view shorter = a.size() < b.size() ? a : b;
  const std::string_view longer = a.size() < b.size() ? b : a;
  std::size_t k = 0;
  while (k < shorter.size() && shorter[k] == longer[k]) ++k;
  return shorter.substr(k) == longer.substr(k + 1);
}

// A misspelt control word ("wiat", "secnds", "untill", "forver") is read as the
// word; common words one edit away from one are never touched, nor a word
// after an article (part of a name).
std::string fix_control_typo(const std::string& word, std::string_view before) {
  static constexpr auto targets = std::to_array<std::string_view>(
      {"wait", "pause", "until", "unless", "while", "within", "forever", "seconds", "second", "minutes", "minute",
       "otherwise", "regardless", "simultaneously", "meanwhile"});
  static constexpr auto common = std::to_array<std::string_view>(
      {"what", "want", "with", "white", "whole", "whale", "wall", "walt", "watt", "bait", "gait", "mute", "pose",
       "cause", "paused", "waits", "unlit", "untie", "minutes", "seconds", "withing", "secondly", "mine", "wail",
       "waist", "wilt", "whine", "whiles", "minuet"});
  if (word.size() < 4 || before == "the" || before == "a" || before == "an") return word;
  if (std::find(targets.begin(), targets.end(), word) != targets.end()) return word;
  if (std::find(common.begin(), common.end(), word) != common.end()) return word;
  std::string found;
  for (std::string_view target : targets) {
    if (!one_edit_apart(word, target)) continue;
    if (!found.empty()) return word;  // two candidates: leave it
    found = std::string(target);
  }
  return found.empty() ? word : found;
}

Words tokenize(std::string_view line, std::size_t start) {
  Words words;
  std::size_t i = start;
  while (i < line.size()) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c == '"') {
      const std::size_t close = line.find('"', i + 1);
      const std::size_t end = close == std::string_view::npos ? line.size() : close + 1;
      words.push_back({std::string(line.substr(i, end - i)), i, end, Kind::Quoted});
      i = end;
    } else if (c == ',' || c == ':') {
      words.push_back({",", i, i + 1, Kind::Comma});
      ++i;
    } else if (c == ';' || c == '!' || c == '?' || c == '.') {
      words.push_back({".", i, i + 1, Kind::Stop});
      ++i;
    } else if (is_word_byte(c)) {
      std::size_t end = i;
      // "1.5": a dot between digits is part of the number.
      while (end < line.size() &&
             (is_word_byte(static_cast<unsigned char>(line[end])) ||
              (line[end] == '.' && end > i && std::isdigit(static_cast<unsigned char>(line[end - 1])) &&
               end + 1 < line.size() && std::isdigit(static_cast<unsigned char>(line[end + 1])))))
        ++end;
      std::string text(line.substr(i, end - i));
      for (char& ch : text) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      // typographic apostrophe
      for (std::size_t p = text.find("\xE2\x80\x99"); p != std::string::npos; p = text.find("\xE2\x80\x99"))
        text.replace(p, 3, "'");
      // hesitations and politeness around a control word ("uh wait like 4 seconds pls")
      static constexpr auto fillers =
          std::to_array<std::string_view>({"uh", "uhh", "um", "umm", "er", "hmm", "pls", "plz", "please", "kindly"});
      if (std::find(fillers.begin(), fillers.end(), text) == fillers.end()) {
        const std::string_view before =
            words.empty() || words.back().kind != Kind::Word ? std::string_view{} : std::string_view(words.back().text);
        words.push_back({fix_control_typo(text, before), i, end, Kind::Word});
      }
      i = end;
    } else {
      ++i;
    }
  }
  return words;
}

Words slice(const Words& w, std::size_t b, std::size_t e) {
  e = std::min(e, w.size());
  if (b >= e) return {};
  return Words(w.begin() + static_cast<std::ptrdiff_t>(b), w.begin() + static_cast<std::ptrdiff_t>(e));
}

// The words starting at i are `phrase` (one string, words separated by spaces).
bool at(const Words& w, std::size_t i, std::string_view phrase) {
  std::size_t k = i;
  while (!phrase.empty()) {
    const std::size_t space = phrase.find(' ');
    const std::string_view word = phrase.substr(0, space);
    if (k >= w.size() || w[k].kind != Kind::Word || w[k].text != word) return false;
    ++k;
    phrase = space == std::string_view::npos ? std::string_view{} : phrase.substr(space + 1);
  }
  return true;
}

std::size_t phrase_length(std::string_view phrase) {
  return static_cast<std::size_t>(std::count(phrase.begin(), phrase.end(), ' ')) + 1;
}

// The longest of `phrases` at i; 0 when none.
template <std::size_t N>
std::size_t match_any(const Words& w, std::size_t i, const std::array<std::string_view, N>& phrases) {
  std::size_t best = 0;
  for (std::string_view p : phrases)
    if (at(w, i, p)) best = std::max(best, phrase_length(p));
  return best;
}

template <std::size_t N>
bool one_of(std::string_view word, const std::array<std::string_view, N>& list) {
  return std::find(list.begin(), list.end(), word) != list.end();
}

// ---- word lists ---------------------------------------------------------------

// Verbs that start a clause (the text stage's verbs and the motion words of
// notes/contract.md), base form; "-ing" forms are found from them.
constexpr auto kVerbs = std::to_array<std::string_view>({
    "move",  "go",      "advance", "walk",    "proceed",  "swim",    "turn",    "rotate",  "spin",
    "yaw",   "pitch",   "roll",    "veer",    "pivot",    "head",    "come",    "dive",    "descend",
    "ascend", "rise",   "surface", "sink",    "submerge", "climb",   "strafe",  "shift",   "back",
    "reverse", "retreat", "drive", "travel",  "cruise",   "say",     "speak",   "tell",    "announce",
    "shout", "utter",   "find",    "locate",  "detect",   "look",    "search",  "seek",    "spot",
    "grab",  "pick",    "get",     "fetch",   "retrieve", "collect", "bring",   "deliver", "give",
    "carry", "clean",   "wash",    "scrub",   "tidy",     "flatten", "level",   "do",      "perform",
    "complete", "pass", "reach",   "circle",  "return",   "navigate", "approach", "drop",  "lift", "hunt", "scan",
});

// Perception verbs: a condition saying one of them is the Find action.
constexpr auto kSeeVerbs = std::to_array<std::string_view>({
    "see",     "sees",     "saw",    "seen",     "spot",     "spots",    "spotted",  "notice",
    "notices", "noticed",  "sight",  "find",     "finds",    "found",    "detect",   "detects",
    "detected", "locate",  "locates", "located", "observe",  "observes", "identify", "recognize",
});

// "the red buoy is visible", "the gate is there".
constexpr auto kPresentWords = std::to_array<std::string_view>({
    "there",  "visible", "in sight", "in view", "around",  "present", "here",     "nearby",   "ahead",
    "detected", "found", "spotted",  "seen",    "close",   "in front", "in range", "available", "still there",
});

constexpr auto kSubjects = std::to_array<std::string_view>({"you", "u", "ya", "we", "the robot", "robot", "the auv",
                                                        "the rov", "the sub", "auv", "rov"});
constexpr auto kNegations = std::to_array<std::string_view>({
    "don't",        "dont",     "do not",   "can't",   "cant",        "cannot",          "can not",
    "couldn't",     "could not", "didn't",  "did not", "fail to",     "are unable to",   "are not able to",
    "won't",        "will not", "doesn't",  "does not", "haven't", "have not", "hasn't", "has not",
    "still haven't", "never",
});
constexpr auto kModals = std::to_array<std::string_view>({"can",         "could", "still", "manage to", "are able to",
                                                      "do",          "did",   "actually", "really", "ever"});

// Else connectors of an if, and the fallback connectors of a sequence (the text
// stage's fallback words, src/text/lexicon.cpp).
constexpr auto kElse = std::to_array<std::string_view>({
    "otherwise",        "else",          "or else",      "if not",          "if that fails", "if it fails",
    "if this fails",    "failing that",  "if unsuccessful", "if that doesn't work", "if that does not work",
    "and if that fails", "or otherwise",
});

// "..., and if you don't, say missing": an else when only a pronoun or nothing follows.
constexpr auto kIfNot = std::to_array<std::string_view>({
    "if you don't", "if you do not", "if you can't", "if you cannot", "if you can not", "if you didn't",
    "if you did not", "if you couldn't", "and if you don't", "and if you can't", "and if not", "if it doesn't",
    "if it does not", "if that doesn't", "if you fail", "if you don't manage", "if unable"});

std::size_t if_not_at(const Words& w, std::size_t k);

std::size_t else_at(const Words& w, std::size_t k) {
  if (std::size_t n = match_any(w, k, kElse)) return n;
  return if_not_at(w, k);
}
std::size_t if_not_at(const Words& w, std::size_t k) {
  const std::size_t n = match_any(w, k, kIfNot);
  if (n == 0) return 0;
  std::size_t e = k + n;
  for (std::string_view object : {"find it", "see it", "find one", "see one", "find them", "get it", "manage to"})
    if (at(w, e, object)) e += 2;
  if (at(w, e, "manage") || at(w, e, "succeed") || at(w, e, "work") || at(w, e, "do")) e += 1;
  if (e >= w.size() || w[e].kind == Kind::Comma || at(w, e, "then")) return e - k;
  return 0;
}

constexpr auto kSeqConnectors = std::to_array<std::string_view>({
    "and then", "then", "after that", "and after that", "afterwards", "followed by",
    "and finally", "finally", "lastly", "after which"});

// "after you X, Y", "once you X, Y": in order; the words are dropped.
constexpr auto kInOrder = std::to_array<std::string_view>({"after you", "once you", "when you",
                                                      "as soon as you", "after u", "once u"});

constexpr auto kForever = std::to_array<std::string_view>({
    "forever",  "over and over again", "over and over", "again and again", "endlessly", "indefinitely",
    "continuously", "nonstop", "non-stop", "non stop", "in a loop", "on a loop", "on repeat", "all the time", "repeatedly", "without stopping", "in a loop forever"});

constexpr auto kOnce = std::to_array<std::string_view>({"once and only once", "only once", "just once", "once only", "one time only",
                                                   "only one time", "a single time", "just one time", "only 1 time"});

constexpr auto kRegardless = std::to_array<std::string_view>({
    "even if it fails",     "even if that fails",  "even if this fails", "even if you fail",
    "even if it doesn't work", "even if it does not work", "even if you can't", "even if you cannot",
    "even if you don't",    "even if not",         "even on failure",    "regardless",
    "no matter what",       "whatever happens",    "either way",         "anyway",
    "even if it does not succeed", "no matter what happens", "ignore failure", "ignore failures",
    "ignoring failure", "ignoring failures", "ignore any failure", "ignore errors", "whether or not it works",
    "whether it works or not", "even if unsuccessful", "and ignore failure", "and ignore any failure",
    "whatever the result", "pass or fail", "success or not", "if you can", "if possible", "if you are able",
    "if you're able", "as best you can"});

constexpr auto kCarryOn = std::to_array<std::string_view>({"carry on", "continue", "proceed", "move on", "go on",
                                                      "keep going", "do it", "do that", "do this", "do so"});

constexpr auto kSameTime = std::to_array<std::string_view>({"at the same time", "simultaneously", "concurrently",
                                                       "in parallel", "at once", "meanwhile", "in the meantime",
                                                       "all at once", "together"});

constexpr auto kUntilFailure = std::to_array<std::string_view>({
    "it fails",  "you fail",   "it doesn't work", "it does not work", "you can't", "you cannot",
    "you can not", "failure",  "it stops working", "that fails",      "it can't",  "you're unable to",
    "you are unable to", "it breaks"});

constexpr auto kUntilSuccess = std::to_array<std::string_view>({
    "you find it",  "you find them", "you see it",  "you spot it",  "you get it",    "you succeed",
    "it works",     "success",       "you have it", "you do",       "it succeeds",   "you've found it",
    "you found it", "you got it",    "it's done"});

constexpr auto kUntil = std::to_array<std::string_view>({"until", "till", "til", "untill", "'til"});

// ---- durations ---------------------------------------------------------------

struct Duration {
  std::string spelling;  // the DUR of the LF: "( 5 s )"
  std::size_t next = 0;  // first word after it
};

enum class DurationStatus { None, Ok, NotTime, NotPositive };

struct DurationParse {
  DurationStatus status = DurationStatus::None;
  Duration duration;
  std::size_t begin = 0, end = 0;  // bytes of the number, for errors
  std::string unit_word;
};

std::string_view time_unit(std::string_view word) {
  if (word == "s" || word == "sec" || word == "secs" || word == "second" || word == "seconds") return "s";
  if (word == "ms" || word == "msec" || word == "msecs" || word == "millisecond" || word == "milliseconds")
    return "ms";
  if (word == "min" || word == "mins" || word == "minute" || word == "minutes") return "min";
  return {};
}

bool other_unit(std::string_view word) {
  static constexpr auto units = std::to_array<std::string_view>({
      "m",      "meter",  "meters", "metre",  "metres", "cm",     "mm",      "km",
      "ft",     "foot",   "feet",   "in",     "inch",   "inches", "yd",      "yard",
      "yards",  "deg",    "degree", "degrees", "degres", "rad",   "radians", "°"});
  return one_of(word, units);
}

std::optional<double> number_word(std::string_view word) {
  static constexpr auto small = std::to_array<std::string_view>({
      "zero",    "one",     "two",     "three",     "four",     "five",    "six",
      "seven",   "eight",   "nine",    "ten",       "eleven",   "twelve",  "thirteen",
      "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"});
  static constexpr auto tens = std::to_array<std::string_view>({"twenty", "thirty", "forty",   "fifty",
                                                           "sixty",  "seventy", "eighty", "ninety"});
  for (std::size_t k = 0; k < small.size(); ++k)
    if (small[k] == word) return static_cast<double>(k);
  for (std::size_t k = 0; k < tens.size(); ++k)
    if (tens[k] == word) return static_cast<double>(20 + 10 * k);
  if (word == "a" || word == "an") return 1.0;
  return std::nullopt;
}

// "5", "-2", "1.5" and the glued forms "30s", "500ms", "2min"; rest: the glued unit.
std::optional<std::string> digits_of(std::string_view word, std::string& rest) {
  std::size_t k = 0;
  if (k < word.size() && (word[k] == '-' || word[k] == '+')) ++k;
  const std::size_t first_digit = k;
  while (k < word.size() && (std::isdigit(static_cast<unsigned char>(word[k])) || word[k] == '.')) ++k;
  if (k == first_digit || !std::isdigit(static_cast<unsigned char>(word[first_digit]))) return std::nullopt;
  rest = std::string(word.substr(k));
  std::string digits(word.substr(0, k));
  if (!digits.empty() && digits[0] == '+') digits.erase(0, 1);
  return digits;
}

std::string format_number(double value) {
  if (value == std::floor(value) && std::fabs(value) < 1e15) return std::to_string(static_cast<long long>(value));
  std::string s = std::to_string(value);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// A duration at word i: "5 seconds", "30s", "a minute", "half a minute", "two
// minutes"; with bare_seconds, a number with no unit is seconds ("wait 5").
DurationParse duration_at(const Words& w, std::size_t i, bool bare_seconds) {
  DurationParse out;
  if (i >= w.size() || w[i].kind != Kind::Word) return out;
  out.begin = w[i].begin;
  out.end = w[i].end;
  auto finish = [&](const std::string& spelling, double value, std::string_view unit, std::size_t next) {
    out.duration = {"( " + spelling + " " + std::string(unit) + " )", next};
    out.status = value > 0 ? DurationStatus::Ok : DurationStatus::NotPositive;
    return out;
  };
  // "half a minute", "a half minute", "half a second"
  for (std::string_view half : {"half a", "half an", "a half"}) {
    if (at(w, i, half) && i + 2 < w.size()) {
      const std::string_view unit = time_unit(w[i + 2].text);
      if (unit == "min") return finish("30", 30, "s", i + 3);
      if (unit == "s") return finish("500", 500, "ms", i + 3);
    }
  }
  if (at(w, i, "a couple of") && i + 3 < w.size() && !time_unit(w[i + 3].text).empty())
    return finish("2", 2, time_unit(w[i + 3].text), i + 4);
  std::string rest;
  std::string spelling;
  double value = 0;
  std::size_t next = i + 1;
  if (auto digits = digits_of(w[i].text, rest)) {
    spelling = *digits;
    value = std::stod(spelling);
  } else if (auto word = number_word(w[i].text)) {
    value = *word;
    // "twenty five"
    if (value >= 20 && next < w.size()) {
      if (auto ones = number_word(w[next].text); ones && *ones >= 1 && *ones <= 9 && w[next].text != "a" &&
                                                 w[next].text != "an") {
        value += *ones;
        ++next;
      }
    }
    spelling = format_number(value);
  } else {
    return out;
  }
  std::string_view unit_word = rest;
  if (rest.empty() && next < w.size() && w[next].kind == Kind::Word) {
    unit_word = w[next].text;
    if (!time_unit(unit_word).empty() || other_unit(unit_word)) ++next;
  }
  out.end = w[next - 1].end;
  const std::string_view unit = time_unit(unit_word);
  if (!unit.empty()) {
    // "a minute and a half"
    if (unit == "min" && at(w, next, "and a half")) return finish(format_number(value * 60 + 30), value * 60 + 30, "s", next + 3);
    return finish(spelling, value, unit, next);
  }
  if (other_unit(unit_word) || !rest.empty()) {
    out.status = DurationStatus::NotTime;
    out.unit_word = std::string(unit_word);
    return out;
  }
  if (bare_seconds && (w[i].text != "a" && w[i].text != "an")) return finish(spelling, value, "s", next);
  return out;
}

// ---- gerunds -----------------------------------------------------------------

bool is_verb(std::string_view word) { return one_of(word, kVerbs); }

// "going" -> "go", "diving" -> "dive", "swimming" -> "swim"; empty: not a verb's -ing.
std::string base_of_gerund(std::string_view word) {
  if (word.size() < 5 || word.substr(word.size() - 3) != "ing") return {};
  const std::string stem(word.substr(0, word.size() - 3));
  if (is_verb(stem)) return stem;
  if (is_verb(stem + "e")) return stem + "e";
  if (stem.size() >= 2 && stem[stem.size() - 1] == stem[stem.size() - 2] && is_verb(stem.substr(0, stem.size() - 1)))
    return stem.substr(0, stem.size() - 1);
  return {};
}

bool is_clause_verb(const Word& w) {
  return w.kind == Kind::Word && (is_verb(w.text) || !base_of_gerund(w.text).empty());
}

// ---- the skeleton --------------------------------------------------------------

Node form(std::string head, std::vector<std::string> args, std::vector<Node> children) {
  Node n;
  n.head = std::move(head);
  n.args = std::move(args);
  n.children = std::move(children);
  return n;
}

Node wrap(std::string head, std::vector<std::string> args, Node child) {
  std::vector<Node> kids;
  kids.push_back(std::move(child));
  return form(std::move(head), std::move(args), std::move(kids));
}

Node sequence_of(std::vector<Node> nodes) {
  if (nodes.size() == 1) return std::move(nodes.front());
  return form("seq", {}, std::move(nodes));
}

bool is_control(const Node& n) {
  static constexpr auto heads = std::to_array<std::string_view>({
      "if", "while", "parallel", "timeout", "delay", "sleep", "invert", "force_success", "force_failure",
      "until_failure", "once"});
  if (one_of(n.head, heads)) return true;
  if ((n.head == "repeat" || n.head == "retry") && !n.args.empty() && n.args.front() == "-1") return true;
  return std::any_of(n.children.begin(), n.children.end(), is_control);
}

bool is_leaf(const Node& n) { return n.head.empty(); }

class Parser {
 public:
  explicit Parser(std::string_view line) : line_(line) {}

  std::vector<text::TextError> errors;
  bool saw_control = false;
  bool own_else = false;

  // A sentence or the rest of one: steps joined by sequence and fallback connectors.
  std::vector<Node> sequence(const Words& w) {
    std::vector<Node> nodes;
    bool pending_fallback = false;
    bool last_plain = false;       // nodes.back() is a plain leaf that may take more words
    bool last_keep = false;        // nodes.back() is "keep X-ing" (its body may take "and Y-ing")
    std::size_t i = 0;
    while (i < w.size()) {
      // connectors before a step
      std::size_t n = 0;
      if (w[i].kind != Kind::Word) { ++i; continue; }
      if ((n = else_at(w, i)) > 0) {
        // "grab the net, if you fail, say help": a fallback the text stage has no word for
        if (if_not_at(w, i) > 0 && match_any(w, i, kElse) == 0) own_else = true;
        pending_fallback = true;
        i += n;
        continue;
      }
      if ((n = match_any(w, i, kSeqConnectors)) > 0 || (n = match_any(w, i, kInOrder)) > 0) {
        i += n;
        continue;
      }
      static constexpr auto openers = std::to_array<std::string_view>(
          {"and", "but", "so", "also", "first", "firstly", "now", "finally", "lastly", "ok", "okay", "robot"});
      if (one_of(w[i].text, openers)) {
        ++i;
        continue;
      }
      // "pick up the net, even if that fails head to the goal": the step before may fail
      if (!nodes.empty() && at(w, i, "even if") && match_any(w, i, kRegardless) > 0 &&
          !nothing_after_words(w, i + match_any(w, i, kRegardless))) {
        saw_control = true;
        Node inner = std::move(nodes.back());
        nodes.back() = wrap("force_success", {}, std::move(inner));
        i += match_any(w, i, kRegardless);
        pending_fallback = false;
        continue;
      }
      // "..., then turn left 90 degrees, repeat forever": the whole sentence so far loops
      if (!nodes.empty() && (is_repeat_tail(w, i) || (nodes.size() > 1 && i > 0 && w[i - 1].kind == Kind::Comma &&
                                                       match_any(w, i, kForever) > 0 &&
                                                       nothing_after_words(w, i + match_any(w, i, kForever))))) {
        saw_control = true;
        Node body = sequence_of(std::move(nodes));
        nodes.clear();
        nodes.push_back(wrap("repeat", {"-1"}, std::move(body)));
        return nodes;
      }
      // a leading construct takes the rest of the words
      if (auto rest = leading(w, i)) {
        for (Node& node : *rest) {
          if (node.with_previous && !nodes.empty()) {
            node.with_previous = false;
            node.children.insert(node.children.begin(), std::move(nodes.back()));
            nodes.back() = std::move(node);
            continue;
          }
          if (node.with_previous) {
            error(offset_of(w, i), "\"" + text_of(slice(w, i, i + 1)) + "\": nothing before it to run beside");
            continue;
          }
          push(nodes, std::move(node), pending_fallback, last_plain, last_keep, false);
        }
        return nodes;
      }
      const std::size_t end = step_end(w, i);
      const Words step = slice(w, i, end);
      bool keep = false;
      bool same_time = false;
      std::optional<Node> node = this->step(step, keep, same_time);
      i = end;
      if (!node) {
        // a modifier on its own ("give up after a minute", "carry on regardless")
        if (modifier_only_) {
          if (nodes.empty()) {
            error(step.front().begin, "\"" + text_of(step) + "\" has no step before it to apply to");
          } else {
            Node inner = std::move(nodes.back());
            nodes.back() = apply(std::move(inner), modifiers_);
          }
          last_plain = false;
          last_keep = false;
        }
        continue;
      }
      // "keep going forward 2 m and turning left": the gerund joins the loop body.
      if (last_keep && !step.empty() && !base_of_gerund(step.front().text).empty() && is_leaf(*node)) {
        Node& loop = nodes.back();
        Node body = std::move(loop.children.back());
        std::vector<Node> both;
        both.push_back(std::move(body));
        both.push_back(std::move(*node));
        loop.children.back() = sequence_of(std::move(both));
        continue;
      }
      if (same_time && !nodes.empty()) {
        Node first = std::move(nodes.back());
        std::vector<Node> kids;
        kids.push_back(std::move(first));
        kids.push_back(std::move(*node));
        nodes.back() = form("parallel", {"-1", "1"}, std::move(kids));
        saw_control = true;
        last_plain = false;
        last_keep = false;
        continue;
      }
      push(nodes, std::move(*node), pending_fallback, last_plain, last_keep, keep);
    }
    return nodes;
  }

 private:
  std::string_view line_;
  bool modifier_only_ = false;
  std::vector<std::pair<std::string, std::vector<std::string>>> modifiers_;

  void error(std::size_t offset, std::string message) { errors.push_back({offset, std::move(message)}); }
  static std::size_t offset_of(const Words& w, std::size_t i) { return i < w.size() ? w[i].begin : 0; }

  std::string text_of(const Words& w) const {
    if (w.empty()) return {};
    return std::string(line_.substr(w.front().begin, w.back().end - w.front().begin));
  }

  void push(std::vector<Node>& nodes, Node node, bool& pending_fallback, bool& last_plain, bool& last_keep,
            bool keep) {
    const bool plain = is_leaf(node);
    if (pending_fallback && !nodes.empty()) {
      pending_fallback = false;
      Node& last = nodes.back();
      if (last.head == "fallback" && last.args.empty()) {
        last.children.push_back(std::move(node));
      } else {
        std::vector<Node> kids;
        kids.push_back(std::move(last));
        kids.push_back(std::move(node));
        last = form("fallback", {}, std::move(kids));
      }
      last_plain = false;
      last_keep = false;
      return;
    }
    pending_fallback = false;
    nodes.push_back(std::move(node));
    last_plain = plain;
    last_keep = keep;
  }

  // Where the step starting at i ends: at a comma, a sequence or fallback
  // connector, or "and" before a verb or a construct.
  std::size_t step_end(const Words& w, std::size_t i) const {
    for (std::size_t k = i + std::max<std::size_t>(1, match_any(w, i, kRegardless)); k < w.size(); ++k) {
      if (w[k].kind == Kind::Comma || w[k].kind == Kind::Stop) return k;
      if (w[k].kind != Kind::Word) continue;
      // "even if it fails" is no "if it fails", "once and only once" no "and" before a step
      if (std::size_t n = std::max({match_any(w, k, kRegardless), match_any(w, k, kOnce), match_any(w, k, kForever)});
          n > 0) {
        k += n - 1;
        continue;
      }
      if (else_at(w, k) > 0 || match_any(w, k, kSeqConnectors) > 0) return k;
      if (at(w, k, "before you") || at(w, k, "before u")) return k;
      if ((at(w, k, "and") || at(w, k, "but")) && k + 1 < w.size() &&
          (is_clause_verb(w[k + 1]) || starts_construct(w, k + 1) ||
           (match_any(w, k + 1, kSameTime) > 0 && k + 1 + match_any(w, k + 1, kSameTime) < w.size())))
        return k;
    }
    return w.size();
  }

  bool starts_construct(const Words& w, std::size_t k) const {
    static constexpr auto words = std::to_array<std::string_view>({
        "if", "unless", "while", "whilst", "within", "wait", "pause", "keep", "try", "repeat", "forever", "only",
        "give", "meanwhile", "simultaneously"});
    if (k >= w.size() || w[k].kind != Kind::Word) return false;
    if (one_of(w[k].text, words)) return true;
    return (w[k].text == "after" || w[k].text == "in") && duration_at(w, k + 1, false).status != DurationStatus::None;
  }

  // ---- leading constructs: they take the rest of the words ----
  std::optional<std::vector<Node>> leading(const Words& w, std::size_t i) {
    std::size_t n = 0;
    const Words rest_all = slice(w, i, w.size());
    auto rest_after = [&](std::size_t skip) { return slice(w, i + skip, w.size()); };
    auto body_of = [&](const Words& words, std::size_t at_offset) -> std::optional<Node> {
      std::vector<Node> nodes = sequence(words);
      if (nodes.empty()) {
        error(at_offset, "expected something to do after \"" + text_of(slice(w, i, i + 1)) + "\"");
        return std::nullopt;
      }
      return sequence_of(std::move(nodes));
    };
    const std::size_t offset = w[i].begin;
    if (at(w, i, "if") && else_at(w, i) == 0) return if_construct(rest_after(1), false, offset);
    for (std::string_view opening : {"in case", "should", "in the event that", "provided that", "assuming", "if ever"})
      if (at(w, i, opening) && i + phrase_length(opening) < w.size() &&
          (opening != "should" || at(w, i + 1, "you")))
        return if_construct(rest_after(phrase_length(opening)), false, offset);
    // "take no more than 20 seconds to find the flare", "spend at most 30 s looking for the pipe"
    for (std::string_view opening : {"take no more than", "take at most", "take less than", "take under",
                                     "spend no more than", "spend at most", "spend up to", "spend", "you've got",
                                     "try for", "keep trying for", "attempt for", "search for up to",
                                     "you get", "you have", "you got"}) {
      if (!at(w, i, opening)) continue;
      const DurationParse d = duration_at(w, i + phrase_length(opening), false);
      if (d.status != DurationStatus::Ok) break;
      saw_control = true;
      std::size_t next = d.duration.next;
      for (std::string_view joiner : {"trying to", "to", "on", "for", "max", "tops"})
        if (at(w, next, joiner)) next += phrase_length(joiner);
      auto body = body_of(slice(w, next, w.size()), offset);
      if (!body) return std::vector<Node>{};
      return std::vector<Node>{wrap("timeout", {d.duration.spelling}, std::move(*body))};
    }
    // "every 5 seconds, say ping": say it, wait, and again
    if (at(w, i, "every") || at(w, i, "once every")) {
      const std::size_t skip = at(w, i, "every") ? 1 : 2;
      const DurationParse d = duration_at(w, i + skip, false);
      if (d.status == DurationStatus::Ok) {
        saw_control = true;
        auto body = body_of(slice(w, d.duration.next, w.size()), offset);
        if (!body) return std::vector<Node>{};
        std::vector<Node> kids;
        kids.push_back(std::move(*body));
        kids.push_back(form("sleep", {d.duration.spelling}, {}));
        return std::vector<Node>{wrap("repeat", {"-1"}, form("seq", {}, std::move(kids)))};
      }
    }
    // "give up on finding the buoy after 20 seconds"
    if (at(w, i, "give up on")) {
      for (std::size_t k = i + 3; k < w.size() && w[k].kind == Kind::Word; ++k) {
        if (!at(w, k, "after") && !at(w, k, "in")) continue;
        const DurationParse d = duration_at(w, k + 1, false);
        if (d.status != DurationStatus::Ok) continue;
        saw_control = true;
        auto body = body_of(slice(w, i + 3, k), offset);
        if (!body) return std::vector<Node>{};
        std::vector<Node> out;
        out.push_back(wrap("timeout", {d.duration.spelling}, std::move(*body)));
        for (Node& node : sequence(slice(w, d.duration.next, w.size()))) out.push_back(std::move(node));
        return out;
      }
    }
    // "after waiting 5 seconds, grab the net": the wait, then the rest
    for (std::string_view opening : {"after waiting", "after a wait of", "after pausing for", "after pausing",
                                     "after a pause of", "after waiting for"}) {
      if (!at(w, i, opening)) continue;
      const DurationParse d = duration_at(w, i + phrase_length(opening), true);
      if (d.status != DurationStatus::Ok) break;
      saw_control = true;
      std::vector<Node> out;
      out.push_back(form("sleep", {d.duration.spelling}, {}));
      for (Node& node : sequence(slice(w, d.duration.next, w.size()))) out.push_back(std::move(node));
      return out;
    }
    // "wait until you see the gate": keep looking until it is there
    if ((at(w, i, "wait") || at(w, i, "wait around")) && i + 1 < w.size() && one_of(w[i + 1].text, kUntil)) {
      saw_control = true;
      const std::size_t cut = i + 2 + condition_end(slice(w, i + 2, w.size()));
      std::optional<Node> until = condition(slice(w, i + 2, cut), false);
      if (!until) return std::vector<Node>{};
      std::vector<Node> out;
      out.push_back(wrap("retry", {"-1"}, std::move(*until)));
      for (Node& node : sequence(slice(w, cut, w.size()))) out.push_back(std::move(node));
      return out;
    }
    // "simultaneously go forward 3 meters and look for the buoy"; "meanwhile, say grabbing"
    if (std::size_t same = match_any(w, i, kSameTime); same > 0 && !nothing_after_words(w, i + same)) {
      saw_control = true;
      std::vector<Node> all = sequence(rest_after(same));
      if (at(w, i, "meanwhile") || at(w, i, "in the meantime") || all.size() < 2) {
        if (all.empty()) return std::vector<Node>{};
        Node beside = wrap("parallel", {"-1", "1"}, std::move(all.front()));
        beside.with_previous = true;
        std::vector<Node> out;
        out.push_back(std::move(beside));
        for (std::size_t k = 1; k < all.size(); ++k) out.push_back(std::move(all[k]));
        return out;
      }
      return std::vector<Node>{form("parallel", {"-1", "1"}, std::move(all))};
    }
    if (at(w, i, "unless")) return if_construct(rest_after(1), true, offset);
    if (at(w, i, "while") || at(w, i, "whilst")) return while_construct(rest_after(1), false, offset);
    if (at(w, i, "as long as")) return while_construct(rest_after(3), true, offset);
    if (at(w, i, "before you") || at(w, i, "before u")) {
      const Words rest = rest_after(2);
      const std::size_t cut = first_of_kind(rest, Kind::Comma);
      std::vector<Node> later = sequence(slice(rest, 0, cut));
      std::vector<Node> first = sequence(slice(rest, cut, rest.size()));
      first.insert(first.end(), std::make_move_iterator(later.begin()), std::make_move_iterator(later.end()));
      return first;
    }
    if ((at(w, i, "after") || at(w, i, "in") || at(w, i, "within") || at(w, i, "you have")) ) {
      const std::size_t skip = at(w, i, "you have") ? 2 : 1;
      const DurationParse d = duration_at(w, i + skip, false);
      if (d.status == DurationStatus::NotTime && w[i].text == "within") {
        not_time(d);
        return std::vector<Node>{};
      }
      if (d.status == DurationStatus::None || d.status == DurationStatus::NotTime) return std::nullopt;
      saw_control = true;
      if (d.status == DurationStatus::NotPositive) {
        not_positive(d);
        return std::vector<Node>{};
      }
      std::size_t next = d.duration.next;
      if (skip == 2) {
        if (!at(w, next, "to")) return std::nullopt;
        ++next;
      }
      auto body = body_of(slice(w, next, w.size()), w[i].begin);
      if (!body) return std::vector<Node>{};
      const std::string head = w[i].text == "after" || w[i].text == "in" ? "delay" : "timeout";
      return std::vector<Node>{wrap(head, {d.duration.spelling}, std::move(*body))};
    }
    auto nothing_after = [&](std::size_t skip) {
      for (std::size_t k = i + skip; k < w.size(); ++k)
        if (w[k].kind == Kind::Word || w[k].kind == Kind::Quoted) return false;
      return true;
    };
    if (match_any(w, i, kForever) > 0 && nothing_after(match_any(w, i, kForever))) return std::nullopt;
    if (match_any(w, i, kOnce) > 0 && nothing_after(match_any(w, i, kOnce))) return std::nullopt;
    if (match_any(w, i, kRegardless) > 0 && nothing_after(match_any(w, i, kRegardless))) return std::nullopt;
    if (at(w, i, "repeat the following") && match_any(w, i + 3, kForever) > 0) {
      saw_control = true;
      auto body = body_of(rest_after(3 + match_any(w, i + 3, kForever)), offset);
      if (!body) return std::vector<Node>{};
      return std::vector<Node>{wrap("repeat", {"-1"}, std::move(*body))};
    }
    if ((n = match_any(w, i, kForever)) > 0 || (at(w, i, "repeat") && (n = match_any(w, i + 1, kForever)) > 0 && ++n) ||
        (at(w, i, "loop") && (n = match_any(w, i + 1, kForever)) > 0 && ++n)) {
      saw_control = true;
      auto body = body_of(rest_after(n), offset);
      if (!body) return std::vector<Node>{};
      return std::vector<Node>{wrap("repeat", {"-1"}, std::move(*body))};
    }
    if ((n = match_any(w, i, kOnce)) > 0) {
      saw_control = true;
      auto body = body_of(rest_after(n), offset);
      if (!body) return std::vector<Node>{};
      return std::vector<Node>{wrap("once", {}, std::move(*body))};
    }
    if ((n = match_any(w, i, kRegardless)) > 0) {
      saw_control = true;
      auto body = body_of(rest_after(n), offset);
      if (!body) return std::vector<Node>{};
      return std::vector<Node>{wrap("force_success", {}, std::move(*body))};
    }
    // "repeat 3 times: ..." (the text stage's trailing repeat, taken here so that
    // it can hold control nodes)
    if (at(w, i, "repeat") || at(w, i, "do the following")) {
      std::size_t k = i + (at(w, i, "repeat") ? 1 : 3);
      if (at(w, k, "the following")) k += 2;
      std::optional<long long> count;
      if (at(w, k, "twice")) count = 2, k += 1;
      else if (at(w, k, "thrice")) count = 3, k += 1;
      else if (k + 1 < w.size() && at(w, k + 1, "times")) {
        std::string rest;
        if (auto digits = digits_of(w[k].text, rest); digits && rest.empty() && digits->find('.') == std::string::npos)
          count = std::stoll(*digits);
        else if (auto word = number_word(w[k].text))
          count = static_cast<long long>(*word);
        k += 2;
      }
      if (count && *count > 0 && k < w.size()) {
        auto body = body_of(slice(w, k, w.size()), offset);
        if (!body) return std::vector<Node>{};
        return std::vector<Node>{wrap("repeat", {std::to_string(*count)}, std::move(*body))};
      }
    }
    (void)rest_all;
    return std::nullopt;
  }

  static bool is_repeat_tail(const Words& w, std::size_t from) {
    std::string rest;
    for (std::size_t k = from; k < w.size(); ++k)
      if (w[k].kind == Kind::Word) rest += (rest.empty() ? "" : " ") + w[k].text;
    static constexpr auto tails = std::to_array<std::string_view>(
        {"repeat", "repeat forever", "repeat indefinitely", "keep repeating", "repeat that forever",
         "repeat this forever", "repeat it forever", "loop", "loop forever", "do it forever", "do that forever",
         "do this forever", "repeat endlessly", "repeat over and over", "and repeat", "and repeat forever",
         "then repeat", "then repeat forever", "repeat the whole thing forever", "keep doing that",
         "keep doing this", "keep doing it"});
    return std::find(tails.begin(), tails.end(), rest) != tails.end();
  }

  static bool nothing_after_words(const Words& w, std::size_t from) {
    for (std::size_t k = from; k < w.size(); ++k)
      if (w[k].kind == Kind::Word || w[k].kind == Kind::Quoted) return false;
    return true;
  }

  static std::size_t first_of_kind(const Words& w, Kind kind) {
    for (std::size_t k = 0; k < w.size(); ++k)
      if (w[k].kind == kind) return k;
    return w.size();
  }

  void not_time(const DurationParse& d) {
    saw_control = true;
    error(d.begin, "expected a duration (seconds, milliseconds or minutes), found \"" +
                       std::string(line_.substr(d.begin, d.end - d.begin)) + "\"");
  }
  void not_positive(const DurationParse& d) {
    error(d.begin, "a duration must be more than zero, found \"" + std::string(line_.substr(d.begin, d.end - d.begin)) +
                       "\"");
  }

  // Where a condition said without a comma ends: "if you see the marker say
  // found it" -- at the first clause verb after the condition's own verb.
  std::size_t condition_end(const Words& w) const {
    bool have_verb = false;
    for (std::size_t k = 0; k < w.size(); ++k) {
      if (w[k].kind == Kind::Comma || w[k].kind == Kind::Stop) return k;
      if (w[k].kind != Kind::Word) continue;
      if (at(w, k, "then")) return k;
      if (else_at(w, k) > 0 && k > 0) return k;
      const bool aux = match_any(w, k, kNegations) > 0 || match_any(w, k, kModals) > 0;
      if (aux) continue;
      const bool verb = is_clause_verb(w[k]) || one_of(w[k].text, kSeeVerbs);
      // "while the buoy is visible keep going": a step of its own starts (a time limit
      // such as "within 30 seconds" stays with the condition)
      const bool step_word = at(w, k, "keep") || at(w, k, "wait") || at(w, k, "pause") || at(w, k, "try") ||
                             at(w, k, "repeat");
      if ((verb || step_word) && have_verb) return k;
      if (verb || match_any(w, k, kPresentWords) > 0) have_verb = true;
    }
    return w.size();
  }

  // "if C, T[, otherwise E]"; negated: "unless C, T".
  std::optional<std::vector<Node>> if_construct(const Words& w, bool negated, std::size_t offset) {
    saw_control = true;
    const std::size_t cut = condition_end(w);
    if (cut == 0 || w.empty()) {
      error(offset, "expected a condition after \"" + std::string(negated ? "unless" : "if") + "\"");
      return std::vector<Node>{};
    }
    std::optional<Node> condition = this->condition(slice(w, 0, cut), negated);
    std::size_t k = cut;
    while (k < w.size() && (w[k].kind == Kind::Comma || at(w, k, "then"))) ++k;
    // the else part: after the first else connector
    std::size_t else_pos = w.size();
    std::size_t else_len = 0;
    for (std::size_t j = k; j < w.size(); ++j) {
      if (w[j].kind != Kind::Word) continue;
      if (std::size_t n = match_any(w, j, kRegardless); n > 0) {
        j += n - 1;
        continue;
      }
      if (std::size_t n = else_at(w, j); n > 0) {
        else_pos = j;
        else_len = n;
        break;
      }
    }
    const std::size_t errors_before = errors.size();
    std::vector<Node> then_nodes = sequence(slice(w, k, else_pos));
    if (then_nodes.empty() && errors.size() > errors_before) return std::vector<Node>{};
    if (then_nodes.empty()) {
      error(offset, "expected what to do after the condition of \"" + text_of(slice(w, 0, cut)) + "\"");
      return std::vector<Node>{};
    }
    if (!condition) return std::vector<Node>{};
    std::vector<Node> kids;
    kids.push_back(std::move(*condition));
    kids.push_back(sequence_of(std::move(then_nodes)));
    if (else_pos < w.size()) {
      std::vector<Node> else_nodes = sequence(slice(w, else_pos + else_len, w.size()));
      if (else_nodes.empty()) {
        error(w[else_pos].begin, "expected what to do after \"" + text_of(slice(w, else_pos, else_pos + else_len)) + "\"");
        return std::vector<Node>{};
      }
      kids.push_back(sequence_of(std::move(else_nodes)));
    }
    return std::vector<Node>{form("if", {}, std::move(kids))};
  }

  // "while C, T": a loop while C holds when C is something seen ("while you can
  // see the buoy", "as long as the gate is visible"); otherwise two things at
  // once ("while going forward 5 meters, look for the gate").
  std::optional<std::vector<Node>> while_construct(const Words& w, bool always_condition, std::size_t offset) {
    saw_control = true;
    const std::size_t cut = condition_end(w);
    if (cut == 0 || w.empty()) {
      error(offset, "expected what happens meanwhile after \"while\"");
      return std::vector<Node>{};
    }
    const Words first = slice(w, 0, cut);
    std::size_t k = cut;
    while (k < w.size() && (w[k].kind == Kind::Comma || at(w, k, "then"))) ++k;
    std::vector<Node> rest = sequence(slice(w, k, w.size()));
    if (rest.empty()) {
      error(offset, "expected what to do while \"" + text_of(first) + "\"");
      return std::vector<Node>{};
    }
    // "dive 3 meters, and while diving look for the red buoy": beside the step before
    const Words doer = strip_subject(first);
    const bool same_action = doer.size() == (at(doer, 0, "do") && doer.size() > 1 ? 2u : 1u) &&
                             (at(doer, 0, "do") || at(doer, 0, "doing")) &&
                             (doer.size() == 1 || at(doer, 1, "so") || at(doer, 1, "that") || at(doer, 1, "it") ||
                              at(doer, 1, "this"));
    if (!always_condition &&
        (same_action || (first.size() == 1 && !base_of_gerund(first.front().text).empty()))) {
      Node beside = wrap("parallel", {"-1", "1"}, std::move(rest.front()));
      beside.with_previous = true;
      std::vector<Node> out;
      out.push_back(std::move(beside));
      for (std::size_t j = 1; j < rest.size(); ++j) out.push_back(std::move(rest[j]));
      return out;
    }
    std::optional<Node> head;
    std::string kind;
    if (always_condition || is_perception(first)) {
      head = condition(first, false);
      kind = "while";
    } else {
      bool keep = false, same = false;
      head = step(strip_subject(first), keep, same);
      kind = "parallel";
    }
    if (!head) return std::vector<Node>{};
    // "while the buoy is visible keep going forward 1 meter" is refused: WhileDoElse is not
    // a loop, and under a repeat it would not stop either, because an action used as its
    // condition (Find: a stateful action) keeps its first SUCCESS until the node ends. Plain
    // BT.CPP nodes cannot say "repeat D while C, fail if D fails" without the blackboard.
    if (kind == "while" && rest.front().head == "repeat" && rest.front().args == std::vector<std::string>{"-1"}) {
      error(offset, "cannot loop \"while " + text_of(first) +
                        "\": BehaviorTree.CPP checks an action such as find only once there, so the robot "
                        "would never stop; say how many times (\"go forward 1 meter 5 times\") or until "
                        "what (\"keep going forward 1 meter until you find the gate\")");
      return std::vector<Node>{};
    }
    std::vector<Node> kids;
    kids.push_back(std::move(*head));
    kids.push_back(std::move(rest.front()));
    std::vector<Node> out;
    out.push_back(form(kind, kind == "parallel" ? std::vector<std::string>{"-1", "1"} : std::vector<std::string>{},
                       std::move(kids)));
    for (std::size_t j = 1; j < rest.size(); ++j) out.push_back(std::move(rest[j]));
    return out;
  }

  static Words strip_subject(const Words& w) {
    std::size_t k = 0;
    if (std::size_t n = match_any(w, k, kSubjects); n > 0) k += n;
    return slice(w, k, w.size());
  }

  bool is_perception(const Words& w) const {
    Words c = strip_subject(w);
    std::size_t k = 0;
    while (k < c.size()) {
      if (std::size_t n = match_any(c, k, kNegations); n > 0) { k += n; continue; }
      if (std::size_t n = match_any(c, k, kModals); n > 0) { k += n; continue; }
      break;
    }
    if (k < c.size() && one_of(c[k].text, kSeeVerbs)) return true;
    if (at(c, 0, "there is") || at(c, 0, "there's") || at(c, 0, "there are")) return true;
    for (std::size_t j = 0; j < c.size(); ++j) {
      if ((at(c, j, "is") || at(c, j, "are") || at(c, j, "remains")) &&
          (match_any(c, j + 1, kPresentWords) > 0 || (at(c, j + 1, "not") && match_any(c, j + 2, kPresentWords) > 0)))
        return true;
      if ((at(c, j, "isn't") || at(c, j, "aren't")) && match_any(c, j + 1, kPresentWords) > 0) return true;
    }
    return false;
  }

  // A condition as an action: "you see the gate" -> "find the gate", "the red buoy
  // is there" -> "find the red buoy", "you don't find X" -> invert, "you can grab
  // the net" -> "grab the net".
  std::optional<Node> condition(const Words& words, bool negated) {
    Words c = strip_subject(words);
    std::size_t k = 0;
    while (k < c.size()) {
      if (std::size_t n = match_any(c, k, kNegations); n > 0) {
        negated = !negated;
        k += n;
        continue;
      }
      if (std::size_t n = match_any(c, k, kModals); n > 0) {
        k += n;
        continue;
      }
      break;
    }
    c = slice(c, k, c.size());
    if (c.empty()) {
      error(words.empty() ? 0 : words.front().begin, "expected a condition, found \"" + text_of(words) + "\"");
      return std::nullopt;
    }
    // "there is a flare", "there's no gate"
    for (std::string_view there : {"there is", "there's", "there are", "theres"}) {
      if (!at(c, 0, there) || phrase_length(there) >= c.size()) continue;
      Word find = c.front();
      find.text = "find";
      find.end = find.begin;
      std::size_t from = phrase_length(there);
      if (at(c, from, "no")) {
        negated = !negated;
        ++from;
      }
      Words rewritten{find};
      rewritten.insert(rewritten.end(), c.begin() + static_cast<std::ptrdiff_t>(from), c.end());
      c = std::move(rewritten);
      break;
    }
    // "if you grabbed the net": the action it names
    if (const std::string& v = c.front().text; v.size() > 4 && v.substr(v.size() - 2) == "ed") {
      const std::string stem = v.substr(0, v.size() - 2);
      for (const std::string& base : {stem, stem + "e", stem.substr(0, stem.size() - 1)})
        if (is_verb(base)) {
          c.front().text = base;
          break;
        }
    }
    if (c.front().text == "got" || c.front().text == "brought") c.front().text = c.front().text == "got" ? "get" : "bring";
    if (one_of(c.front().text, kSeeVerbs)) {
      c.front().text = "find";
    } else if (c.front().text != "find") {
      // "the red buoy is there", "there is a flare"
      for (std::size_t j = 1; j < c.size(); ++j) {
        if ((at(c, j, "isn't") || at(c, j, "aren't") || at(c, j, "is not") || at(c, j, "are not")) &&
            match_any(c, j + (at(c, j, "isn't") || at(c, j, "aren't") ? 1 : 2), kPresentWords) > 0) {
          // "the buoy is not there": the same finding, inverted
          negated = !negated;
          const std::size_t length = at(c, j, "isn't") || at(c, j, "aren't") ? 1 : 2;
          c.erase(c.begin() + static_cast<std::ptrdiff_t>(j + 1), c.begin() + static_cast<std::ptrdiff_t>(j + length));
          c[j].text = "is";
        }
        if ((at(c, j, "is") || at(c, j, "are") || at(c, j, "remains")) && match_any(c, j + 1, kPresentWords) > 0) {
          Word find = c.front();
          find.text = "find";
          find.end = find.begin;
          Words rewritten{find};
          rewritten.insert(rewritten.end(), c.begin(), c.begin() + static_cast<std::ptrdiff_t>(j));
          // what follows the "is there" (a modifier such as "within 30 seconds")
          const std::size_t after = j + 1 + match_any(c, j + 1, kPresentWords);
          rewritten.insert(rewritten.end(), c.begin() + static_cast<std::ptrdiff_t>(after), c.end());
          c = std::move(rewritten);
          break;
        }
      }
    }
    bool keep = false, same = false;
    std::optional<Node> node = step(c, keep, same);
    if (!node) {
      if (modifier_only_) error(c.front().begin, "expected a condition, found \"" + text_of(words) + "\"");
      return std::nullopt;
    }
    if (negated) return wrap("invert", {}, std::move(*node));
    return node;
  }

  // ---- one step with its modifiers ----
  // Returns nothing for a step that is only a modifier of the step before
  // (modifier_only_ and modifiers_ then say which) or on an error.
  std::optional<Node> step(const Words& input, bool& keep, bool& same_time) {
    modifier_only_ = false;
    modifiers_.clear();
    Words w = input;
    // leading "and", "but", "you": no part of the clause
    while (!w.empty() && (at(w, 0, "and") || at(w, 0, "but") || at(w, 0, "so") || at(w, 0, "then")))
      w.erase(w.begin());
    if (w.empty()) return std::nullopt;
    if (auto wait = wait_step(w)) return wait;
    if (!errors_after_wait_.empty()) {
      errors.insert(errors.end(), errors_after_wait_.begin(), errors_after_wait_.end());
      errors_after_wait_.clear();
      return std::nullopt;
    }
    // "keep trying to X", "keep X-ing", "try to X"
    enum class Loop { None, Retry, Repeat } loop = Loop::None;
    std::size_t b = 0;
    std::size_t retry_words = 0;
    for (std::string_view opening : {"keep trying to", "keep on trying to", "keep attempting to", "keep retrying to",
                                     "keep retrying", "retry", "keep trying"})
      if (retry_words == 0 && at(w, 0, opening) &&
          (opening.back() == 'o' || (phrase_length(opening) < w.size() &&
                                     !base_of_gerund(w[phrase_length(opening)].text).empty())))
        retry_words = phrase_length(opening);
    if (retry_words > 0) {
      // "keep trying to grab the net up to 3 times" is the text stage's retry
      for (std::size_t j = 0; j < w.size(); ++j)
        if (at(w, j, "times") || at(w, j, "twice") || at(w, j, "thrice")) return leaf(w);
      loop = Loop::Retry;
      b = retry_words;
    } else if (at(w, 0, "keep") || at(w, 0, "never stop") || at(w, 0, "don't stop")) {
      std::size_t g = at(w, 0, "keep") ? 1 : 2;
      if (at(w, g, "on")) ++g;
      if (g < w.size() && !base_of_gerund(w[g].text).empty() && !at(w, 0, "keep going regardless")) {
        // "keep looking for the flare": looking stops when it finds
        const std::string base = base_of_gerund(w[g].text);
        loop = base == "look" || base == "search" || base == "hunt" || base == "seek" ? Loop::Retry : Loop::Repeat;
        b = g;
      }
    } else if (at(w, 0, "try to") || at(w, 0, "attempt to")) {
      b = 2;
    }
    // the first modifier ends the body
    std::size_t m = b < w.size() && modifier_at(w, b) > 0 ? b : w.size();
    for (std::size_t j = b + 1; j < m; ++j)
      if (modifier_at(w, j) > 0) {
        m = j;
        break;
      }
    // "carry on regardless": a modifier of the step before
    Words body = slice(w, b, m);
    if (m < w.size() && (body.empty() || (match_any(body, 0, kCarryOn) == body.size() && loop == Loop::None))) body.clear();
    if (b == 0 && m == w.size() && modifier_at(w, 0) > 0) m = 0, body.clear();
    // modifiers, in the order written, the innermost first
    std::vector<std::pair<std::string, std::vector<std::string>>> mods;
    std::optional<Node> parallel_with;
    std::optional<Node> until_find;  // "keep turning until you see the gate"
    bool until_done = false;
    std::optional<Node> condition_node;
    bool condition_negated = false;
    std::size_t j = body.empty() ? (b < w.size() && modifier_at(w, b) > 0 ? b : m) : m;
    while (j < w.size()) {
      const std::size_t n = modifier_at(w, j);
      if (n == 0) {
        error(w[j].begin, "cannot understand \"" + text_of(slice(w, j, w.size())) + "\" after \"" +
                              text_of(slice(w, 0, j)) + "\"");
        return std::nullopt;
      }
      saw_control = true;
      if (match_any(w, j, kSameTime) == n) {
        same_time = true;
      } else if (at(w, j, "every") && n > 1) {
        const DurationParse d = duration_at(w, j + 1, false);
        mods.push_back({"every", {d.duration.spelling}});
      } else if (match_any(w, j, kForever) == n) {
        // "retry grabbing the net forever", "keep going forward forever": the loop is already forever
        if (loop == Loop::None) mods.push_back({"repeat", {"-1"}});
      } else if (match_any(w, j, kOnce) == n || (n == 1 && w[j].text == "once")) {
        mods.push_back({"once", {}});
      } else if (match_any(w, j, kRegardless) == n) {
        mods.push_back({"force_success", {}});
      } else if (one_of(w[j].text, kUntil)) {
        const Words what = slice(w, j + 1, w.size());
        if (what.empty()) {
          error(w[j].begin, "expected when to stop after \"" + w[j].text + "\"");
          return std::nullopt;
        }
        if (match_any(what, 0, kUntilFailure) == what.size()) {
          mods.push_back({"until_failure", {}});
        } else if (match_any(what, 0, kUntilSuccess) == what.size()) {
          mods.push_back({"retry", {"-1"}});
        } else if (is_perception(what)) {
          until_find = condition(what, false);
          if (!until_find) return std::nullopt;
          mods.push_back({"retry", {"-1"}});
        } else {
          error(w[j].begin, "cannot tell when to stop: \"" + text_of(slice(w, j, w.size())) + "\"");
          return std::nullopt;
        }
        until_done = true;
        j = w.size();
        continue;
      } else if (w[j].text == "while" || w[j].text == "whilst") {
        const Words other = slice(w, j + 1, w.size());
        if (other.empty()) {
          error(w[j].begin, "expected what happens meanwhile after \"while\"");
          return std::nullopt;
        }
        if (is_perception(other)) {
          condition_node = condition(other, false);
          if (!condition_node) return std::nullopt;
          mods.push_back({"while", {}});
        } else {
          bool k2 = false, s2 = false;
          parallel_with = step(strip_subject(other), k2, s2);
          if (!parallel_with) return std::nullopt;
          mods.push_back({"parallel", {"-1", "1"}});
        }
        j = w.size();
        continue;
      } else if (w[j].text == "unless" || w[j].text == "if") {
        const Words what = slice(w, j + 1, w.size());
        condition_negated = w[j].text == "unless";
        condition_node = condition(what, condition_negated);
        if (!condition_node) return std::nullopt;
        mods.push_back({"if", {}});
        j = w.size();
        continue;
      } else {
        // a duration modifier: timeout or delay
        const DurationParse d = duration_after(w, j);
        if (d.status == DurationStatus::NotPositive) {
          not_positive(d);
          return std::nullopt;
        }
        if (d.status == DurationStatus::NotTime) {
          not_time(d);
          return std::nullopt;
        }
        // "after 5 seconds", "in 20 seconds": a delay; every longer head is a time limit
        const bool delay = (at(w, j, "after") || at(w, j, "in")) && duration_at(w, j + 1, false).status == d.status &&
                           duration_at(w, j + 1, false).duration.next == d.duration.next;
        mods.push_back({delay ? "delay" : "timeout", {d.duration.spelling}});
        j = d.duration.next;
        continue;
      }
      j += n;
    }
    if (body.empty()) {
      if (loop != Loop::None || mods.empty()) {
        error(w.front().begin, "expected an action in \"" + text_of(w) + "\"");
        return std::nullopt;
      }
      modifier_only_ = true;
      modifiers_ = std::move(mods);
      return std::nullopt;
    }
    // "keep searching until you find the gate" / "... until you find it": what is looked for
    const bool bare_search = body.size() == 1 && (at(body, 0, "searching") || at(body, 0, "looking") ||
                                                  at(body, 0, "search") || at(body, 0, "look") ||
                                                  at(body, 0, "hunting") || at(body, 0, "seeking"));
    if (bare_search && !until_find) {
      Word for_word = body.front(), it_word = body.front();
      for_word.text = "for";
      it_word.text = "it";
      for_word.begin = for_word.end = it_word.begin = it_word.end = body.front().end;
      body.push_back(for_word);
      body.push_back(it_word);
    }
    // "keep until ...": a loop word with no action in it
    if (std::all_of(body.begin(), body.end(), [](const Word& word) {
          return word.text == "keep" || word.text == "try" || word.text == "repeat" || word.text == "retry" ||
                 word.text == "on" || word.text == "it" || word.text == "to";
        })) {
      error(body.front().begin, "expected an action in \"" + text_of(w) + "\"");
      return std::nullopt;
    }
    Node node = bare_search && until_find ? std::move(*until_find) : leaf(body);
    if (bare_search && until_find) until_find.reset();
    if (until_find) {
      const bool body_finds = one_of(body.front().text, kSeeVerbs) || at(body, 0, "look") || at(body, 0, "search") ||
                              at(body, 0, "seek") || at(body, 0, "looking") || at(body, 0, "searching");
      if (!body_finds) {
        std::vector<Node> kids;
        kids.push_back(std::move(node));
        kids.push_back(std::move(*until_find));
        node = form("seq", {}, std::move(kids));
      }
    }
    if (loop == Loop::Retry && !until_done) mods.insert(mods.begin(), {"retry", {"-1"}});
    if (loop == Loop::Repeat && !until_done) {
      mods.insert(mods.begin(), {"repeat", {"-1"}});
      keep = true;
    }
    if (loop != Loop::None) saw_control = true;
    for (auto& [head, args] : mods) {
      if (head == "parallel") {
        std::vector<Node> kids;
        kids.push_back(std::move(node));
        kids.push_back(std::move(*parallel_with));
        node = form("parallel", args, std::move(kids));
      } else if (head == "every") {
        std::vector<Node> kids;
        kids.push_back(std::move(node));
        kids.push_back(form("sleep", args, {}));
        node = wrap("repeat", {"-1"}, form("seq", {}, std::move(kids)));
      } else if (head == "while" || head == "if") {
        std::vector<Node> kids;
        kids.push_back(std::move(*condition_node));
        kids.push_back(std::move(node));
        node = form(head, {}, std::move(kids));
      } else {
        node = wrap(head, args, std::move(node));
      }
    }
    if (keep && node.head != "repeat") keep = false;
    return node;
  }

  std::vector<text::TextError> errors_after_wait_;

  // "wait 5 seconds", "pause for 2 secs", "hold position for 30s", "stay put for 10 seconds".
  std::optional<Node> wait_step(const Words& w) {
    static constexpr auto starts = std::to_array<std::string_view>({
        "wait", "pause", "hold position", "hold on", "hold", "stay put", "stay there", "stay here", "stay",
        "sit tight", "sleep", "idle", "rest", "hang on", "hang tight", "hold still", "stand by", "standby",
        "hover", "delay", "hold station", "keep still", "stay still", "wait around", "chill", "stop for", "halt for",
        "stop there for", "stay where you are for", "hold your position for"});
    const std::size_t n = match_any(w, 0, starts);
    if (n == 0) return std::nullopt;
    saw_control = true;
    std::size_t k = n;
    static constexpr auto fillers = std::to_array<std::string_view>({
        "for", "like", "about", "around", "roughly", "approximately", "approx", "a further", "another", "there"});
    while (std::size_t f = match_any(w, k, fillers)) k += f;
    const DurationParse d = duration_at(w, k, true);
    if (d.status == DurationStatus::None) {
      errors_after_wait_.push_back({w.front().begin, "\"" + text_of(w) + "\": expected how long to " + w.front().text +
                                                       " (for example \"" + w.front().text + " 5 seconds\")"});
      return std::nullopt;
    }
    if (d.status == DurationStatus::NotTime) {
      errors_after_wait_.push_back({d.begin, "expected a duration (seconds, milliseconds or minutes), found \"" +
                                                 std::string(line_.substr(d.begin, d.end - d.begin)) + "\""});
      return std::nullopt;
    }
    if (d.status == DurationStatus::NotPositive) {
      errors_after_wait_.push_back({d.begin, "a duration must be more than zero, found \"" +
                                                 std::string(line_.substr(d.begin, d.end - d.begin)) + "\""});
      return std::nullopt;
    }
    std::size_t next = d.duration.next;
    if (at(w, next, "or so")) next += 2;
    if (next < w.size()) {
      errors_after_wait_.push_back({w[next].begin, "cannot understand \"" + text_of(slice(w, next, w.size())) +
                                                       "\" after \"" + text_of(slice(w, 0, next)) + "\""});
      return std::nullopt;
    }
    return form("sleep", {d.duration.spelling}, {});
  }

  // The duration of a timeout/delay modifier at j ("within 30 s", "in under a
  // minute", "for 45 seconds", "give up after 15 seconds", "after 5 seconds").
  DurationParse duration_after(const Words& w, std::size_t j) const {
    static constexpr auto heads = std::to_array<std::string_view>({
        "within",         "in under",      "in less than",   "for at most",   "for up to",  "for no more than",
        "give up after",  "but give up after", "and give up after", "time out after", "timeout after",
        "with a timeout of", "for",        "after",          "in",            "give up in",
        "timeout",        "time out",      "timeout of",     "time limit",    "time limit of", "with a time limit of",
        "at most",        "max",           "tops",           "no longer than", "in no more than", "in at most",
        "and give up after", "give up if it takes more than"});
    const std::size_t n = match_any(w, j, heads);
    if (n == 0) return {};
    return duration_at(w, j + n, false);
  }

  // Length of the modifier starting at j, 0 if none.
  std::size_t modifier_at(const Words& w, std::size_t j) const {
    if (j >= w.size() || w[j].kind != Kind::Word) return 0;
    if (std::size_t n = match_any(w, j, kSameTime)) return n;
    if (std::size_t n = match_any(w, j, kForever)) return n;
    if (std::size_t n = match_any(w, j, kOnce)) return n;
    if (std::size_t n = match_any(w, j, kRegardless)) return n;
    if (w[j].text == "every") {  // "say ping every 10 seconds"
      const DurationParse d = duration_at(w, j + 1, false);
      if (d.status == DurationStatus::Ok) return d.duration.next - j;
    }
    // "once" closing a step ("go forward once" is not "once you ...")
    if (w[j].text == "once" && (j + 1 == w.size() || modifier_at(w, j + 1) > 0)) return 1;
    if (one_of(w[j].text, kUntil)) return 1;
    if ((w[j].text == "while" || w[j].text == "whilst") && j + 1 < w.size()) return 1;
    if (w[j].text == "unless" && j + 1 < w.size()) return 1;
    if (w[j].text == "if" && j + 1 < w.size() && else_at(w, j) == 0) return 1;
    const DurationParse d = duration_after(w, j);
    if (d.status == DurationStatus::Ok || d.status == DurationStatus::NotPositive) return d.duration.next - j;
    // "within 3 meters": a modifier with the wrong unit, reported by the caller
    if (d.status == DurationStatus::NotTime && (at(w, j, "within") || at(w, j, "give up after"))) return 1;
    return 0;
  }

  // A plain action clause: its words go to the text stage (an -ing verb read as
  // its base form: "going forward 5 meters" -> "go forward 5 meters").
  Node leaf(const Words& w) {
    Node node;
    Words words = strip_subject(w);
    if (words.empty()) words = w;
    for (std::size_t k = 0; k < words.size(); ++k) {
      const Word& word = words[k];
      // the words as written, unless this layer rewrote the word ("see" -> "find")
      std::string text(line_.substr(word.begin, word.end - word.begin));
      std::string lower = text;
      for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (word.kind == Kind::Word && lower != word.text) text = word.text;
      if (word.kind == Kind::Word && (k == 0 || at(words, k - 1, "and"))) {
        if (std::string base = base_of_gerund(word.text); !base.empty()) text = base;
        // the model knows "look for" (seed), not "search for"
        if ((text == "search" || text == "hunt" || text == "scan") && at(words, k + 1, "for")) text = "look";
        if (text == "look" && at(words, k + 1, "around for")) {  // "look around for the gate"
          node.leaf.push_back({"look", word.begin, word.end});
          ++k;
          continue;
        }
      }
      node.leaf.push_back({std::move(text), word.begin, word.end});
    }
    node.source = {words.front().begin, words.back().end};
    return node;
  }

  // the modifiers of a modifier-only step applied to the step before it
  static Node apply(Node node, std::vector<std::pair<std::string, std::vector<std::string>>>& mods) {
    for (auto& [head, args] : mods) node = wrap(head, args, std::move(node));
    return node;
  }
};

void number_leaves(Node& node, std::vector<Node*>& leaves) {
  if (is_leaf(node)) {
    node.leaf_index = leaves.size();
    leaves.push_back(&node);
  }
  for (Node& child : node.children) number_leaves(child, leaves);
}

std::size_t count_forms(const std::vector<std::string>& tokens) {
  std::size_t forms = 0;
  int depth = 0;
  for (const std::string& t : tokens) {
    if (t == "(" && depth++ == 0) ++forms;
    if (t == ")") --depth;
  }
  return forms;
}

void emit(const Node& node, const std::vector<std::vector<std::string>>& leaf_steps, bool splice,
          std::vector<std::string>& out) {
  if (is_leaf(node)) {
    const std::vector<std::string>& steps = leaf_steps[node.leaf_index];
    const bool wrap_seq = !splice && count_forms(steps) > 1;
    if (wrap_seq) out.insert(out.end(), {"(", "seq"});
    out.insert(out.end(), steps.begin(), steps.end());
    if (wrap_seq) out.emplace_back(")");
    return;
  }
  if (node.head == "seq" && splice) {
    for (const Node& child : node.children) emit(child, leaf_steps, true, out);
    return;
  }
  out.emplace_back("(");
  out.push_back(node.head);
  for (const std::string& arg : node.args) {
    for (const std::string& token : nn::tokenize(arg)) out.push_back(token);
  }
  for (const Node& child : node.children) emit(child, leaf_steps, node.head == "seq", out);
  out.emplace_back(")");
}

}  // namespace

bool is_control_label(std::string_view label) {
  return label == "forever" || label == "once" || label == "regardless" || label == "meanwhile";
}

Result structure(std::string_view line, const text::AnonymizeOptions& options) {
  Result result;
  std::size_t start = 0;
  // "patrol: ..." -- the routine label is not part of the command
  {
    const text::AnonymizeResult plain = text::anonymize(line, options);
    if (plain.utterance.label && !is_control_label(*plain.utterance.label)) {
      start = plain.utterance.label_source.end;
      const std::size_t colon = line.find(':', start);
      if (colon != std::string_view::npos) start = colon + 1;
    }
  }
  const Words words = tokenize(line, start);
  Parser parser(line);
  std::vector<Node> nodes;
  std::size_t s = 0;
  for (std::size_t k = 0; k <= words.size(); ++k) {
    if (k == words.size() || words[k].kind == Kind::Stop) {
      std::vector<Node> sentence = parser.sequence(slice(words, s, k));
      for (Node& n : sentence) nodes.push_back(std::move(n));
      s = k + 1;
    }
  }
  if (!parser.saw_control && !parser.own_else) return result;
  if (!parser.errors.empty()) {
    result.errors = std::move(parser.errors);
    return result;
  }
  Structure out;
  out.root = form("seq", {}, std::move(nodes));
  if (!is_control(out.root) && !parser.own_else) return result;

  // The leaves written out as one plain command, "A then B then C".
  std::vector<Node*> leaves;
  number_leaves(out.root, leaves);
  std::string synthesized;
  std::vector<std::size_t> begin_of, end_of;  // per synthesized byte: line bytes
  std::vector<text::ByteRange> leaf_span;
  for (Node* leaf : leaves) {
    if (!synthesized.empty()) {
      for (char c : std::string_view(" then ")) {
        synthesized += c;
        begin_of.push_back(leaf->source.begin);
        end_of.push_back(leaf->source.begin);
      }
    }
    const std::size_t leaf_begin = synthesized.size();
    for (std::size_t p = 0; p < leaf->leaf.size(); ++p) {
      const Piece& piece = leaf->leaf[p];
      if (p > 0) {
        synthesized += ' ';
        begin_of.push_back(piece.begin);
        end_of.push_back(piece.begin);
      }
      const bool verbatim = piece.end - piece.begin == piece.text.size() &&
                            line.substr(piece.begin, piece.end - piece.begin) == piece.text;
      for (std::size_t c = 0; c < piece.text.size(); ++c) {
        synthesized += piece.text[c];
        begin_of.push_back(verbatim ? piece.begin + c : piece.begin);
        end_of.push_back(verbatim ? piece.begin + c + 1 : std::max(piece.end, piece.begin + 1));
      }
    }
    leaf_span.push_back({leaf_begin, synthesized.size()});
  }
  begin_of.push_back(line.size());
  end_of.push_back(line.size());
  text::AnonymizeOptions leaf_options = options;
  text::AnonymizeResult anonymized = text::anonymize(synthesized, leaf_options);
  auto remap = [&](text::ByteRange r) -> text::ByteRange {
    const std::size_t b = std::min(r.begin, begin_of.size() - 1);
    const std::size_t e = r.end > r.begin ? std::min(r.end - 1, end_of.size() - 1) : b;
    return {begin_of[b], std::max(end_of[e], begin_of[b])};
  };
  if (!anonymized.ok()) {
    for (const text::TextError& e : anonymized.errors)
      result.errors.push_back({begin_of[std::min(e.offset, begin_of.size() - 1)], e.message});
    return result;
  }
  out.utterance = std::move(anonymized.utterance);
  text::Utterance& u = out.utterance;
  if (u.repeat_tail) {
    result.errors.push_back({remap(u.repeat_tail->source).begin,
                             "a trailing \"repeat N times\" cannot be combined with these control words; say "
                             "\"repeat N times: ...\" at the start"});
    return result;
  }
  // each clause group belongs to the leaf its first word comes from
  std::vector<bool> leaf_has_group(leaves.size(), false);
  for (const text::ClauseGroup& group : u.groups) {
    const std::size_t first = group.begin < u.token_sources.size() ? u.token_sources[group.begin].begin : 0;
    std::size_t leaf = 0;
    while (leaf + 1 < leaf_span.size() && first >= leaf_span[leaf + 1].begin) ++leaf;
    out.leaf_of_group.push_back(leaf);
    leaf_has_group[leaf] = true;
  }
  for (std::size_t k = 0; k < leaves.size(); ++k) {
    if (!leaf_has_group[k]) {
      result.errors.push_back({leaves[k]->source.begin, "cannot understand \"" +
                                                          std::string(line.substr(leaves[k]->source.begin,
                                                                                  leaves[k]->source.end -
                                                                                      leaves[k]->source.begin)) +
                                                          "\": no action in it"});
    }
  }
  if (!result.errors.empty()) return result;
  for (text::ByteRange& r : u.token_sources) r = remap(r);
  for (text::ExtractedValue& v : u.values) v.source = remap(v.source);
  for (text::RepeatCount& c : u.counts) c.source = remap(c.source);
  for (text::RoutineCall& r : u.routines) r.source = remap(r.source);
  result.structure = std::move(out);
  return result;
}

std::vector<std::string> assemble(const Structure& structure,
                                  const std::vector<std::vector<std::string>>& group_steps) {
  std::size_t leaves = 0;
  for (std::size_t leaf : structure.leaf_of_group) leaves = std::max(leaves, leaf + 1);
  std::vector<std::vector<std::string>> leaf_steps(leaves);
  for (std::size_t g = 0; g < group_steps.size() && g < structure.leaf_of_group.size(); ++g) {
    auto& steps = leaf_steps[structure.leaf_of_group[g]];
    steps.insert(steps.end(), group_steps[g].begin(), group_steps[g].end());
  }
  std::vector<std::string> out;
  emit(structure.root, leaf_steps, false, out);
  return out;
}

std::string describe(const Structure& structure) {
  const text::Utterance& u = structure.utterance;
  std::vector<std::vector<std::string>> groups;
  for (const text::ClauseGroup& group : u.groups) {
    std::string clause = "[";
    for (std::size_t k = group.begin; k < group.end; ++k) clause += (k > group.begin ? " " : "") + u.tokens[k];
    groups.push_back({clause + "]"});
  }
  std::string out;
  for (const std::string& token : assemble(structure, groups)) out += (out.empty() ? "" : " ") + token;
  return out;
}

}  // namespace nlbtc::frontend::control
