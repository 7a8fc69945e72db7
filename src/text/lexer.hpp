// First pass of the text stage: bytes -> words, numbers, quoted strings and
// clause punctuation, each with the bytes it came from.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/text.hpp"

namespace nlbtc::text::detail {

enum class ItemKind { Word, Number, Quoted, Punct };

struct Item {
  ItemKind kind = ItemKind::Word;
  // Word: lower-cased ASCII (other bytes as written). Number: canonical
  // spelling ("-3", "0.5"). Quoted: the text between the quotes. Punct: one
  // of , ; . ! ? :
  std::string text;
  double number = 0.0;
  ByteRange source;
  // Set on Number items by the canonical pass (canonical.cpp): the unit written
  // after the number (canonical spelling "m", "ft", "deg" ...; has_unit with an
  // empty unit is "units"), the direction word's LF parameter ("forward",
  // "turn_left" ...) and whether the clause also named an axis ("in the x direction").
  bool has_unit = false;
  std::string unit;
  std::string direction;
  bool axis_named = false;
};

// Collects errors into a bounded list: a megabyte of garbage gives a readable
// report, not a million lines.
class ErrorSink {
 public:
  explicit ErrorSink(std::vector<TextError>& errors) : errors_(errors) {}
  void add(std::size_t offset, std::string message);

 private:
  static constexpr std::size_t max_errors = 20;
  std::vector<TextError>& errors_;
};

struct LexedText {
  std::vector<Item> items;
  // Bytes that are not text (invalid UTF-8, control characters): they read as
  // spaces and never end up inside a value.
  std::vector<bool> unusable;
};

LexedText lex(std::string_view text, ErrorSink& errors);

// The original bytes of [begin, end) with every run of spaces (and unusable
// bytes) collapsed to one space, trimmed.
std::string collapse_spaces(std::string_view text, const std::vector<bool>& unusable, std::size_t begin,
                            std::size_t end);

}  // namespace nlbtc::text::detail
