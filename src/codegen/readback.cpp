// emit_text: the plain-English read-back an operator checks before running a
// tree. Motion is described by what the robot will do under the schema's
// frame (the resolved port and sign), with the amount in the unit it was
// given in, and the port value written out: "1. move forward 2 ft (x = +0.6096)".
#include <cstdlib>

#include "nlbtc/codegen.hpp"
#include "nlbtc/control_nodes.hpp"
#include "values.hpp"

namespace nlbtc {

namespace {

using codegen_detail::attribute_text;
using codegen_detail::leaf_attributes;
using codegen_detail::number_text;

// The verb of a direction, for the read-back.
std::string_view direction_phrase(std::string_view direction) {
  struct Phrase {
    std::string_view direction;
    std::string_view words;
  };
  static constexpr Phrase kPhrases[] = {
      {"forward", "move forward"}, {"back", "move back"},       {"left", "move left"},
      {"right", "move right"},     {"up", "rise"},              {"down", "dive"},
      {"turn_left", "turn left"},  {"turn_right", "turn right"}, {"pitch_up", "pitch up"},
      {"pitch_down", "pitch down"}, {"roll_right", "roll right"}, {"roll_left", "roll left"},
  };
  for (const Phrase& phrase : kPhrases) {
    if (phrase.direction == direction) return phrase.words;
  }
  return direction;
}

// "move ... along x", "turn ...": the verb for an amount with no sense (zero, unbound).
std::string neutral_phrase(Axis axis, const std::string& amount) {
  switch (axis) {
    case Axis::Roll: return "roll " + amount;
    case Axis::Pitch: return "pitch " + amount;
    case Axis::Yaw: return "turn " + amount;
    default: return "move " + amount + " along " + to_string(axis);
  }
}

std::string without_sign(std::string spelling) {
  if (!spelling.empty() && (spelling.front() == '-' || spelling.front() == '+')) spelling.erase(0, 1);
  return spelling;
}

// "3 m", "90°", "2 ft": the unit as given, else the port's.
std::string amount_text(const std::string& magnitude, std::string_view unit) {
  if (unit.empty()) return magnitude;
  if (unit == "deg") return magnitude + "°";
  std::string out = magnitude;
  out += ' ';
  out += unit;
  return out;
}

// "+3", "-2", "0": the port value with its sign spelled out.
std::string signed_text(const ast::Value& value) {
  const auto* number = std::get_if<ast::Number>(&value.data);
  if (number == nullptr) return attribute_text(value);
  std::string text = number_text(*number);
  if (number->value == 0.0) return without_sign(text);
  if (!text.empty() && text.front() != '-' && text.front() != '+') text.insert(0, 1, '+');
  return text;
}

std::string lower_first(std::string text) {
  if (!text.empty() && text.front() >= 'A' && text.front() <= 'Z') text.front() = static_cast<char>(text.front() - 'A' + 'a');
  return text;
}

// A string value in quotes; a blackboard entry ("{s0}", an unbound placeholder:
// sema rejects braces in strings) as it is.
std::string quoted(const std::string& text) {
  if (text.size() > 2 && text.front() == '{' && text.back() == '}') return text;
  return "\"" + text + "\"";
}

class ReadBack {
 public:
  explicit ReadBack(const Schema& schema) : schema_(schema) {}

  std::string print(const ast::Program& program) {
    int step = 0;
    for (const ast::Form& form : program.forms) {
      if (!form.subtree_name && form.body) block(*form.body, 0, step);
    }
    for (const ast::Form& form : program.forms) {
      if (!form.subtree_name || !form.body) continue;
      if (!out_.empty()) out_ += '\n';
      line(0, "routine " + *form.subtree_name + ":");
      int routine_step = 0;
      block(*form.body, 1, routine_step);
    }
    return std::move(out_);
  }

 private:
  void line(int depth, const std::string& text) { codegen_detail::append_line(out_, depth, text); }

