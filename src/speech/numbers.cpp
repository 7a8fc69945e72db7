// Numbers between the two ways they exist here: the digits typed commands hold
// and the words a person says (and the recognizer writes).
#include <array>
#include <cctype>
#include <optional>
#include <vector>

#include "nlbtc/speech_model.hpp"
#include "split_words.hpp"

namespace nlbtc::speech {
namespace {

constexpr std::array<std::string_view, 20> kSmall = {
    "zero",    "one",     "two",       "three",    "four",     "five",    "six",
    "seven",   "eight",   "nine",      "ten",      "eleven",   "twelve",  "thirteen",
    "fourteen", "fifteen", "sixteen",  "seventeen", "eighteen", "nineteen"};
constexpr std::array<std::string_view, 10> kTens = {"",      "",      "twenty",  "thirty", "forty",
                                                    "fifty", "sixty", "seventy", "eighty", "ninety"};

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

std::string below_thousand(int n) {
  std::string out;
  if (n >= 100) {
    out = std::string(kSmall[static_cast<std::size_t>(n / 100)]) + " hundred";
    n %= 100;
    if (n == 0) return out;
    out += " ";
  }
  if (n < 20) return out + std::string(kSmall[static_cast<std::size_t>(n)]);
  out += kTens[static_cast<std::size_t>(n / 10)];
  if (n % 10) out += " " + std::string(kSmall[static_cast<std::size_t>(n % 10)]);
  return out;
}

std::string integer_to_words(std::string_view digits) {
  // Long digit strings (serial numbers) are read digit by digit, as people do.
  if (digits.size() > 6 || (digits.size() > 1 && digits[0] == '0')) {
    std::string out;
    for (char c : digits) out += (out.empty() ? "" : " ") + std::string(kSmall[static_cast<std::size_t>(c - '0')]);
    return out;
  }
  const int n = std::stoi(std::string(digits));
  if (n == 0) return "zero";
  std::string out;
  if (n >= 1000) out = below_thousand(n / 1000) + " thousand";
  if (n % 1000) out += (out.empty() ? "" : " ") + below_thousand(n % 1000);
  return out;
}

std::optional<int> small_value(std::string_view w) {
  for (std::size_t i = 0; i < kSmall.size(); ++i)
    if (kSmall[i] == w) return static_cast<int>(i);
  return std::nullopt;
}
std::optional<int> tens_value(std::string_view w) {
  for (std::size_t i = 2; i < kTens.size(); ++i)
    if (kTens[i] == w) return static_cast<int>(i * 10);
  return std::nullopt;
}

using detail::split_words;

// Reads an integer said in words from words[at..]; returns the value and how many words it took.
std::optional<std::pair<long, std::size_t>> read_integer(const std::vector<std::string>& w, std::size_t at) {
  long total = 0, group = 0;
  std::size_t i = at;
  bool any = false;
  enum class Last { None, Small, Tens, Hundred, Thousand } last = Last::None;
  while (i < w.size()) {
    if (auto s = small_value(w[i]); s && (last == Last::None || last == Last::Hundred || last == Last::Thousand ||
                                          (last == Last::Tens && *s < 10 && *s > 0))) {
      group += *s;
      last = Last::Small;
    } else if (auto t = tens_value(w[i]); t && (last == Last::None || last == Last::Hundred || last == Last::Thousand)) {
      group += *t;
      last = Last::Tens;
    } else if (w[i] == "hundred" && last == Last::Small) {
      group = (group == 0 ? 1 : group) * 100;
      last = Last::Hundred;
    } else if (w[i] == "thousand" && last != Last::None && last != Last::Thousand) {
      total += (group == 0 ? 1 : group) * 1000;
      group = 0;
      last = Last::Thousand;
    } else if (w[i] == "a" && !any && i + 1 < w.size() && (w[i + 1] == "hundred" || w[i + 1] == "thousand")) {
      group = 1;
      last = Last::Small;
    } else if (w[i] == "and" && (last == Last::Hundred || last == Last::Thousand) && i + 1 < w.size() &&
               (small_value(w[i + 1]) || tens_value(w[i + 1]))) {
      // "two hundred and fifty"
    } else {
      break;
    }
    any = true;
    ++i;
  }
  if (!any || last == Last::None) return std::nullopt;
  return std::pair{total + group, i - at};
}

std::string unit_word(std::string_view abbreviation) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kUnits = {{
      {"m", "meters"},     {"cm", "centimeters"}, {"mm", "millimeters"}, {"km", "kilometers"},
      {"ft", "feet"},      {"in", "inches"},      {"yd", "yards"},       {"deg", "degrees"},
      {"degs", "degrees"}, {"°", "degrees"},      {"rad", "radians"},    {"rads", "radians"},
  }};
  for (const auto& [abbr, word] : kUnits)
    if (abbr == abbreviation) return std::string(word);
  return {};
}

}  // namespace

