#include "nlbtc/schema.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <iterator>
#include <cctype>
#include <charconv>
#include <map>
#include <set>

#include "nlbtc/lf_tokens.hpp"

namespace nlbtc {

const PortSpec* ActionSpec::find_port_by_lf_name(const std::string& lf) const {
  for (const PortSpec& port : ports) {
    if (port.lf_name == lf) return &port;
  }
  return nullptr;
}

const PortSpec* ActionSpec::find_port_on_axis(Axis axis) const {
  for (const PortSpec& port : ports) {
    if (port.axis == axis) return &port;
  }
  return nullptr;
}

const Direction* ActionSpec::find_direction_param(std::string_view lf) const {
  const Direction* direction = find_direction(lf);
  return direction != nullptr && find_port_on_axis(direction->axis) != nullptr ? direction : nullptr;
}

std::vector<std::string> ActionSpec::lf_param_names() const {
  std::vector<std::string> names;
  for (const PortSpec& port : ports) names.push_back(port.lf_name);
  for (const Direction& direction : directions()) {
    if (find_port_on_axis(direction.axis) != nullptr) names.emplace_back(direction.lf_name);
  }
  return names;
}

bool ActionSpec::accepts_param(std::string_view lf) const {
  return find_port_by_lf_name(std::string(lf)) != nullptr || find_direction_param(lf) != nullptr;
}

std::optional<Axis> ActionSpec::param_axis(std::string_view lf) const {
  if (const PortSpec* port = find_port_by_lf_name(std::string(lf))) return port->axis;
  if (const Direction* direction = find_direction_param(lf)) return direction->axis;
  return std::nullopt;
}

std::optional<ResolvedDirection> Schema::resolve_direction(const ActionSpec& action,
                                                           std::string_view direction_lf) const {
  const Direction* direction = action.find_direction_param(direction_lf);
  if (direction == nullptr) return std::nullopt;
  return ResolvedDirection{direction, action.find_port_on_axis(direction->axis), direction->sign(frame_)};
}

namespace {

constexpr Unit kUnits[] = {
    {"m", Dimension::Length, 1.0, "metres"},
    {"cm", Dimension::Length, 0.01, "centimetres"},
    {"mm", Dimension::Length, 0.001, "millimetres"},
    {"km", Dimension::Length, 1000.0, "kilometres"},
    {"ft", Dimension::Length, 0.3048, "feet"},
    {"in", Dimension::Length, 0.0254, "inches"},
    {"yd", Dimension::Length, 0.9144, "yards"},
    {"deg", Dimension::Angle, 1.0, "degrees"},
    {"rad", Dimension::Angle, 57.295779513082320876798, "radians"},  // 180 / pi
};

// Signs from REP-103 (FLU) and the marine body frame (FRD); see schema.hpp.
constexpr Direction kDirections[] = {
    {"forward", Axis::X, +1, +1},       {"back", Axis::X, -1, -1},
    {"left", Axis::Y, +1, -1},          {"right", Axis::Y, -1, +1},
    {"up", Axis::Z, +1, -1},            {"down", Axis::Z, -1, +1},
    {"turn_left", Axis::Yaw, +1, -1},   {"turn_right", Axis::Yaw, -1, +1},
    {"pitch_up", Axis::Pitch, -1, +1},  {"pitch_down", Axis::Pitch, +1, -1},
    {"roll_right", Axis::Roll, +1, +1}, {"roll_left", Axis::Roll, -1, -1},
};

constexpr std::string_view kAxisNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};

}  // namespace

std::span<const Unit> units() { return kUnits; }

const Unit* find_unit(std::string_view name) {
  for (const Unit& unit : kUnits) {
    if (unit.name == name) return &unit;
  }
  return nullptr;
}

std::vector<std::string> unit_names() {
  std::vector<std::string> names;
  for (const Unit& unit : kUnits) names.emplace_back(unit.name);
  return names;
}

const char* to_string(Dimension dimension) { return dimension == Dimension::Length ? "length" : "angle"; }

double convert(double value, const Unit& from, const Unit& to) {
  if (&from == &to || from.factor == to.factor) return value;
  return value * from.factor / to.factor;
}

