#include "nlbtc/sema.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string_view>
#include <variant>

#include "nlbtc/overloaded.hpp"

namespace nlbtc {

namespace {


std::string quoted(const std::string& text) { return "\"" + text + "\""; }

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

std::string did_you_mean(const std::string& wrong, const std::vector<std::string>& candidates) {
  const std::string best = closest_name(wrong, candidates);
  return best.empty() ? std::string() : "; did you mean " + quoted(best) + "?";
}

bool is_integer_spelling(const ast::Number& number) {
  std::string_view text = number.spelling;
  if (text.empty()) return number.value == static_cast<double>(static_cast<long long>(number.value));
  if (text.front() == '-' || text.front() == '+') text.remove_prefix(1);
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The XML is declared UTF-8, so every string must be: overlong forms,
// surrogates and code points above U+10FFFF are rejected too.
bool is_valid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    std::size_t length = 0;
    char32_t code = 0;
    if (byte < 0x80) {
      ++i;
      continue;
    } else if ((byte & 0xE0) == 0xC0) {
      length = 2;
      code = byte & 0x1F;
    } else if ((byte & 0xF0) == 0xE0) {
      length = 3;
      code = byte & 0x0F;
    } else if ((byte & 0xF8) == 0xF0) {
      length = 4;
      code = byte & 0x07;
    } else {
      return false;
    }
    if (i + length > text.size()) return false;
    for (std::size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3F);
    }
    constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += length;
  }
  return true;
}

// Names the code generator gives to main forms ("Line<N>") are reserved.
bool is_generated_tree_name(const std::string& name) {
  return name.size() > 4 && name.compare(0, 4, "Line") == 0 &&
         std::isdigit(static_cast<unsigned char>(name[4])) != 0;
}

std::string describe_value(const ast::Value& value) {
  if (const auto* s = std::get_if<ast::String>(&value.data)) return quoted(s->text);
  if (const auto* n = std::get_if<ast::Number>(&value.data)) return n->spelling;
  std::string text = "s";
  text += std::to_string(std::get<ast::Placeholder>(value.data).index);
  return text;
}

class Validator {
 public:
  Validator(const ast::Program& program, const Schema& schema, DiagnosticList& diagnostics)
      : program_(program), schema_(schema), diagnostics_(diagnostics) {
    for (const ActionSpec& action : schema_.actions()) action_names_.push_back(action.lf_name);
    for (const ast::Form& form : program_.forms) {
      if (form.subtree_name && !definitions_.contains(*form.subtree_name)) {
        definitions_.emplace(*form.subtree_name, &form);
        definition_names_.push_back(*form.subtree_name);
      }
    }
  }

  void run() {
    bool has_main = false;
    for (const ast::Form& form : program_.forms) {
      current_calls_ = form.subtree_name ? &calls_[*form.subtree_name] : &main_calls_;
      if (form.subtree_name) {
        check_definition(form);
      } else {
        has_main = true;
      }
      if (form.body) {
        check_node(*form.body);
      } else {
        diagnostics_.error(form.range, "form has no body");
      }
    }
    if (!has_main) {
      const SourceRange where = program_.forms.empty() ? SourceRange{} : program_.forms.front().range;
      diagnostics_.error(where, "no main tree: the input defines no top-level form outside a subtree");
    }
    check_recursion();
    if (has_main) check_unused();
  }

 private:
  struct Call {
    std::string name;
    SourceRange range;
  };