std::string number_to_words(std::string_view number) {
  std::string_view n = number;
  std::string sign;
  if (!n.empty() && (n[0] == '-' || n[0] == '+')) {
    sign = n[0] == '-' ? "minus " : "plus ";
    n.remove_prefix(1);
  }
  const std::size_t dot = n.find('.');
  const std::string_view whole = n.substr(0, dot);
  const std::string_view fraction = dot == std::string_view::npos ? std::string_view{} : n.substr(dot + 1);
  if ((whole.empty() && fraction.empty()) || (!whole.empty() && !all_digits(whole)) ||
      (dot != std::string_view::npos && !all_digits(fraction)))
    return std::string(number);
  std::string out = sign;
  out += whole.empty() ? "point" : integer_to_words(whole);
  if (!fraction.empty()) {
    if (!whole.empty()) out += " point";
    for (char c : fraction) out += " " + std::string(kSmall[static_cast<std::size_t>(c - '0')]);
  }
  return out;
}

std::string words_to_numbers(std::string_view transcript) {
  const std::vector<std::string> w = split_words(transcript);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < w.size();) {
    std::string sign;
    std::size_t at = i;
    if ((w[i] == "minus" || w[i] == "negative") && i + 1 < w.size()) {
      sign = "-";
      at = i + 1;
    }
    const auto integer = read_integer(w, at);
    const bool leading_point = !integer && at < w.size() && w[at] == "point" && at + 1 < w.size() &&
                               small_value(w[at + 1]) && *small_value(w[at + 1]) < 10;
    if (!integer && !leading_point) {
      out.push_back(w[i]);
      ++i;
      continue;
    }
    std::string digits = sign + (integer ? std::to_string(integer->first) : "0");
    std::size_t next = integer ? at + integer->second : at;
    if (next + 1 < w.size() && w[next] == "point" && small_value(w[next + 1]) && *small_value(w[next + 1]) < 10) {
      digits += ".";
      ++next;
      while (next < w.size() && small_value(w[next]) && *small_value(w[next]) < 10) {
        digits += static_cast<char>('0' + *small_value(w[next]));
        ++next;
      }
    }
    out.push_back(digits);
    i = next;
  }
  std::string joined;
  for (const std::string& s : out) joined += (joined.empty() ? "" : " ") + s;
  return joined;
}

std::string spoken_form(std::string_view typed, bool keep_pauses) {
  // Separate what people type around words; keep '.' and '-' inside numbers and '°' (two bytes in UTF-8).
  std::string spaced;
  for (std::size_t i = 0; i < typed.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(typed[i]);
    const bool digit_before = i > 0 && std::isdigit(static_cast<unsigned char>(typed[i - 1]));
    const bool digit_after = i + 1 < typed.size() && std::isdigit(static_cast<unsigned char>(typed[i + 1]));
    if (std::isalnum(c) || c == '\'' || c >= 0x80) {
      spaced += static_cast<char>(std::tolower(c));
    } else if (c == '.' && digit_after) {
      spaced += '.';
    } else if (c == '-' && digit_after && !digit_before) {
      spaced += '-';
    } else if (c == '&') {
      spaced += " and ";
    } else if (keep_pauses && (c == ',' || c == ';')) {
      spaced += " , ";
    } else {
      spaced += ' ';
    }
  }
  std::vector<std::string> out;
  bool after_number = false;
  for (std::string word : split_words(spaced)) {
    while (!word.empty() && word.front() == '\'') word.erase(word.begin());
    while (!word.empty() && word.back() == '\'') word.pop_back();
    if (word.empty()) continue;
    if (word == ",") {
      if (!out.empty() && out.back() != ",") out.push_back(word);
      after_number = false;
      continue;
    }
    // A number, perhaps with a glued unit: "250mm", "2.5m", "30°".
    std::size_t end = 0;
    if (word[0] == '-' || word[0] == '.') end = 1;
    while (end < word.size() && (std::isdigit(static_cast<unsigned char>(word[end])) || word[end] == '.')) ++end;
    const bool has_digit = end > 0 && std::isdigit(static_cast<unsigned char>(word[end - 1]));
    if (has_digit) {
      out.push_back(number_to_words(word.substr(0, end)));
      const std::string unit = word.substr(end);
      if (!unit.empty()) {
        const std::string spelled = unit_word(unit);
        out.push_back(spelled.empty() ? unit : spelled);
      }
      after_number = unit.empty();
      continue;
    }
    // "3 m" is "three meters", but "move 4 in the z direction" keeps its "in".
    if (after_number && word != "in") {
      if (const std::string spelled = unit_word(word); !spelled.empty()) word = spelled;
    }
    if (word == "°") word = "degrees";
    out.push_back(word);
    after_number = false;
  }
  std::string joined;
  for (const std::string& s : out) joined += (joined.empty() ? "" : " ") + s;
  return joined;
}

}  // namespace nlbtc::speech
