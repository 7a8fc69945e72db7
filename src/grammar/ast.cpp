#include "nlbtc/ast.hpp"

#include <cstddef>
#include <variant>

#include "nlbtc/overloaded.hpp"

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
  // Same index, so b holds the alternative being visited.
  return std::visit(
      overloaded{
          [&](const Sequence& x) { return same_children(x.children, std::get<Sequence>(b.data).children); },
          [&](const Fallback& x) { return same_children(x.children, std::get<Fallback>(b.data).children); },
          [&](const Repeat& x) {
            const auto& y = std::get<Repeat>(b.data);
            return x.count == y.count && same_optional_child(x.child, y.child);
          },
          [&](const Retry& x) {
            const auto& y = std::get<Retry>(b.data);
            return x.count == y.count && same_optional_child(x.child, y.child);
          },
          [&](const SubTreeCall& x) { return x.name == std::get<SubTreeCall>(b.data).name; },
          [&](const Control& x) {
            const auto& y = std::get<Control>(b.data);
            if (x.spec != y.spec || x.args.size() != y.args.size()) return false;
            for (std::size_t i = 0; i < x.args.size(); ++i) {
              if (!same_value(x.args[i], y.args[i])) return false;
            }
            return same_children(x.children, y.children);
          },
          [&](const Action& x) {
            const auto& y = std::get<Action>(b.data);
            if (x.name != y.name || x.params.size() != y.params.size()) return false;
            for (std::size_t i = 0; i < x.params.size(); ++i) {
              if (!same_param(x.params[i], y.params[i])) return false;
            }
            return true;
          },
      },
      a.data);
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