  void check_definition(const ast::Form& form) {
    const std::string& name = *form.subtree_name;
    const ast::Form* first = definitions_.at(name);
    if (first != &form) {
      diagnostics_.error(form.name_range, "duplicate definition of subtree " + quoted(name));
      diagnostics_.note(first->name_range, "first defined here");
    }
    const ActionSpec* action_with_id = nullptr;
    for (const ActionSpec& action : schema_.actions()) {
      if (action.node_id == name) action_with_id = &action;
    }
    if (name == "MainTree") {
      diagnostics_.error(form.name_range, "subtree name \"MainTree\" is reserved for the main tree; choose another name");
    } else if (is_builtin_node_id(name)) {
      diagnostics_.error(form.name_range, "subtree name " + quoted(name) +
                                              " is a BehaviorTree.CPP built-in node; choose another name");
    } else if (action_with_id != nullptr) {
      diagnostics_.error(form.name_range, "subtree name " + quoted(name) + " is the node ID of action " +
                                              quoted(action_with_id->lf_name) + "; choose another name");
    } else if (is_generated_tree_name(name)) {
      diagnostics_.error(form.name_range, "subtree name " + quoted(name) +
                                              " is reserved for main trees (Line<N>); choose another name");
    } else if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos) {
      diagnostics_.error(form.name_range, "subtree name " + quoted(name) + " is not a valid tree ID");
    }
  }

  void check_children(const std::vector<ast::NodePtr>& children, const ast::Node& node, const char* keyword) {
    if (children.empty()) {
      diagnostics_.error(node.range, std::string("empty ") + keyword + ": it needs at least one child");
    }
    for (const ast::NodePtr& child : children) {
      if (child) check_node(*child);
    }
  }

  void check_decorator(long long count, SourceRange count_range, const ast::NodePtr& child, const ast::Node& node,
                       const char* keyword) {
    // -1 is BT.CPP's "forever" (Repeat) / "until it succeeds" (RetryUntilSuccessful).
    if (count <= 0 && count != -1) {
      diagnostics_.error(count_range, std::string(keyword) + " count must be a positive integer or -1 (forever), got " +
                                          std::to_string(count));
    }
    if (child) {
      check_node(*child);
    } else {
      diagnostics_.error(node.range, std::string(keyword) + " needs a child");
    }
  }

  void check_node(const ast::Node& node) {
    std::visit(overloaded{
                   [&](const ast::Sequence& seq) { check_children(seq.children, node, "seq"); },
                   [&](const ast::Fallback& fallback) { check_children(fallback.children, node, "fallback"); },
                   [&](const ast::Repeat& repeat) {
                     check_decorator(repeat.count, repeat.count_range, repeat.child, node, "repeat");
                   },
                   [&](const ast::Retry& retry) {
                     check_decorator(retry.count, retry.count_range, retry.child, node, "retry");
                   },
                   [&](const ast::SubTreeCall& call) { check_call(call); },
                   [&](const ast::Action& action) { check_action(action); },
                   [&](const ast::Control& control) { check_control(control, node); },
               },
               node.data);
  }

  // Everything about a control node comes from its table row: child count,
  // count arguments (against the children) and durations.
  void check_control(const ast::Control& control, const ast::Node& node) {
    const ControlNodeSpec& spec = *control.spec;
    const int children = static_cast<int>(control.children.size());
    if (!spec.takes_children(children)) {
      diagnostics_.error(node.range, std::string(spec.keyword) + " takes " + spec.children_text() + ", got " +
                                         std::to_string(children) + "; write " + std::string(spec.usage));
    }
    const std::span<const ArgSpec> args = spec.arguments();
    if (control.args.size() != args.size()) {
      diagnostics_.error(node.range, std::string(spec.keyword) + " takes " + std::to_string(args.size()) +
                                         " arguments, got " + std::to_string(control.args.size()));
    }
    for (std::size_t i = 0; i < std::min(args.size(), control.args.size()); ++i) {
      if (args[i].kind == ArgKind::Count) {
        check_count_arg(spec, args[i], control.args[i], children);
      } else {
        check_duration(spec, args[i], control.args[i]);
      }
    }
    for (const ast::NodePtr& child : control.children) {
      if (child) check_node(*child);
    }
  }

  void check_count_arg(const ControlNodeSpec& spec, const ArgSpec& arg, const ast::Value& value, int children) {
    const auto* number = std::get_if<ast::Number>(&value.data);
    if (number == nullptr || !is_integer_spelling(*number)) {
      diagnostics_.error(value.range, std::string(spec.keyword) + " " + std::string(arg.name) +
                                          " must be an integer, got " + describe_value(value));
      return;
    }
    const auto count = static_cast<long long>(number->value);
    switch (arg.count_rule) {
      case CountRule::AllOrAtMostChildren:
        if (count == -1) return;
        if (count <= 0) {
          diagnostics_.error(value.range, std::string(spec.keyword) + " " + std::string(arg.name) +
                                              " must be -1 (all children) or at least 1, got " + std::to_string(count));
        } else if (count > children) {
          diagnostics_.error(value.range, std::string(spec.keyword) + " " + std::string(arg.name) + " " +
                                              std::to_string(count) + " can never be met: it has " +
                                              std::to_string(children) + (children == 1 ? " child" : " children"));
        }
        return;
    }
  }

  void check_duration(const ControlNodeSpec& spec, const ArgSpec& arg, const ast::Value& value) {
    const std::string what = std::string(spec.keyword) + " " + std::string(arg.name);
    if (std::holds_alternative<ast::Placeholder>(value.data)) return;  // bound later, checked then
    const auto* number = std::get_if<ast::Number>(&value.data);
    if (number == nullptr) {
      diagnostics_.error(value.range, what + " must be a duration (a number with ms, s or min), got " +
                                          describe_value(value));
      return;
    }
    if (!number->unit.empty() && find_time_unit(number->unit) == nullptr) {
      const SourceRange at = value.unit_range.begin == value.unit_range.end ? value.range : value.unit_range;
      if (const Unit* unit = find_unit(number->unit)) {
        diagnostics_.error(at, what + " needs a time unit (ms, s or min), got " + quoted(number->unit) + ", a unit of " +
                                   to_string(unit->dimension));
      } else {
        std::vector<std::string> names;
        for (const TimeUnit& t : time_units()) names.emplace_back(t.name);
        std::string hint = did_you_mean(number->unit, names);
        if (hint.empty()) hint = "; time units: " + joined(names);
        diagnostics_.error(at, "unknown time unit " + quoted(number->unit) + hint);
      }
      return;
    }
    if (number->value <= 0) {
      std::string given = describe_value(value);
      if (!number->unit.empty()) given += " " + number->unit;
      diagnostics_.error(value.range, what + " must be positive, got " + given);
      return;
    }
    if (!duration_msec(number->value, number->unit)) {
      diagnostics_.error(value.range, what + " " + describe_value(value) + " is not a whole number of milliseconds");
    }
  }

  void check_call(const ast::SubTreeCall& call) {
    if (definitions_.contains(call.name)) {
      current_calls_->push_back({call.name, call.name_range});
      return;
    }
    std::string message = "run of undefined subtree " + quoted(call.name) + did_you_mean(call.name, definition_names_);
    diagnostics_.error(call.name_range, std::move(message));
  }

  void check_action(const ast::Action& action) {
    for (const ast::Param& param : action.params) check_value_text(param.value);
    const ActionSpec* spec = schema_.find_by_lf_name(action.name);
    if (spec == nullptr) {
      std::string hint = did_you_mean(action.name, action_names_);
      if (hint.empty()) hint = "; known actions: " + joined(action_names_);
      diagnostics_.error(action.name_range, "unknown action " + quoted(action.name) + hint);
      return;
    }
    std::vector<std::string> port_names;
    for (const PortSpec& port : spec->ports) port_names.push_back(port.lf_name);

    std::map<std::string, const ast::Param*> given;      // by LF name as written
    std::map<std::string, const ast::Param*> given_ports;  // by the port's LF name
    std::map<Axis, const ast::Param*> given_axes;
    bool bad_params = false;  // already reported: a "needs at least N" on top would be noise
    for (const ast::Param& param : action.params) {
      // A resolved parameter (resolve_motion ran) is checked as what it said.
      const std::string& written = param.origin ? param.origin->name : param.name;
      const PortSpec* port = spec->find_port_by_lf_name(param.name);
      if (port == nullptr) {
        if (const auto direction = schema_.resolve_direction(*spec, param.name)) port = direction->port;
      }
      if (port == nullptr) {
        bad_params = true;
        report_unknown_param(action, *spec, param, port_names);
        continue;
      }
      if (const auto [it, fresh] = given.emplace(written, &param); !fresh) {
        diagnostics_.error(param.name_range,
                           "duplicate parameter " + quoted(written) + " for action " + quoted(action.name));
        diagnostics_.note(it->second->name_range, "first given here");
        continue;
      }
      if (port->axis) {
        if (const auto [it, fresh] = given_axes.emplace(*port->axis, &param); !fresh) {
          const std::string& first = it->second->origin ? it->second->origin->name : it->second->name;
          diagnostics_.error(param.name_range, "parameters " + quoted(first) + " and " + quoted(written) +
                                                   " of action " + quoted(action.name) + " are both on axis " +
                                                   to_string(*port->axis) + "; give one");
          diagnostics_.note(it->second->name_range, "first given here");
          continue;
        }
      }
      given_ports.emplace(port->lf_name, &param);
      check_type(action, *port, param);
      check_unit(*port, param);
      check_lambda_index(param);
    }
    for (const PortSpec& port : spec->ports) {
      if (port.required && !given_ports.contains(port.lf_name)) {
        diagnostics_.error(action.name_range, "action " + quoted(action.name) + " is missing required parameter " +
                                                  quoted(port.lf_name));
      }
    }
    if (!bad_params && given_ports.size() < static_cast<std::size_t>(spec->min_params)) {
      diagnostics_.error(action.name_range, "action " + quoted(action.name) + " needs at least " +
                                                std::to_string(spec->min_params) + " parameter" +
                                                (spec->min_params == 1 ? "" : "s") + " of: " + joined(port_names));
    }
  }

  // ", or a direction: forward, back, ..." for an action with axis ports.
  static std::string direction_list(const ActionSpec& spec) {
    std::vector<std::string> names;
    for (const Direction& direction : directions()) {
      if (spec.find_direction_param(direction.lf_name) != nullptr) names.emplace_back(direction.lf_name);
    }
    return names.empty() ? std::string() : ", or a direction: " + joined(names);
  }

  void report_unknown_param(const ast::Action& action, const ActionSpec& spec, const ast::Param& param,
                            const std::vector<std::string>& port_names) {
    std::string message = "unknown parameter " + quoted(param.name) + " for action " + quoted(action.name);
    if (port_names.empty()) {
      message += ": it takes no parameters";
    } else if (const Direction* direction = find_direction(param.name)) {
      message += ": it has no port on axis " + std::string(to_string(direction->axis)) +
                 "; valid parameters: " + joined(port_names) + direction_list(spec);
    } else {
      std::string hint = did_you_mean(param.name, spec.lf_param_names());
      message += hint.empty() ? "; valid parameters: " + joined(port_names) + direction_list(spec) : hint;
    }
    diagnostics_.error(param.name_range, std::move(message));
  }

  // A unit must be one of the table's spellings and fit the port's dimension.
  // A port without nlbtc_unit takes any known unit (the number is kept as given).
  void check_unit(const PortSpec& port, const ast::Param& param) {
    const auto* number = std::get_if<ast::Number>(&param.value.data);
    if (number == nullptr || number->unit.empty()) return;
    const SourceRange& unit_range = param.value.unit_range;
    const SourceRange where = unit_range.begin != unit_range.end ? unit_range : param.value.range;
    const Unit* unit = find_unit(number->unit);
    if (unit == nullptr && find_time_unit(number->unit) != nullptr) {
      diagnostics_.error(where, quoted(number->unit) + " is a time unit, which only a duration takes (sleep, timeout, "
                                "delay); this parameter takes " + joined(unit_names()));
      return;
    }
    if (unit == nullptr) {
      std::string hint = did_you_mean(number->unit, unit_names());
      if (hint.empty()) hint = "; known units: " + joined(unit_names());
      diagnostics_.error(where, "unknown unit " + quoted(number->unit) + hint);
      return;
    }
    if (port.unit != nullptr && port.unit->dimension != unit->dimension) {
      diagnostics_.error(where, "unit " + quoted(number->unit) + " (" + to_string(unit->dimension) +
                                    ") does not fit port " + port.name + ", which is in " +
                                    std::string(port.unit->words));
    }
  }

  void check_type(const ast::Action& action, const PortSpec& port, const ast::Param& param) {
    const std::string where = action.name + "." + param.name;
    const ast::Value& value = param.value;
    if (std::holds_alternative<ast::Placeholder>(value.data) || port.type == PortType::String) return;
    if (port.type == PortType::Double && std::holds_alternative<ast::String>(value.data)) {
      diagnostics_.error(value.range, where + " expects a number, got " + describe_value(value));
    } else if (port.type == PortType::Int) {
      const auto* number = std::get_if<ast::Number>(&value.data);
      if (number == nullptr || !is_integer_spelling(*number)) {
        diagnostics_.error(value.range, where + " expects an integer, got " + describe_value(value));
      }
    }
  }

  void check_lambda_index(const ast::Param& param) {
    const auto* placeholder = std::get_if<ast::Placeholder>(&param.value.data);
    if (placeholder != nullptr && placeholder->index != param.lambda_index) {
      std::string message = "lambda variable $";
      message += std::to_string(param.lambda_index);
      diagnostics_.warning(param.lambda_range, message +
                                                   " does not match placeholder s" +
                                                   std::to_string(placeholder->index) + "; s" +
                                                   std::to_string(placeholder->index) + " is used");
    }
  }

  void check_value_text(const ast::Value& value) {
    const auto* string = std::get_if<ast::String>(&value.data);
    if (string == nullptr) return;
    if (string->text.find_first_of("{}") != std::string::npos) {
      diagnostics_.error(value.range, "string " + quoted(string->text) +
                                          " contains '{' or '}', which BehaviorTree.CPP reads as a blackboard "
                                          "reference");
    }
    const bool has_control = std::any_of(string->text.begin(), string->text.end(), [](char c) {
      return static_cast<unsigned char>(c) < 0x20 && c != '\t';
    });
    if (has_control) diagnostics_.error(value.range, "string contains a control character");
    if (!is_valid_utf8(string->text)) diagnostics_.error(value.range, "string is not valid UTF-8");
  }

  // Depth-first search over "subtree A runs subtree B"; every back edge is one
  // cycle, reported at the call that closes it with the whole path.
  // An explicit stack instead of recursion: a file may chain thousands of subtrees.
  void check_recursion() {
    std::map<std::string, int> state;  // 0 unvisited, 1 on the path, 2 done
    struct Frame {
      std::string name;
      std::size_t next_call = 0;
    };
    for (const std::string& root : definition_names_) {
      if (state[root] != 0) continue;
      std::vector<Frame> path{{root}};
      state[root] = 1;
      while (!path.empty()) {
        Frame& frame = path.back();
        const std::vector<Call>& calls = calls_[frame.name];
        if (frame.next_call == calls.size()) {
          state[frame.name] = 2;
          path.pop_back();
          continue;
        }
        const Call& call = calls[frame.next_call++];
        if (state[call.name] == 1) {
          report_cycle(path, call);
        } else if (state[call.name] == 0) {
          state[call.name] = 1;
          path.push_back({call.name});
        }
      }
    }
  }

  template <class Path>
  void report_cycle(const Path& path, const Call& call) {
    std::string text;
    bool on_cycle = false;
    for (const auto& frame : path) {
      on_cycle = on_cycle || frame.name == call.name;
      if (on_cycle) text += frame.name + " -> ";
    }
    text += call.name;
    diagnostics_.error(call.range, "subtree " + quoted(call.name) + " is recursive: " + text);
  }

  void check_unused() {
    std::set<std::string> reached;
    std::vector<std::string> pending;
    for (const Call& call : main_calls_) pending.push_back(call.name);
    while (!pending.empty()) {
      const std::string name = pending.back();
      pending.pop_back();
      if (!reached.insert(name).second) continue;
      for (const Call& call : calls_[name]) pending.push_back(call.name);
    }
    for (const std::string& name : definition_names_) {
      if (!reached.contains(name)) {
        diagnostics_.warning(definitions_.at(name)->name_range,
                             "subtree " + quoted(name) + " is never run from a main tree");
      }
    }
  }

  const ast::Program& program_;
  const Schema& schema_;
  DiagnosticList& diagnostics_;
  std::vector<std::string> action_names_;
  std::map<std::string, const ast::Form*> definitions_;  // first definition of each name
  std::vector<std::string> definition_names_;            // in source order
  std::map<std::string, std::vector<Call>> calls_;       // subtree -> subtrees it runs
  std::vector<Call> main_calls_;
  std::vector<Call>* current_calls_ = &main_calls_;
};

