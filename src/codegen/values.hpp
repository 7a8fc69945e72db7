// Helpers shared by the code generators (private to src/codegen/).
#pragma once

#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/ast.hpp"
#include "nlbtc/control_nodes.hpp"
#include "nlbtc/schema.hpp"

namespace nlbtc::codegen_detail {

// "literal" + std::string&& trips GCC 12's false -Wrestrict (PR105651) at
// -O3; building the string by appending avoids it.
inline std::string prefixed(std::string_view prefix, long long number) {
  std::string out(prefix);
  out += std::to_string(number);
  return out;
}
inline std::string prefixed(std::string_view prefix, std::string_view rest) {
  std::string out(prefix);
  out += rest;
  return out;
}

// One line of an indented listing: two spaces per depth level.
inline void append_line(std::string& out, int depth, std::string_view text) {
  out.append(static_cast<std::size_t>(depth) * 2, ' ');
  out += text;
  out += '\n';
}

// The number as the user wrote it; a hand-built AST without a spelling gets
// the shortest round-tripping form.
inline std::string number_text(const ast::Number& number) {
  if (!number.spelling.empty()) return number.spelling;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", number.value);
  return buffer;
}

// A port value as BT.CPP reads it: placeholders become blackboard entries.
inline std::string attribute_text(const ast::Value& value) {
  if (const auto* s = std::get_if<ast::String>(&value.data)) return s->text;
  if (const auto* n = std::get_if<ast::Number>(&value.data)) return number_text(*n);
  return prefixed("{s", std::get<ast::Placeholder>(value.data).index) + "}";
}

struct LeafAttribute {
  std::string name;
  std::string value;
};

// Attributes of a leaf: given parameters and port defaults, in the schema's
// port order, then parameters the schema does not know (unvalidated input).
inline std::vector<LeafAttribute> leaf_attributes(const ast::Action& action, const ActionSpec* spec) {
  std::vector<LeafAttribute> out;
  std::vector<bool> used(action.params.size(), false);
  if (spec != nullptr) {
    for (const PortSpec& port : spec->ports) {
      bool found = false;
      for (std::size_t i = 0; i < action.params.size(); ++i) {
        if (!used[i] && action.params[i].name == port.lf_name) {
          used[i] = true;
          if (!found) out.push_back({port.name, attribute_text(action.params[i].value)});
          found = true;
        }
      }
      if (!found && port.default_value) out.push_back({port.name, *port.default_value});
    }
  }
  for (std::size_t i = 0; i < action.params.size(); ++i) {
    if (!used[i]) out.push_back({action.params[i].name, attribute_text(action.params[i].value)});
  }
  return out;
}

// A control node's argument as BT.CPP reads it: a count as written (in v3, a
// -1 count is written as the number of children: BT.CPP 3.8's Parallel reads
// negative thresholds differently), a duration in whole milliseconds, an
// unbound placeholder as its blackboard entry.
inline std::string control_arg_text(const ast::Control& control, std::size_t i, bool v3) {
  const ast::Value& value = control.args[i];
  const auto* number = std::get_if<ast::Number>(&value.data);
  if (number == nullptr) return attribute_text(value);
  if (control.spec->arguments()[i].kind == ArgKind::Count) {
    if (v3 && number->value == -1) return std::to_string(control.children.size());
    return number_text(*number);
  }
  const std::optional<long long> msec = duration_msec(number->value, number->unit);
  return msec ? std::to_string(*msec) : number_text(*number);  // sema rejects what does not convert
}

struct ControlAttribute {
  std::string_view port;
  std::string value;
};
inline std::vector<ControlAttribute> control_attributes(const ast::Control& control, bool v3) {
  std::vector<ControlAttribute> out;
  const std::span<const ArgSpec> args = control.spec->arguments();
  for (std::size_t i = 0; i < args.size() && i < control.args.size(); ++i) {
    out.push_back({v3 ? args[i].v3_port : args[i].v4_port, control_arg_text(control, i, v3)});
  }
  return out;
}

inline std::string node_id_of(const ast::Action& action, const ActionSpec* spec) {
  return spec != nullptr ? spec->node_id : action.name;
}

}  // namespace nlbtc::codegen_detail
