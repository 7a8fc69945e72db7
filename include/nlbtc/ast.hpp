// The typed AST of the logical-form (LF) language.
//
//   program   := form+
//   form      := node | ( subtree NAME node )
//   node      := ( seq node+ ) | ( fallback node+ ) | ( repeat N node )
//              | ( retry N node ) | ( run NAME ) | ( action param* )
//              | ( KEYWORD arg* node* )   a control node of kControlNodes
//                                         (include/nlbtc/control_nodes.hpp)
//   param     := ( pname lambda ( $k ( value ) ) )
//   value     := placeholder s<k> | number | number UNIT | "string"
//
// Every node owns its children (unique_ptr) and carries the source range it
// was parsed from, so later stages can point at the exact text.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "nlbtc/control_nodes.hpp"
#include "nlbtc/source.hpp"
#include "nlbtc/value.hpp"

namespace nlbtc::ast {

struct Placeholder {
  int index = 0;  // s<index>
  friend bool operator==(const Placeholder&, const Placeholder&) = default;
};

// Number and String live in value.hpp (the text stage shares them).

struct Value {
  std::variant<Placeholder, Number, String> data;
  SourceRange range;       // the whole value, unit included
  SourceRange unit_range = {};  // the unit of "2 ft" as written in the LF; begin == end when none was
};

// What a parameter said before sema's resolve_motion() rewrote it to a schema
// port: the LF name as written (a direction such as "down", or a port name)
// and the value as given (its unit included, e.g. 2 ft). The read-back and
// emit_lf use it, so both stay what the user said.
struct ParamOrigin {
  std::string name;
  Value value;
};

struct Param {
  std::string name;   // after resolve_motion: the port's LF name
  SourceRange name_range;
  int lambda_index = 0;  // the $k of "lambda ( $k ( value ) )"
  SourceRange lambda_range;
  Value value;        // after resolve_motion: signed and in the port's unit
  SourceRange range;
  std::optional<ParamOrigin> origin = {};  // set by resolve_motion (it skips a param that has one)
};

struct Node;
using NodePtr = std::unique_ptr<Node>;

struct Sequence {
  std::vector<NodePtr> children;
};

struct Fallback {
  std::vector<NodePtr> children;
};

// Decorators: the count is kept signed so that sema, not the parser, reports
// "repeat count must be positive" with its location.
struct Repeat {
  long long count = 0;
  SourceRange count_range;
  NodePtr child;
};

struct Retry {
  long long count = 0;
  SourceRange count_range;
  NodePtr child;
};

struct SubTreeCall {
  std::string name;
  SourceRange name_range;
};

struct Action {
  std::string name;
  SourceRange name_range;
  std::vector<Param> params;
};

// A node of the control-node table (if, while, parallel, timeout, sleep,
// invert, ...): `spec` says which, its arguments and its children. Arguments
// are as written: a count is an integer Number; a duration a Number with an
// optional time unit, or a placeholder until bound. Sema checks the counts of
// both against the spec; the writers convert durations with duration_msec().
struct Control {
  const ControlNodeSpec* spec = nullptr;  // a row of kControlNodes
  std::vector<Value> args;                // spec->arguments(), in order
  std::vector<NodePtr> children;
};

struct Node {
  std::variant<Sequence, Fallback, Repeat, Retry, SubTreeCall, Action, Control> data;
  SourceRange range;
};

// A top-level form: a main tree, or (when subtree_name is set) the definition
// "( subtree NAME body )".
struct Form {
  std::optional<std::string> subtree_name;
  SourceRange name_range;
  NodePtr body;
  SourceRange range;
};

struct Program {
  std::vector<Form> forms;
};

// Deep structural equality that ignores source ranges (round-trip tests).
bool same_structure(const Node& a, const Node& b);
bool same_structure(const Program& a, const Program& b);

}  // namespace nlbtc::ast