  // A node whose steps run in order at `depth`: a sequence is flattened.
  void block(const ast::Node& node, int depth, int& step) {
    if (const auto* seq = std::get_if<ast::Sequence>(&node.data)) {
      for (const ast::NodePtr& child : seq->children) {
        if (child) block(*child, depth, step);
      }
      return;
    }
    this->node(node, depth, step);
  }

  void node(const ast::Node& node, int depth, int& step) {
    if (const auto* seq = std::get_if<ast::Sequence>(&node.data)) {
      line(depth, "in order:");
      for (const ast::NodePtr& child : seq->children) {
        if (child) block(*child, depth + 1, step);
      }
    } else if (const auto* fallback = std::get_if<ast::Fallback>(&node.data)) {
      line(depth, "try in order, first that succeeds wins:");
      for (const ast::NodePtr& child : fallback->children) {
        if (child) this->node(*child, depth + 1, step);
      }
    } else if (const auto* repeat = std::get_if<ast::Repeat>(&node.data)) {
      line(depth, repeat->count == -1  ? std::string("forever:")
                  : repeat->count == 1 ? std::string("once:")
                                       : std::to_string(repeat->count) + " times:");
      if (repeat->child) block(*repeat->child, depth + 1, step);
    } else if (const auto* retry = std::get_if<ast::Retry>(&node.data)) {
      line(depth, retry->count == -1 ? std::string("until it succeeds:")
                                     : "up to " + std::to_string(retry->count) + (retry->count == 1 ? " attempt:" : " attempts:"));
      if (retry->child) block(*retry->child, depth + 1, step);
    } else if (const auto* call = std::get_if<ast::SubTreeCall>(&node.data)) {
      line(depth, std::to_string(++step) + ". run routine " + call->name);
    } else if (const auto* control = std::get_if<ast::Control>(&node.data)) {
      this->control(*control, depth, step);
    } else {
      line(depth, std::to_string(++step) + ". " + action(std::get<ast::Action>(node.data)));
    }
  }

  // From the table row: labelled children ("if:", "then:", ...), or the
  // heading with the arguments filled in; a node without children is a step.
  void control(const ast::Control& control, int depth, int& step) {
    const ControlNodeSpec& spec = *control.spec;
    if (!spec.child_labels[0].empty()) {
      for (std::size_t i = 0; i < control.children.size(); ++i) {
        if (!control.children[i]) continue;
        line(depth, std::string(i < spec.child_labels.size() ? spec.child_labels[i] : "and:"));
        block(*control.children[i], depth + 1, step);
      }
      if (spec.adds_implicit_last_child(control.children.size())) {
        line(depth, std::string(spec.child_labels[control.children.size()]) + " nothing (carry on)");
      }
      return;
    }
    const std::string heading = fill_in(spec.heading, control);
    if (spec.max_children == 0) {
      line(depth, std::to_string(++step) + ". " + heading);
      return;
    }
    line(depth, heading);
    for (const ast::NodePtr& child : control.children) {
      if (!child) continue;
      if (spec.is_list()) {
        this->node(*child, depth + 1, step);
      } else {
        block(*child, depth + 1, step);
      }
    }
  }

  // "{0}" -> the first argument: "30 s" (a duration as given, in seconds when
  // no unit was), "all" for a -1 count.
  static std::string fill_in(std::string_view heading, const ast::Control& control) {
    std::string out;
    for (std::size_t i = 0; i < heading.size(); ++i) {
      if (heading[i] == '{' && i + 2 < heading.size() && heading[i + 2] == '}') {
        const auto k = static_cast<std::size_t>(heading[i + 1] - '0');
        if (k < control.args.size()) out += argument_text(control, k);
        i += 2;
      } else {
        out += heading[i];
      }
    }
    return out;
  }

