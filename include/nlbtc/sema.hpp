// Validation of a parsed program against the action schema, and binding of
// placeholders (s0, s1, ...) to the values pulled out of an utterance.
#pragma once

#include <span>
#include <string>
#include <variant>

#include "nlbtc/ast.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"
#include "nlbtc/value.hpp"

namespace nlbtc {

// Reports every schema and structure error of `program`: unknown action or
// parameter (with did-you-mean), wrong value type, duplicate or missing
// parameter, empty seq/fallback, undefined or recursive subtree, non-positive
// repeat/retry count, duplicate subtree name, subtree named like a node ID.
//
// Decisions (documented here because they shape every diagnostic):
// - A placeholder s<k> passes any type check: its value is bound later.
// - A number is accepted for a string port (written as spelled); a string is
//   never accepted for a number port; an int port needs an integer spelling.
// - A string value containing '{' or '}' is an error: BT.CPP would read it as a
//   blackboard reference. Control characters (other than tab) and invalid
//   UTF-8 are errors too (the XML is declared UTF-8).
// - "$k ( s<j> )" with k != j is a warning: binding follows s<j>, the $k is noise.
// - A subtree never run from a main form is a warning.
// - Reserved tree names: BT.CPP built-ins, "MainTree", schema node IDs, and
//   "Line<digits>..." (the names given to several main forms).
// - A program without a main form is an error.
void validate(const ast::Program& program, const Schema& schema, DiagnosticList& diagnostics);

// Replaces each placeholder s<k> by values[k]. A placeholder with no value is
// an error at its location. Run validate() afterwards to type-check the result.
void bind_placeholders(ast::Program& program, std::span<const BoundValue> values,
                       DiagnosticList& diagnostics);

}  // namespace nlbtc