void bind_node(ast::Node& node, std::span<const BoundValue> values, DiagnosticList& diagnostics);

void bind_value(ast::Value& value, std::span<const BoundValue> values, DiagnosticList& diagnostics) {
  const auto* placeholder = std::get_if<ast::Placeholder>(&value.data);
  if (placeholder == nullptr) return;
  const int index = placeholder->index;
  if (index < 0 || static_cast<std::size_t>(index) >= values.size()) {
    std::string message = "placeholder s";
    message += std::to_string(index);
    diagnostics.error(value.range, message + " has no value (" + std::to_string(values.size()) + " value" +
                                       (values.size() == 1 ? " was" : "s were") + " extracted)");
    return;
  }
  const BoundValue& bound = values[static_cast<std::size_t>(index)];
  if (const auto* number = std::get_if<ast::Number>(&bound)) {
    value.data = *number;
  } else {
    value.data = std::get<ast::String>(bound);
  }
}

void bind_action(ast::Action& action, std::span<const BoundValue> values, DiagnosticList& diagnostics) {
  for (ast::Param& param : action.params) bind_value(param.value, values, diagnostics);
}

void bind_children(std::vector<ast::NodePtr>& children, std::span<const BoundValue> values,
                   DiagnosticList& diagnostics) {
  for (ast::NodePtr& child : children) {
    if (child) bind_node(*child, values, diagnostics);
  }
}

