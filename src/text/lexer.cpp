#include "lexer.hpp"

#include <charconv>
#include <cstdint>
#include <cstdio>

#include "lexicon.hpp"

namespace nlbtc::text::detail {
namespace {

constexpr char32_t invalid_code_point = 0xFFFFFFFF;

struct Decoded {
  char32_t code_point = invalid_code_point;
  std::size_t length = 1;
};

// Strict UTF-8: no overlong forms, no surrogates, nothing above U+10FFFF.
Decoded decode(std::string_view text, std::size_t pos) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(pos);
  if (lead < 0x80) return {lead, 1};
  std::size_t length = 0;
  char32_t code_point = 0;
  char32_t minimum = 0;
  if ((lead & 0xE0) == 0xC0) {
    length = 2, code_point = lead & 0x1F, minimum = 0x80;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, code_point = lead & 0x0F, minimum = 0x800;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, code_point = lead & 0x07, minimum = 0x10000;
  } else {
    return {};
  }
  if (pos + length > text.size()) return {};
  for (std::size_t i = 1; i < length; ++i) {
    const unsigned char next = byte(pos + i);
    if ((next & 0xC0) != 0x80) return {};
    code_point = (code_point << 6) | (next & 0x3F);
  }
  if (code_point < minimum || code_point > 0x10FFFF || (code_point >= 0xD800 && code_point <= 0xDFFF)) return {};
  return {code_point, length};
}

bool is_ascii_space(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
bool is_ascii_alnum(unsigned char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(unsigned char c) { return c >= '0' && c <= '9'; }

bool is_double_quote(char32_t cp) { return cp == U'"' || cp == U'\u201C' || cp == U'\u201D'; }
bool is_single_quote(char32_t cp) { return cp == U'\'' || cp == U'\u2018' || cp == U'\u2019'; }
bool is_closing_single_quote(char32_t cp) { return cp == U'\'' || cp == U'\u2019'; }
bool is_clause_punct(char32_t cp) {
  return cp == U',' || cp == U';' || cp == U'.' || cp == U'!' || cp == U'?' || cp == U':';
}

bool is_unicode_separator(char32_t cp) {
  return cp == 0xA0 || (cp >= 0x2000 && cp <= 0x200B) || cp == 0x2013 || cp == 0x2014 || cp == 0x2026 ||
         cp == 0x3000 || cp == 0xFEFF || cp == 0xB0;
}

bool is_word_code_point(char32_t cp) {
  if (cp < 0x80) return is_ascii_alnum(static_cast<unsigned char>(cp)) || cp == U'_';
  return !is_single_quote(cp) && !is_double_quote(cp) && !is_unicode_separator(cp);
}

std::string column_text(std::size_t offset) { return "column " + std::to_string(offset + 1); }

class Lexer {
 public:
  Lexer(std::string_view text, ErrorSink& errors) : text_(text), errors_(errors) {
    result_.unusable.assign(text.size(), false);
  }

  LexedText run() {
    mark_unusable_bytes();
    while (pos_ < text_.size()) step();
    return std::move(result_);
  }

 private:
  void mark_unusable_bytes() {
    std::size_t pos = 0;
    while (pos < text_.size()) {
      const Decoded decoded = decode(text_, pos);
      if (decoded.code_point == invalid_code_point) {
        const std::size_t start = pos;
        while (pos < text_.size() && decode(text_, pos).code_point == invalid_code_point) result_.unusable[pos++] = true;
        errors_.add(start, "invalid UTF-8 (" + std::to_string(pos - start) + " byte" + (pos - start == 1 ? "" : "s") +
                               ") at " + column_text(start));
        continue;
      }
      const char32_t cp = decoded.code_point;
      if ((cp < 0x20 && !is_ascii_space(static_cast<unsigned char>(cp))) || cp == 0x7F) {
        const std::size_t start = pos;
        while (pos < text_.size()) {
          const unsigned char c = static_cast<unsigned char>(text_[pos]);
          if (!((c < 0x20 && !is_ascii_space(c)) || c == 0x7F)) break;
          result_.unusable[pos++] = true;
        }
        char code[16];
        std::snprintf(code, sizeof code, "0x%02X", static_cast<unsigned>(cp));
        errors_.add(start, std::string("control character ") + code + " at " + column_text(start));
        continue;
      }
      pos += decoded.length;
    }
  }

  Decoded at(std::size_t pos) const {
    if (pos >= text_.size() || result_.unusable[pos]) return {};
    return decode(text_, pos);
  }

  bool word_char_at(std::size_t pos) const {
    const Decoded d = at(pos);
    return d.code_point != invalid_code_point && is_word_code_point(d.code_point);
  }

  bool at_token_start() const { return pos_ != last_word_end_; }

  void step() {
    if (result_.unusable[pos_]) {
      ++pos_;
      return;
    }
    const Decoded d = decode(text_, pos_);
    const char32_t cp = d.code_point;
    if (cp < 0x80 && is_ascii_space(static_cast<unsigned char>(cp))) {
      ++pos_;
    } else if (is_double_quote(cp)) {
      lex_quoted(d.length, /*single=*/false);
    } else if (is_single_quote(cp) && at_token_start()) {
      lex_quoted(d.length, /*single=*/true);
    } else if (number_starts()) {
      lex_number();
    } else if (is_word_code_point(cp)) {
      lex_word();
    } else if (is_clause_punct(cp)) {
      push(ItemKind::Punct, std::string(1, static_cast<char>(cp)), pos_, pos_ + 1);
      ++pos_;
    } else if (cp == U'&') {
      push(ItemKind::Word, "and", pos_, pos_ + 1);
      ++pos_;
    } else if (cp == U'\u00B0' && !result_.items.empty() && result_.items.back().kind == ItemKind::Number) {
      push(ItemKind::Word, "degrees", pos_, pos_ + d.length);
      pos_ += d.length;
    } else {
      pos_ += d.length;  // other symbols separate words and are dropped
    }
  }

  void push(ItemKind kind, std::string text, std::size_t begin, std::size_t end, double number = 0.0) {
    Item item;
    item.kind = kind;
    item.text = std::move(text);
    item.number = number;
    item.source = ByteRange{begin, end};
    result_.items.push_back(std::move(item));
  }

  void lex_quoted(std::size_t quote_length, bool single) {
    const std::size_t open = pos_;
    const std::size_t content_begin = pos_ + quote_length;
    std::size_t scan = content_begin;
    while (scan < text_.size()) {
      const Decoded d = at(scan);
      if (d.code_point == invalid_code_point) {
        ++scan;
        continue;
      }
      const bool closes = single ? is_closing_single_quote(d.code_point) && !word_char_at(scan + d.length)
                                 : is_double_quote(d.code_point);
      if (closes) {
        push(ItemKind::Quoted, usable_bytes(content_begin, scan), open, scan + d.length);
        pos_ = scan + d.length;
        last_word_end_ = pos_;
        return;
      }
      scan += d.length;
    }
    errors_.add(open, "unterminated quoted string starting at " + column_text(open));
    push(ItemKind::Quoted, usable_bytes(content_begin, text_.size()), open, text_.size());
    pos_ = text_.size();
  }

  std::string usable_bytes(std::size_t begin, std::size_t end) const {
    std::string out;
    out.reserve(end - begin);
    for (std::size_t i = begin; i < end; ++i)
      if (!result_.unusable[i]) out.push_back(text_[i]);
    return out;
  }

  bool digit_at(std::size_t pos) const {
    return pos < text_.size() && !result_.unusable[pos] && is_digit(static_cast<unsigned char>(text_[pos]));
  }

  bool number_starts() const {
    const char c = text_[pos_];
    if (is_digit(static_cast<unsigned char>(c))) return true;
    if (!at_token_start()) return false;
    if (c == '.') return digit_at(pos_ + 1);
    if (c == '+' || c == '-') return digit_at(pos_ + 1) || (pos_ + 1 < text_.size() && text_[pos_ + 1] == '.' && digit_at(pos_ + 2));
    return false;
  }

  void lex_number() {
    const std::size_t begin = pos_;
    std::string spelling;
    if (text_[pos_] == '-') spelling.push_back('-');
    if (text_[pos_] == '+' || text_[pos_] == '-') ++pos_;
    if (!digit_at(pos_)) spelling.push_back('0');  // ".5" -> "0.5"
    while (digit_at(pos_)) spelling.push_back(text_[pos_++]);
    if (pos_ < text_.size() && text_[pos_] == '.' && digit_at(pos_ + 1)) {
      spelling.push_back(text_[pos_++]);
      while (digit_at(pos_)) spelling.push_back(text_[pos_++]);
    }
    if (pos_ + 1 < text_.size() && text_[pos_] == '/' && digit_at(pos_ + 1)) {
      // "1/4 turn": a fraction is no number the model can place; as one word it
      // is refused with its own spelling instead of read as two numbers.
      ++pos_;
      while (digit_at(pos_)) ++pos_;
      push(ItemKind::Word, std::string(usable_bytes(begin, pos_)), begin, pos_);
      last_word_end_ = pos_;
      return;
    }
    const std::size_t number_end = pos_;
    std::size_t suffix_end = pos_;
    while (word_char_at(suffix_end)) suffix_end += at(suffix_end).length;
    const std::string suffix = lower(usable_bytes(number_end, suffix_end));
    const std::string_view unit = suffix.empty() ? std::string_view{} : lexicon::unit_suffix(suffix);
    if (!suffix.empty() && unit.empty()) {  // "2nd", "3d": a word, not a number
      push(ItemKind::Word, lower(usable_bytes(begin, suffix_end)), begin, suffix_end);
      pos_ = suffix_end;
      last_word_end_ = pos_;
      return;
    }
    double value = 0.0;
    const auto [end, error] = std::from_chars(spelling.data(), spelling.data() + spelling.size(), value);
    if (error != std::errc{} || end != spelling.data() + spelling.size())
      errors_.add(begin, "number out of range at " + column_text(begin));
    push(ItemKind::Number, spelling, begin, number_end, value);
    if (!unit.empty()) push(ItemKind::Word, std::string(unit), number_end, suffix_end);
    pos_ = suffix_end;
    last_word_end_ = pos_;
  }

  void lex_word() {
    const std::size_t begin = pos_;
    std::string word;
    while (pos_ < text_.size()) {
      if (word_char_at(pos_)) {
        const std::size_t length = at(pos_).length;
        word.append(text_.substr(pos_, length));
        pos_ += length;
        continue;
      }
      // An apostrophe between letters ("don't", "robot's") is part of the word.
      const Decoded d = at(pos_);
      if (d.code_point != invalid_code_point && is_closing_single_quote(d.code_point) && word_char_at(pos_ + d.length)) {
        word.push_back('\'');
        pos_ += d.length;
        continue;
      }
      break;
    }
    push(ItemKind::Word, lower(std::move(word)), begin, pos_);
    last_word_end_ = pos_;
  }

  static std::string lower(std::string s) {
    for (char& c : s)
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return s;
  }

  std::string_view text_;
  ErrorSink& errors_;
  LexedText result_;
  std::size_t pos_ = 0;
  std::size_t last_word_end_ = static_cast<std::size_t>(-1);
};

}  // namespace

void ErrorSink::add(std::size_t offset, std::string message) {
  if (errors_.size() < max_errors) {
    errors_.push_back(TextError{offset, std::move(message)});
  } else if (errors_.size() == max_errors) {
    errors_.push_back(TextError{offset, "too many errors in this line; the rest are not reported"});
  }
}

LexedText lex(std::string_view text, ErrorSink& errors) { return Lexer(text, errors).run(); }

std::string collapse_spaces(std::string_view text, const std::vector<bool>& unusable, std::size_t begin,
                            std::size_t end) {
  std::string out;
  bool pending_space = false;
  for (std::size_t i = begin; i < end; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (unusable[i] || is_ascii_space(c)) {
      pending_space = !out.empty();
      continue;
    }
    if (pending_space) out.push_back(' ');
    pending_space = false;
    out.push_back(static_cast<char>(c));
  }
  return out;
}

}  // namespace nlbtc::text::detail
