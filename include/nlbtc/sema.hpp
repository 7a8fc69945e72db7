// Validation of a parsed program against the action schema, and binding of
// placeholders (s0, s1, ...) to the values pulled out of an utterance.
#pragma once

#include <span>
#include <string>
#include <variant>

#include "nlbtc/ast.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc {

// Reports every schema and structure error of `program`: unknown action or
// parameter (with did-you-mean), wrong value type, duplicate or missing
// parameter, empty seq/fallback, undefined or recursive subtree, non-positive
// repeat/retry count, duplicate subtree name, subtree named like a node ID.
void validate(const ast::Program& program, const Schema& schema, DiagnosticList& diagnostics);

// One value taken from an utterance: s<k> binds to values[k].
using BoundValue = std::variant<ast::Number, ast::String>;

// Replaces each placeholder s<k> by values[k]. A placeholder with no value is
// an error at its location. Run validate() afterwards to type-check the result.
void bind_placeholders(ast::Program& program, std::span<const BoundValue> values,
                       DiagnosticList& diagnostics);

}  // namespace nlbtc
