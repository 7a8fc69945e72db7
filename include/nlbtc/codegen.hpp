// Back end: validated AST -> BehaviorTree.CPP XML, and debugging views
// (indented AST, canonical LF, Graphviz dot). Output is deterministic.
#pragma once

#include <string>

#include "nlbtc/ast.hpp"
#include "nlbtc/schema.hpp"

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
std::string emit_xml(const ast::Program& program, const Schema& schema, const XmlOptions& options = {});
std::string emit_ast(const ast::Program& program, const std::string& source_name);
std::string emit_lf(const ast::Program& program);
std::string emit_dot(const ast::Program& program, const Schema& schema);

}  // namespace nlbtc