void bind_node(ast::Node& node, std::span<const BoundValue> values, DiagnosticList& diagnostics) {
  std::visit(overloaded{
                 [&](ast::Sequence& seq) { bind_children(seq.children, values, diagnostics); },
                 [&](ast::Fallback& fallback) { bind_children(fallback.children, values, diagnostics); },
                 [&](ast::Repeat& repeat) {
                   if (repeat.child) bind_node(*repeat.child, values, diagnostics);
                 },
                 [&](ast::Retry& retry) {
                   if (retry.child) bind_node(*retry.child, values, diagnostics);
                 },
                 [](ast::SubTreeCall&) {},  // a call holds no values: the routine's own tree is bound
                 [&](ast::Action& action) { bind_action(action, values, diagnostics); },
                 [&](ast::Control& control) {
                   for (ast::Value& arg : control.args) bind_value(arg, values, diagnostics);
                   bind_children(control.children, values, diagnostics);
                 },
             },
             node.data);
}

// ---- Motion resolution -------------------------------------------------------

// At most 6 significant digits, in the shortest fixed-point spelling that
// reads back as that value: 2 ft -> "0.6096", 1 rad -> "57.2958".
std::string six_digit_spelling(double value) {
  char rounded_text[64];
  std::snprintf(rounded_text, sizeof rounded_text, "%.6g", value);
  double rounded = std::strtod(rounded_text, nullptr);
  if (rounded == 0.0) return "0";  // no "-0"
  char out[400];
  const auto [end, ec] = std::to_chars(out, out + sizeof out, rounded, std::chars_format::fixed);
  if (ec != std::errc()) return rounded_text;
  return std::string(out, end);
}