  static std::string argument_text(const ast::Control& control, std::size_t k) {
    const ast::Value& value = control.args[k];
    const auto* number = std::get_if<ast::Number>(&value.data);
    if (number == nullptr) return attribute_text(value);
    if (control.spec->arguments()[k].kind == ArgKind::Count) return number->value == -1 ? "all" : number_text(*number);
    return number_text(*number) + " " + (number->unit.empty() ? std::string(kDefaultTimeUnit) : number->unit);
  }

  std::string action(const ast::Action& action) const {
    const ActionSpec* spec = schema_.find_by_lf_name(action.name);
    std::vector<std::string> motions;  // "move forward 3 m"
    std::vector<std::string> values;   // "x = +3"
    std::vector<const ast::Param*> others;
    for (const ast::Param& param : action.params) {
      const PortSpec* port = spec != nullptr ? spec->find_port_by_lf_name(param.name) : nullptr;
      if (port != nullptr && port->axis) {
        motions.push_back(motion(param, *port));
        values.push_back(port->name + " = " + signed_text(param.value));
      } else {
        others.push_back(&param);
      }
    }
    if (!motions.empty()) {
      for (const ast::Param* param : others) values.push_back(param->name + " = " + attribute_text(param->value));
      return join(motions, " and ") + " (" + join(values, ", ") + ")";
    }
    return plain_action(action, spec);
  }

  // Actions without axes: `find "red buoy"` when every value is a string,
  // else the schema description with the port values.
  static std::string plain_action(const ast::Action& action, const ActionSpec* spec) {
    const auto attributes = leaf_attributes(action, spec);
    bool all_strings = !attributes.empty();
    for (const ast::Param& param : action.params) {
      const PortSpec* port = spec != nullptr ? spec->find_port_by_lf_name(param.name) : nullptr;
      if (port == nullptr || port->type != PortType::String) all_strings = false;
    }
    std::vector<std::string> parts;
    if (all_strings) {
      for (const auto& attribute : attributes) {
        parts.push_back(attributes.size() == 1 ? quoted(attribute.value) : attribute.name + " " + quoted(attribute.value));
      }
      return action.name + " " + join(parts, ", ");
    }
    const std::string what =
        spec != nullptr && !spec->description.empty() ? lower_first(spec->description) : action.name;
    for (const auto& attribute : attributes) parts.push_back(attribute.name + " = " + attribute.value);
    return parts.empty() ? what : what + " (" + join(parts, ", ") + ")";
  }

  // What one axis parameter does, in the schema's frame, with the amount as given.
  std::string motion(const ast::Param& param, const PortSpec& port) const {
    const ast::Value& given = param.origin ? param.origin->value : param.value;
    const auto* resolved = std::get_if<ast::Number>(&param.value.data);
    const auto* as_given = std::get_if<ast::Number>(&given.data);
    if (resolved == nullptr || as_given == nullptr) {
      const std::string_view unit = port.unit != nullptr ? port.unit->name : std::string_view();
      return neutral_phrase(*port.axis, amount_text(attribute_text(given), unit));
    }
    const std::string_view unit =
        !as_given->unit.empty() ? std::string_view(as_given->unit)
                                : (port.unit != nullptr ? port.unit->name : std::string_view());
    const std::string amount = amount_text(without_sign(number_text(*as_given)), unit);
    if (resolved->value == 0.0) return neutral_phrase(*port.axis, amount);
    const int sign = resolved->value > 0 ? 1 : -1;
    for (const Direction& direction : directions()) {
      if (direction.axis == *port.axis && direction.sign(schema_.frame()) == sign) {
        return std::string(direction_phrase(direction.lf_name)) + " " + amount;
      }
    }
    return neutral_phrase(*port.axis, amount);
  }

  static std::string join(const std::vector<std::string>& parts, std::string_view separator) {
    std::string out;
    for (const std::string& part : parts) {
      if (!out.empty()) out += separator;
      out += part;
    }
    return out;
  }

  const Schema& schema_;
  std::string out_;
};

}  // namespace

std::string emit_text(const ast::Program& program, const Schema& schema) { return ReadBack(schema).print(program); }

}  // namespace nlbtc
