// The action schema: which actions exist, their ports and types. It is data
// (a BehaviorTree.CPP <TreeNodesModel>, data/schema/robot.xml), never code.
//
// File format: <root><TreeNodesModel><Action ID=".." nlbtc_lf=".." nlbtc_min_params="N">
//   <input_port name=".." type="double|int|std::string|string" default=".."
//               nlbtc_lf=".." nlbtc_required="true|false">description</input_port>
// nlbtc_lf defaults to the ID in lower case (action) or the port name (port);
// nlbtc_min_params to 0, nlbtc_required to false. Optional nlbtc_description on <Action>.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/source.hpp"

namespace nlbtc {

enum class PortType { Double, Int, String };

struct PortSpec {
  std::string name;       // BT.CPP port name (the XML attribute)
  std::string lf_name;    // parameter name in the LF (usually the same)
  PortType type = PortType::String;
  bool required = false;
  std::optional<std::string> default_value;
  std::string description;
};

struct ActionSpec {
  std::string node_id;    // BT.CPP node ID, e.g. "Move"
  std::string lf_name;    // LF action name, e.g. "move"
  std::vector<PortSpec> ports;
  int min_params = 0;     // e.g. move needs at least one of its axes
  std::string description;

  const PortSpec* find_port_by_lf_name(const std::string& lf) const;
};

class Schema {
 public:
  const std::vector<ActionSpec>& actions() const { return actions_; }
  const ActionSpec* find_by_lf_name(const std::string& lf) const;
  void add(ActionSpec spec) { actions_.push_back(std::move(spec)); }

 private:
  std::vector<ActionSpec> actions_;
};

// Loads a TreeNodesModel file. Errors (unreadable file, malformed XML, unknown
// port type, duplicate IDs) are appended to `diagnostics` against `source`.
std::optional<Schema> load_schema(const SourceFile& source, DiagnosticList& diagnostics);

// Closest name by edit distance, for "did you mean" hints; empty when nothing is close.
std::string closest_name(const std::string& wrong, const std::vector<std::string>& candidates);

// The type spelling BT.CPP writes in a TreeNodesModel: "double", "int", "std::string".
const char* to_string(PortType type);

// Node IDs BehaviorTree.CPP 4 registers itself (Sequence, Fallback, Repeat, ...)
// plus "MainTree": a tree or action must not take one of these names.
std::span<const std::string_view> builtin_node_ids();
bool is_builtin_node_id(std::string_view name);

// BT.CPP's rule for port names: starts with a letter, not "ID" or "name".
bool is_allowed_port_name(std::string_view name);

}  // namespace nlbtc