ast::Number negated(const ast::Number& number) {
  ast::Number out = number;
  if (number.value == 0.0) {  // "0" stays "0"; "-0" becomes "0"
    out.value = 0.0;
    if (!out.spelling.empty() && (out.spelling.front() == '-' || out.spelling.front() == '+')) {
      out.spelling.erase(0, 1);
    }
    return out;
  }
  out.value = -number.value;
  if (out.spelling.empty()) {
    out.spelling = six_digit_spelling(out.value);
  } else if (out.spelling.front() == '-') {
    out.spelling.erase(0, 1);
  } else if (out.spelling.front() == '+') {
    out.spelling.front() = '-';
  } else {
    out.spelling.insert(0, 1, '-');
  }
  return out;
}

class MotionResolver {
 public:
  MotionResolver(const Schema& schema, DiagnosticList& diagnostics) : schema_(schema), diagnostics_(diagnostics) {}

  void node(ast::Node& node) {
    std::visit(overloaded{
                   [&](ast::Sequence& seq) { children(seq.children); },
                   [&](ast::Fallback& fallback) { children(fallback.children); },
                   [&](ast::Repeat& repeat) {
                     if (repeat.child) this->node(*repeat.child);
                   },
                   [&](ast::Retry& retry) {
                     if (retry.child) this->node(*retry.child);
                   },
                   [](ast::SubTreeCall&) {},  // no parameters: the routine's own tree is resolved
                   [&](ast::Action& action) { this->action(action); },
                   // Durations stay as written: the writers convert them with duration_msec().
                   [&](ast::Control& control) { children(control.children); },
               },
               node.data);
  }

