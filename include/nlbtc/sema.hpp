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
// - Motion: a direction parameter (forward, down, turn_left, ... see schema.hpp)
//   is valid where the action has a port on its axis and is checked like that
//   port; two parameters on one axis ("forward" and "x") are an error. A
//   number's unit must be in the unit table (did-you-mean otherwise) and of
//   the port's dimension ("turn_left 3 m" is an error at the unit).
void validate(const ast::Program& program, const Schema& schema, DiagnosticList& diagnostics);

// Replaces each placeholder s<k> by values[k]. A placeholder with no value is
// an error at its location. Run validate() afterwards to type-check the result.
void bind_placeholders(ast::Program& program, std::span<const BoundValue> values,
                       DiagnosticList& diagnostics);

// Motion (run after bind_placeholders and a clean validate): makes every
// parameter name a schema port and every number one in the port's unit.
// - A direction parameter ("down", "turn_left", ...) becomes the action's port
//   on its axis, the number signed by the schema's frame (down 2 -> z = -2
//   under FLU, z = 2 under FRD). A sign flip edits the spelling ("3" -> "-3",
//   "-2" -> "2", "0" stays "0").
// - A number with a unit is converted to the port's unit and written with at
//   most 6 significant digits, shortest fixed form (2 ft -> 0.6096 m); no
//   unit, the port's unit or a port without nlbtc_unit: kept as spelled.
// - Each parameter keeps what it said in Param::origin (the read-back and
//   emit_lf use it); a parameter that has an origin is left alone, so running
//   it twice changes nothing.
// Errors: a converted value that is not an integer for an int port; a
// negative direction on a placeholder with no value (its sign cannot be applied).
void resolve_motion(ast::Program& program, const Schema& schema, DiagnosticList& diagnostics);

// validate(), then resolve_motion(): what every compile path runs once the
// placeholders are bound. Resolution runs even when validation found errors
// (it skips what it cannot resolve), so --keep-going keeps resolved forms.
void validate_and_resolve(ast::Program& program, const Schema& schema, DiagnosticList& diagnostics);

}  // namespace nlbtc