const char* to_string(Frame frame) { return frame == Frame::FLU ? "FLU" : "FRD"; }

const char* to_string(Axis axis) { return kAxisNames[static_cast<int>(axis)].data(); }

std::optional<Axis> parse_axis(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kAxisNames); ++i) {
    if (kAxisNames[i] == name) return static_cast<Axis>(i);
  }
  return std::nullopt;
}

std::span<const Direction> directions() { return kDirections; }

const Direction* find_direction(std::string_view lf_name) {
  for (const Direction& direction : kDirections) {
    if (direction.lf_name == lf_name) return &direction;
  }
  return nullptr;
}

const ActionSpec* Schema::find_by_lf_name(const std::string& lf) const {
  for (const ActionSpec& action : actions_) {
    if (action.lf_name == lf) return &action;
  }
  return nullptr;
}

const char* to_string(PortType type) {
  switch (type) {
    case PortType::Double: return "double";
    case PortType::Int: return "int";
    case PortType::String: return "std::string";
  }
  return "std::string";
}

namespace {

constexpr std::string_view kBuiltinNodeIds[] = {
    "AlwaysFailure", "AlwaysSuccess", "Delay", "EntryUpdatedAction", "Fallback", "ForceFailure",
    "ForceSuccess", "IfThenElse", "Inverter", "KeepRunningUntilFailure", "LoopBool", "LoopDouble",
    "LoopInt", "LoopString", "MainTree", "Parallel", "ParallelAll", "Precondition", "ReactiveFallback",
    "ReactiveSequence", "Repeat", "RetryUntilSuccessful", "RunOnce", "Script", "ScriptCondition",
    "Sequence", "SequenceWithMemory", "SetBlackboard", "SkipUnlessUpdated", "Sleep", "SubTree",
    "Switch2", "Switch3", "Switch4", "Switch5", "Switch6", "Timeout", "TryCatch", "UnsetBlackboard",
    "WaitValueUpdate", "WasEntryUpdated", "WhileDoElse", "EntryUpdatedDecorator", "SubTreePlus"};

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

namespace {

std::string lower_ascii(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::optional<PortType> parse_port_type(std::string_view spelling) {
  if (spelling == "double") return PortType::Double;
  if (spelling == "int") return PortType::Int;
  if (spelling == "std::string" || spelling == "string") return PortType::String;
  return std::nullopt;
}

bool is_integer_text(std::string_view text) {
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) text.remove_prefix(1);
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_number_text(std::string_view text) {
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

// tinyxml2 only knows lines; the column is found by looking for the tag (and
// the attribute) on that line, so the caret lands on the right text.
class Locator {
 public:
  explicit Locator(const SourceFile& source) : source_(source) {}

  SourceRange element(const tinyxml2::XMLElement& e) const {
    const int line = std::max(e.GetLineNum(), 1);
    const std::string needle = std::string("<") + e.Name();
    const std::string_view text = source_.line(line);
    const std::size_t pos = text.find(needle);
    if (pos == std::string_view::npos) return whole_line(line);
    return span(line, pos + 1, needle.size() - 1);
  }

  SourceRange attribute(const tinyxml2::XMLElement& e, std::string_view name) const {
    const SourceRange tag = element(e);
    const std::string_view text = source_.line(tag.begin.line);
    const std::string needle = std::string(name) + "=";
    const std::size_t pos = text.find(needle, static_cast<std::size_t>(tag.begin.column - 1));
    if (pos == std::string_view::npos) return tag;
    return span(tag.begin.line, pos, name.size());
  }

  SourceRange whole_line(int line) const {
    return {{line, 1}, {line, static_cast<int>(source_.line(line).size()) + 1}};
  }

 private:
  static SourceRange span(int line, std::size_t zero_based_start, std::size_t length) {
    const int begin = static_cast<int>(zero_based_start) + 1;
    return {{line, begin}, {line, begin + static_cast<int>(length)}};
  }
  const SourceFile& source_;
};

struct Loader {
  const SourceFile& source;
  DiagnosticList& diagnostics;
  Locator locate{source};
  bool ok = true;

  void error(SourceRange range, std::string message) {
    diagnostics.error(range, std::move(message));
    ok = false;
  }

  std::optional<PortSpec> load_port(const tinyxml2::XMLElement& e, const std::string& node_id) {
    PortSpec port;
    const char* name = e.Attribute("name");
    if (name == nullptr || *name == '\0') {
      error(locate.element(e), "port of \"" + node_id + "\" has no name attribute");
      return std::nullopt;
    }
    port.name = name;
    if (!is_allowed_port_name(port.name)) {
      error(locate.attribute(e, "name"), "\"" + port.name + "\" is not a valid BehaviorTree.CPP port name");
    }
    const char* lf = e.Attribute("nlbtc_lf");
    port.lf_name = lf != nullptr ? lf : port.name;
    const char* type = e.Attribute("type");
    if (type == nullptr) {
      error(locate.element(e), "port \"" + node_id + "." + port.name +
                                   "\" has no type; expected double, int or std::string");
    } else if (const auto parsed = parse_port_type(type)) {
      port.type = *parsed;
    } else {
      error(locate.attribute(e, "type"), "unknown port type \"" + std::string(type) +
                                             "\" for \"" + node_id + "." + port.name +
                                             "\"; expected double, int or std::string");
    }
    if (const char* required = e.Attribute("nlbtc_required")) {
      const std::string_view text = required;
      if (text == "true") {
        port.required = true;
      } else if (text != "false") {
        error(locate.attribute(e, "nlbtc_required"),
              "nlbtc_required must be \"true\" or \"false\", got \"" + std::string(text) + "\"");
      }
    }
    if (const char* fallback = e.Attribute("default")) {
      port.default_value = fallback;
      const bool fits = port.type == PortType::String ||
                        (port.type == PortType::Int ? is_integer_text(fallback) : is_number_text(fallback));
      if (!fits) {
        error(locate.attribute(e, "default"), "default \"" + std::string(fallback) + "\" of \"" + node_id +
                                                  "." + port.name + "\" is not a valid " + to_string(port.type));
      }
      if (port.required) {
        error(locate.attribute(e, "default"),
              "port \"" + node_id + "." + port.name + "\" is required and has a default; choose one");
      }
    }
    if (const char* unit = e.Attribute("nlbtc_unit")) load_unit(e, node_id, unit, port);
    if (const char* axis = e.Attribute("nlbtc_axis")) load_axis(e, node_id, axis, port);
    if (const char* text = e.GetText()) port.description = text;
    return port;
  }

  void load_unit(const tinyxml2::XMLElement& e, const std::string& node_id, std::string_view spelling,
                 PortSpec& port) {
    const std::string where = "\"" + node_id + "." + port.name + "\"";
    if (port.type == PortType::String) {
      error(locate.attribute(e, "nlbtc_unit"), "nlbtc_unit on " + where + ": only a double or int port has a unit");
      return;
    }
    port.unit = find_unit(spelling);
    if (port.unit != nullptr) return;
    std::string message = "unknown unit \"" + std::string(spelling) + "\" for " + where;
    const std::string hint = closest_name(std::string(spelling), unit_names());
    message += hint.empty() ? "; expected one of m cm mm km ft in yd deg rad" : "; did you mean \"" + hint + "\"?";
    error(locate.attribute(e, "nlbtc_unit"), message);
  }

  void load_axis(const tinyxml2::XMLElement& e, const std::string& node_id, std::string_view spelling,
                 PortSpec& port) {
    const std::string where = "\"" + node_id + "." + port.name + "\"";
    if (port.type == PortType::String) {
      error(locate.attribute(e, "nlbtc_axis"), "nlbtc_axis on " + where + ": only a double or int port has an axis");
      return;
    }
    port.axis = parse_axis(spelling);
    if (!port.axis) {
      error(locate.attribute(e, "nlbtc_axis"), "unknown axis \"" + std::string(spelling) + "\" for " + where +
                                                   "; expected x, y, z, roll, pitch or yaw");
      return;
    }
    const bool angular = *port.axis == Axis::Roll || *port.axis == Axis::Pitch || *port.axis == Axis::Yaw;
    const Dimension wanted = angular ? Dimension::Angle : Dimension::Length;
    if (port.unit != nullptr && port.unit->dimension != wanted) {
      error(locate.attribute(e, "nlbtc_unit"), "port " + where + " is on axis " + std::string(spelling) + " but its unit \"" +
                                                   std::string(port.unit->name) + "\" is " +
                                                   to_string(port.unit->dimension) + "; axis " +
                                                   std::string(spelling) + " needs a" +
                                                   (angular ? "n angle" : " length") + " unit");
    }
  }

  std::optional<ActionSpec> load_action(const tinyxml2::XMLElement& e) {
    ActionSpec action;
    const char* id = e.Attribute("ID");
    if (id == nullptr || *id == '\0') {
      error(locate.element(e), "<" + std::string(e.Name()) + "> has no ID attribute");
      return std::nullopt;
    }
    action.node_id = id;
    if (action.node_id.find_first_of(" \t\n") != std::string::npos) {
      error(locate.attribute(e, "ID"), "node ID \"" + action.node_id + "\" contains whitespace");
    }
    if (is_builtin_node_id(action.node_id)) {
      error(locate.attribute(e, "ID"), "node ID \"" + action.node_id + "\" is a BehaviorTree.CPP built-in");
    }
    const char* lf = e.Attribute("nlbtc_lf");
    action.lf_name = lf != nullptr ? std::string(lf) : lower_ascii(action.node_id);
    if (const char* description = e.Attribute("nlbtc_description")) action.description = description;

    std::set<std::string> port_names;
    std::set<std::string> port_lf_names;
    std::vector<const tinyxml2::XMLElement*> port_elements;  // parallel to action.ports
    for (const tinyxml2::XMLElement* child = e.FirstChildElement(); child != nullptr;
         child = child->NextSiblingElement()) {
      const std::string_view kind = child->Name();
      if (kind != "input_port") {
        const std::string tag(kind);
        error(locate.element(*child), "<" + tag + "> in \"" + action.node_id +
                                          "\": LF parameters can only be input ports (<input_port>)");
        continue;
      }
      auto port = load_port(*child, action.node_id);
      if (!port) continue;
      if (!port_names.insert(port->name).second) {
        error(locate.attribute(*child, "name"), "duplicate port \"" + port->name + "\" in \"" + action.node_id + "\"");
        continue;
      }
      if (!port_lf_names.insert(port->lf_name).second) {
        error(locate.element(*child), "duplicate LF parameter name \"" + port->lf_name + "\" in \"" +
                                          action.node_id + "\"");
        continue;
      }
      if (port->axis) {
        if (const PortSpec* other = action.find_port_on_axis(*port->axis)) {
          error(locate.attribute(*child, "nlbtc_axis"), "ports \"" + other->name + "\" and \"" + port->name +
                                                            "\" of \"" + action.node_id + "\" are both on axis " +
                                                            to_string(*port->axis));
          continue;
        }
      }
      port_elements.push_back(child);
      action.ports.push_back(std::move(*port));
    }
    // A port LF name that is also a direction the action accepts ("left" when
    // it has a y port) would make the LF ambiguous.
    for (std::size_t i = 0; i < action.ports.size(); ++i) {
      if (action.find_direction_param(action.ports[i].lf_name) != nullptr) {
        error(locate.element(*port_elements[i]), "LF parameter name \"" + action.ports[i].lf_name + "\" of \"" +
                                                     action.node_id + "." + action.ports[i].name +
                                                     "\" is also a direction of \"" + action.node_id + "\"");
      }
    }

    if (const char* min_params = e.Attribute("nlbtc_min_params")) {
      const std::string_view text = min_params;
      int value = -1;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (ec != std::errc() || end != text.data() + text.size() || value < 0) {
        error(locate.attribute(e, "nlbtc_min_params"),
              "nlbtc_min_params must be a non-negative integer, got \"" + std::string(text) + "\"");
      } else if (static_cast<std::size_t>(value) > action.ports.size()) {
        error(locate.attribute(e, "nlbtc_min_params"),
              "nlbtc_min_params is " + std::string(text) + " but \"" + action.node_id + "\" has only " +
                  std::to_string(action.ports.size()) + " ports");
      } else {
        action.min_params = value;
      }
    }
    return action;
  }

  std::optional<Schema> load() {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(source.text().data(), source.text().size()) != tinyxml2::XML_SUCCESS) {
      const int line = std::max(doc.ErrorLineNum(), 1);
      error(locate.whole_line(line), std::string("malformed schema XML (") + doc.ErrorName() + ")");
      return std::nullopt;
    }
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (root == nullptr || std::string_view(root->Name()) != "root") {
      error(root != nullptr ? locate.element(*root) : locate.whole_line(1), "schema must start with <root>");
      return std::nullopt;
    }
    const tinyxml2::XMLElement* model = root->FirstChildElement("TreeNodesModel");
    if (model == nullptr) {
      error(locate.element(*root), "schema has no <TreeNodesModel>");
      return std::nullopt;
    }
    if (const auto* second = model->NextSiblingElement("TreeNodesModel")) {
      error(locate.element(*second), "only one <TreeNodesModel> is allowed");
    }

    Schema schema;
    if (const char* frame = model->Attribute("nlbtc_frame")) {
      const std::string_view text = frame;
      if (text == "FLU") {
        schema.set_frame(Frame::FLU);
      } else if (text == "FRD") {
        schema.set_frame(Frame::FRD);
      } else {
        error(locate.attribute(*model, "nlbtc_frame"),
              "nlbtc_frame must be \"FLU\" (x forward, y left, z up) or \"FRD\" (x forward, y right, z down), got \"" +
                  std::string(text) + "\"");
      }
    }
    std::map<std::string, int> id_lines;
    std::map<std::string, int> lf_lines;
    for (const tinyxml2::XMLElement* e = model->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
      const std::string_view kind = e->Name();
      // A <Condition> is an action that answers success or failure (issue 11):
      // used the same way in the LF, written as a condition in the XML.
      if (kind != "Action" && kind != "Condition") {
        const std::string tag(kind);
        error(locate.element(*e), "<" + tag +
                                      "> is not supported: LF actions are declared as <Action> or <Condition>");
        continue;
      }
      auto action = load_action(*e);
      if (!action) continue;
      action->is_condition = kind == "Condition";
      if (lf::keyword(action->lf_name)) {
        error(locate.element(*e), "LF action name \"" + action->lf_name +
                                      "\" is an LF keyword; give the action another nlbtc_lf");
        continue;
      }
      if (const auto [it, fresh] = id_lines.emplace(action->node_id, e->GetLineNum()); !fresh) {
        error(locate.attribute(*e, "ID"), "duplicate node ID \"" + action->node_id + "\" (first declared on line " +
                                              std::to_string(it->second) + ")");
        continue;
      }
      if (const auto [it, fresh] = lf_lines.emplace(action->lf_name, e->GetLineNum()); !fresh) {
        error(locate.attribute(*e, "nlbtc_lf"), "duplicate LF action name \"" + action->lf_name +
                                                    "\" (first declared on line " + std::to_string(it->second) + ")");
        continue;
      }
      schema.add(std::move(*action));
    }
    if (!ok) return std::nullopt;
    return schema;
  }
};

}  // namespace

std::span<const std::string_view> builtin_node_ids() { return kBuiltinNodeIds; }

bool is_builtin_node_id(std::string_view name) {
  return std::find(std::begin(kBuiltinNodeIds), std::end(kBuiltinNodeIds), name) != std::end(kBuiltinNodeIds);
}

bool is_allowed_port_name(std::string_view name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name.front()))) return false;
  return name != "ID" && name != "name";
}

std::optional<Schema> load_schema(const SourceFile& source, DiagnosticList& diagnostics) {
  Loader loader{source, diagnostics};
  return loader.load();
}

std::string closest_name(const std::string& wrong, const std::vector<std::string>& candidates) {
  // Short names get one edit at most: otherwise "w" would "mean" x, y and z.
  const std::size_t limit = wrong.size() >= 4 ? 2 : 1;
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = edit_distance(wrong, candidate);
    if (distance < best_distance && distance < std::max(wrong.size(), candidate.size())) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace nlbtc