 private:
  void children(std::vector<ast::NodePtr>& nodes) {
    for (ast::NodePtr& child : nodes) {
      if (child) node(*child);
    }
  }

  void action(ast::Action& action) {
    const ActionSpec* spec = schema_.find_by_lf_name(action.name);
    if (spec == nullptr) return;  // validate() reported it
    for (ast::Param& param : action.params) {
      if (!param.origin) resolve(action, *spec, param);
    }
  }

  void resolve(const ast::Action& action, const ActionSpec& spec, ast::Param& param) {
    const PortSpec* port = spec.find_port_by_lf_name(param.name);
    int sign = 1;
    if (port == nullptr) {
      const auto direction = schema_.resolve_direction(spec, param.name);
      if (!direction) return;  // validate() reported it
      port = direction->port;
      sign = direction->sign;
    }
    ast::ParamOrigin origin{param.name, param.value};
    param.name = port->lf_name;
    if (auto* number = std::get_if<ast::Number>(&param.value.data)) {
      ast::Number resolved = in_port_unit(*number, *port);
      if (sign < 0) resolved = negated(resolved);
      const bool converted = port->unit != nullptr && resolved.spelling != number->spelling;
      if (!std::isfinite(resolved.value)) {
        diagnostics_.error(param.value.range, "number " + number->spelling + " " + number->unit +
                                                  " is out of range in " + std::string(port->unit->words));
      } else if (port->type == PortType::Int && converted && !is_integer_spelling(resolved)) {
        diagnostics_.error(param.value.range, action.name + "." + port->lf_name + " expects an integer, got " +
                                                  number->spelling + " " + number->unit + " = " +
                                                  resolved.spelling + " " + std::string(port->unit->name));
      }
      if (port->type == PortType::String && !number->unit.empty()) {
        // A string port keeps what was said, unit included ("say 2 ft").
        param.value.data = ast::String{number->spelling + " " + number->unit};
      } else {
        param.value.data = std::move(resolved);
      }
    } else if (sign < 0 && std::holds_alternative<ast::Placeholder>(param.value.data)) {
      diagnostics_.error(param.value.range, "direction " + quoted(origin.name) + " needs the number now to apply " +
                                                "its sign (" + action.name + "." + port->lf_name + " = -" +
                                                describe_value(param.value) + "), but " +
                                                describe_value(param.value) + " has no value");
    }
    param.origin = std::move(origin);
  }

