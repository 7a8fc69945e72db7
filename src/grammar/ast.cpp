#include "nlbtc/ast.hpp"

#include <cstddef>

namespace nlbtc::ast {
namespace {

bool same_value(const Value& a, const Value& b) { return a.data == b.data; }

bool same_param(const Param& a, const Param& b) {
  return a.name == b.name && a.lambda_index == b.lambda_index && same_value(a.value, b.value);
}

bool same_children(const std::vector<NodePtr>& a, const std::vector<NodePtr>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_structure(*a[i], *b[i])) return false;
  }
  return true;
}

bool same_optional_child(const NodePtr& a, const NodePtr& b) {
  if (!a || !b) return !a && !b;
  return same_structure(*a, *b);
}

}  // namespace

bool same_structure(const Node& a, const Node& b) {
  if (a.data.index() != b.data.index()) return false;
  if (const auto* sequence = std::get_if<Sequence>(&a.data)) {
    return same_children(sequence->children, std::get<Sequence>(b.data).children);
  }
  if (const auto* fallback = std::get_if<Fallback>(&a.data)) {
    return same_children(fallback->children, std::get<Fallback>(b.data).children);
  }
  if (const auto* repeat = std::get_if<Repeat>(&a.data)) {
    const auto& other = std::get<Repeat>(b.data);
    return repeat->count == other.count && same_optional_child(repeat->child, other.child);
  }
  if (const auto* retry = std::get_if<Retry>(&a.data)) {
    const auto& other = std::get<Retry>(b.data);
    return retry->count == other.count && same_optional_child(retry->child, other.child);
  }
  if (const auto* call = std::get_if<SubTreeCall>(&a.data)) {
    return call->name == std::get<SubTreeCall>(b.data).name;
  }
  const auto& action = std::get<Action>(a.data);
  const auto& other = std::get<Action>(b.data);
  if (action.name != other.name || action.params.size() != other.params.size()) return false;
  for (std::size_t i = 0; i < action.params.size(); ++i) {
    if (!same_param(action.params[i], other.params[i])) return false;
  }
  return true;
}

bool same_structure(const Program& a, const Program& b) {
  if (a.forms.size() != b.forms.size()) return false;
  for (std::size_t i = 0; i < a.forms.size(); ++i) {
    const Form& x = a.forms[i];
    const Form& y = b.forms[i];
    if (x.subtree_name != y.subtree_name || !same_optional_child(x.body, y.body)) return false;
  }
  return true;
}

}  // namespace nlbtc::ast
