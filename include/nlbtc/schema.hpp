// The action schema: which actions exist, their ports and types. It is data
// (a BehaviorTree.CPP <TreeNodesModel>, data/schema/robot.xml), never code.
#pragma once

#include <optional>
#include <string>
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

const char* to_string(PortType type);

}  // namespace nlbtc