  // The number in the port's unit. No unit given, the same unit, or a port
  // without nlbtc_unit: kept as spelled. Sema checked the unit fits.
  static ast::Number in_port_unit(const ast::Number& number, const PortSpec& port) {
    const Unit* given = find_unit(number.unit);
    if (port.unit == nullptr || given == nullptr || given == port.unit || given->dimension != port.unit->dimension) {
      ast::Number out = number;
      if (port.unit != nullptr && given != nullptr && given->dimension == port.unit->dimension) {
        out.unit = std::string(port.unit->name);
      }
      return out;
    }
    const double value = convert(number.value, *given, *port.unit);
    std::string spelling = six_digit_spelling(value);
    return ast::Number{std::strtod(spelling.c_str(), nullptr), spelling, std::string(port.unit->name)};
  }

  const Schema& schema_;
  DiagnosticList& diagnostics_;
};

}  // namespace

void validate(const ast::Program& program, const Schema& schema, DiagnosticList& diagnostics) {
  Validator(program, schema, diagnostics).run();
}

void bind_placeholders(ast::Program& program, std::span<const BoundValue> values, DiagnosticList& diagnostics) {
  for (ast::Form& form : program.forms) {
    if (form.body) bind_node(*form.body, values, diagnostics);
  }
}

}  // namespace nlbtc

namespace nlbtc {

void resolve_motion(ast::Program& program, const Schema& schema, DiagnosticList& diagnostics) {
  MotionResolver resolver(schema, diagnostics);
  for (ast::Form& form : program.forms) {
    if (form.body) resolver.node(*form.body);
  }
}

void validate_and_resolve(ast::Program& program, const Schema& schema, DiagnosticList& diagnostics) {
  validate(program, schema, diagnostics);
  resolve_motion(program, schema, diagnostics);
}

}  // namespace nlbtc
