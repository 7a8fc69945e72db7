// Back end: validated AST -> BehaviorTree.CPP XML, and debugging views
// (indented AST, canonical LF, Graphviz dot). Output is deterministic.
#pragma once

#include <string>
#include <vector>

#include "nlbtc/ast.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc {

enum class XmlFormat { V4, V3 };

struct XmlOptions {
  XmlFormat format = XmlFormat::V4;
  bool include_nodes_model = true;  // <TreeNodesModel> of the actions used, for Groot2
};

// Main forms become BehaviorTree "MainTree" (one form) or "Line<N>" trees
// called in order from "MainTree" (several forms); subtree definitions keep
// their names. An unbound placeholder s<k> is written as the blackboard
// entry "{s<k>}" so a host program can supply it.
//
// V4: <root BTCPP_format="4" [main_tree_to_execute="MainTree" when >1 tree]>,
//     compact leaves <Move x="2.5"/>, <SubTree ID="p" _autoremap="true"/>.
// V3: <root BTCPP_format="3" main_tree_to_execute="MainTree">, explicit leaves
//     <Action ID="Move" x="2.5"/>, <SubTree ID="p" __shared_blackboard="true"/>
//     (BT.CPP 4 ignores __shared_blackboard: there a v3 subtree cannot see {s<k>}).
// Leaf attributes follow the schema's port order; a missing parameter whose
// port has a default is written with that default. Numbers keep their
// spelling. 2-space indentation, UTF-8, XML declaration first.
// Control nodes (include/nlbtc/control_nodes.hpp) are written with their
// table row's tag and ports: durations in whole milliseconds, counts as
// given (v3: a -1 Parallel count as the number of children).
std::string emit_xml(const ast::Program& program, const Schema& schema, const XmlOptions& options = {});
// What `format` cannot express, one located error per node: under V3 a control
// node BehaviorTree.CPP 3.8 lacks (Sleep, RunOnce). Every compile path runs it
// before emit_xml; nothing to report for V4.
void check_xml_format(const ast::Program& program, XmlFormat format, DiagnosticList& diagnostics);
// IDs of the BehaviorTrees that main forms become, in form order:
// {"MainTree"} for one main form, else "Line<N>" (N = the form's first line;
// "Line<N>_<C>" with its column when two main forms start on one line).
std::vector<std::string> main_tree_ids(const ast::Program& program);

// emit_ast format (one node per line, two spaces per depth level):
//   Program <source_name>
//     Main @1:1-1:40                 | Subtree patrol @2:1-2:30
//       Sequence @1:1-1:40           | Fallback | Repeat 3 | Retry 4 | Run patrol
//         Action move @1:9-1:38
//           Param x $0 = placeholder s0 @1:16-1:36   (number 2.5 | string "a \"b\"")
std::string emit_ast(const ast::Program& program, const std::string& source_name);
// One line per form, tokens separated by single spaces, the seed's layout:
// "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )"; strings re-escaped (\" \\);
// a unit after its number ("2 ft"). Frame-independent: a parameter that
// resolve_motion rewrote is printed as it was given (Param::origin).
std::string emit_lf(const ast::Program& program);
// Plain-English read-back for an operator, after resolve_motion: one numbered
// line per action (and per routine call), numbered through the main forms,
// then each routine ("routine NAME:") numbered from 1. Axis parameters say what
// the robot does under the schema's frame, the amount in the unit it was given
// in and the port value with its sign: "1. move forward 3 m (x = +3)",
// "2. turn left 90° (yaw = +90)", "3. dive 2 m (z = -2)"; other actions
// `find "red buoy"` when all their values are strings, else their schema
// description with the port values. Structure is spelled out with two spaces
// of indentation per level: "try in order, first that succeeds wins:",
// "3 times:", "up to 4 attempts:", "in order:" (a sequence inside a fallback).
std::string emit_text(const ast::Program& program, const Schema& schema);
// Graphviz digraph: one doubleoctagon root per BehaviorTree (main forms and
// subtrees, not the generated MainTree of several forms), controls as boxes,
// decorators as hexagons, leaves as ellipses labelled "NodeID\nport=value",
// SubTree calls as components with a dashed edge to the called tree's root.
// Node ids n0, n1, ... in pre-order.
std::string emit_dot(const ast::Program& program, const Schema& schema);

}  // namespace nlbtc
