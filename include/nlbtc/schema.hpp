// The action schema: which actions exist, their ports and types. It is data
// (a BehaviorTree.CPP <TreeNodesModel>, data/schema/robot.xml), never code.
//
// File format: <root><TreeNodesModel><Action ID=".." nlbtc_lf=".." nlbtc_min_params="N">
// (or <Condition ...>, same attributes: a node that checks rather than acts)
//   <input_port name=".." type="double|int|std::string|string" default=".."
//               nlbtc_lf=".." nlbtc_required="true|false">description</input_port>
// nlbtc_lf defaults to the ID in lower case (action) or the port name (port);
// nlbtc_min_params to 0, nlbtc_required to false. Optional nlbtc_description on <Action>.
//
// Motion (issue 10): <TreeNodesModel nlbtc_frame="FLU|FRD"> names the body frame
// (FLU when absent); a number port may carry nlbtc_unit="m|cm|...|deg|rad" (its
// unit) and nlbtc_axis="x|y|z|roll|pitch|yaw" (the body axis it moves along).
// An action with axis ports also takes the direction parameters (forward, down,
// turn_left, ...) whose axis it has; the frame decides their sign.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/source.hpp"

namespace nlbtc {

enum class PortType { Double, Int, String };

// ---- Units ------------------------------------------------------------------
enum class Dimension { Length, Angle };

struct Unit {
  std::string_view name;   // canonical LF spelling: m cm mm km ft in yd deg rad
  Dimension dimension;
  double factor;           // one of this unit in the dimension's base unit (m, deg)
  std::string_view words;  // for messages: "metres", "feet", "degrees", ...
};

// Every unit the LF knows, in the order above.
std::span<const Unit> units();
// The unit with this canonical spelling, nullptr if none.
const Unit* find_unit(std::string_view name);
// The canonical spellings, for did-you-mean hints.
std::vector<std::string> unit_names();
// "length" / "angle".
const char* to_string(Dimension dimension);
// `value` in `from` expressed in `to` (same dimension).
double convert(double value, const Unit& from, const Unit& to);

// ---- Body frame and axes ----------------------------------------------------
// FLU (ROS REP-103): +x forward, +y left, +z up, +yaw turn left, +pitch nose down,
// +roll right side down. FRD (marine): +x forward, +y right, +z down, +yaw turn
// right, +pitch nose up, +roll right side down.
enum class Frame { FLU, FRD };
enum class Axis { X, Y, Z, Roll, Pitch, Yaw };

const char* to_string(Frame frame);
const char* to_string(Axis axis);   // "x" "y" "z" "roll" "pitch" "yaw"
std::optional<Axis> parse_axis(std::string_view name);

// A frame-independent LF direction parameter: an axis and a sense.
struct Direction {
  std::string_view lf_name;  // "forward", "turn_left", ...
  Axis axis;
  int flu_sign;  // +1 / -1
  int frd_sign;
  int sign(Frame frame) const { return frame == Frame::FLU ? flu_sign : frd_sign; }
};

// forward back left right up down turn_left turn_right pitch_up pitch_down
// roll_right roll_left, in that order.
std::span<const Direction> directions();
const Direction* find_direction(std::string_view lf_name);

struct PortSpec {
  std::string name;       // BT.CPP port name (the XML attribute)
  std::string lf_name;    // parameter name in the LF (usually the same)
  PortType type = PortType::String;
  bool required = false;
  std::optional<std::string> default_value;
  std::string description;
  const Unit* unit = nullptr;        // nlbtc_unit; nullptr = numbers are written as given
  std::optional<Axis> axis;          // nlbtc_axis
};

// A direction parameter resolved against an action and the schema's frame.
struct ResolvedDirection {
  const Direction* direction = nullptr;
  const PortSpec* port = nullptr;  // the action's port on the direction's axis
  int sign = 1;                    // the frame's sign for this direction
};

struct ActionSpec {
  std::string node_id;    // BT.CPP node ID, e.g. "Move"
  std::string lf_name;    // LF action name, e.g. "move"
  std::vector<PortSpec> ports;
  int min_params = 0;     // e.g. move needs at least one of its axes
  std::string description;
  bool is_condition = false;  // declared <Condition>: written <Condition ID=..> (v3) and in the TreeNodesModel

  const PortSpec* find_port_by_lf_name(const std::string& lf) const;
  // The port declared with nlbtc_axis = `axis`, nullptr if none.
  const PortSpec* find_port_on_axis(Axis axis) const;
  // The direction parameter `lf` if this action accepts it (it has a port on
  // the direction's axis), else nullptr.
  const Direction* find_direction_param(std::string_view lf) const;
  // Every LF parameter name this action accepts: its ports' LF names in port
  // order, then the direction names it accepts in directions() order.
  std::vector<std::string> lf_param_names() const;
  // A port's LF name or an accepted direction name.
  bool accepts_param(std::string_view lf) const;
  // The axis an LF parameter acts on: a direction's axis, or its port's
  // nlbtc_axis; nullopt for a parameter without an axis or not accepted.
  std::optional<Axis> param_axis(std::string_view lf) const;
};

class Schema {
 public:
  const std::vector<ActionSpec>& actions() const { return actions_; }
  const ActionSpec* find_by_lf_name(const std::string& lf) const;
  void add(ActionSpec spec) { actions_.push_back(std::move(spec)); }

  Frame frame() const { return frame_; }
  void set_frame(Frame frame) { frame_ = frame; }

  // `direction_lf` (e.g. "down") of `action` under this schema's frame: the
  // port on its axis and the sign to apply; nullopt if it is not a direction
  // the action accepts.
  std::optional<ResolvedDirection> resolve_direction(const ActionSpec& action, std::string_view direction_lf) const;

 private:
  std::vector<ActionSpec> actions_;
  Frame frame_ = Frame::FLU;
};

// Loads a TreeNodesModel file. Errors (unreadable file, malformed XML, unknown
// port type, duplicate IDs) are appended to `diagnostics` against `source`.
std::optional<Schema> load_schema(const SourceFile& source, DiagnosticList& diagnostics);

// Levenshtein distance with adjacent transpositions (optimal string alignment):
// "mvoe" and "gaol" are one edit from "move" and "goal".
std::size_t edit_distance(std::string_view a, std::string_view b);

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
