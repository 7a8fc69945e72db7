// The values an LF parameter can hold once it is bound: a number (with the
// unit it was given in, if any) or a string. Shared by the text stage (which
// takes them out of an utterance), the AST and sema (which binds them), so
// that none of these needs another's header.
#pragma once

#include <string>
#include <variant>

namespace nlbtc {

namespace ast {

struct Number {
  double value = 0.0;
  std::string spelling;   // as written ("2.50", "-3"), so output keeps the user's digits
  // The unit as given, in its canonical LF spelling ("m", "ft", "deg"; the table
  // is nlbtc::units() in schema.hpp; sema rejects any other spelling); empty =
  // no unit given, i.e. the port's own unit.
  std::string unit = {};
  friend bool operator==(const Number&, const Number&) = default;
};

struct String {
  std::string text;  // unescaped
  friend bool operator==(const String&, const String&) = default;
};

}  // namespace ast

// One value taken from an utterance: placeholder s<k> binds to values[k].
using BoundValue = std::variant<ast::Number, ast::String>;

}  // namespace nlbtc
