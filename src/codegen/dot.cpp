#include "nlbtc/codegen.hpp"

#include <variant>

#include "nlbtc/overloaded.hpp"
#include "values.hpp"

namespace nlbtc {

namespace {

using codegen_detail::prefixed;
using codegen_detail::leaf_attributes;
using codegen_detail::node_id_of;

std::string dot_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

// Node ids are n0, n1, ... in pre-order over the forms, so the same program
// always gives the same graph text.
class DotWriter {
 public:
  explicit DotWriter(const Schema& schema) : schema_(schema) {}

  std::string write(const ast::Program& program) {
    out_ = "digraph nlbtc {\n  node [fontname=\"Helvetica\"];\n";
    const std::vector<std::string> main_ids = main_tree_ids(program);
    std::size_t main_index = 0;
    for (const ast::Form& form : program.forms) {
      const std::string tree = form.subtree_name ? *form.subtree_name : main_ids[main_index++];
      const std::string root = emit("BehaviorTree\\n" + dot_escaped(tree), "doubleoctagon");
      tree_roots_.emplace_back(tree, root);
      if (form.body) edge(root, node(*form.body));
    }
    for (const auto& [caller, tree] : calls_) {
      for (const auto& [name, root] : tree_roots_) {
        if (name == tree) out_ += "  " + caller + " -> " + root + " [style=dashed];\n";
      }
    }
    out_ += "}\n";
    return std::move(out_);
  }

 private:
  std::string emit(const std::string& label, const char* shape) {
    const std::string id = prefixed("n", next_id_++);
    out_ += "  " + id + " [label=\"" + label + "\", shape=" + shape + "];\n";
    return id;
  }

  void edge(const std::string& from, const std::string& to) { out_ += "  " + from + " -> " + to + ";\n"; }

  std::string control(const char* label, const std::vector<ast::NodePtr>& children) {
    const std::string id = emit(label, "box");
    for (const ast::NodePtr& child : children) {
      if (child) edge(id, node(*child));
    }
    return id;
  }

  std::string decorator(const std::string& label, const ast::NodePtr& child) {
    const std::string id = emit(label, "hexagon");
    if (child) edge(id, node(*child));
    return id;
  }

  std::string node(const ast::Node& n) {
    return std::visit(
        overloaded{
            [&](const ast::Sequence& seq) { return control("Sequence", seq.children); },
            [&](const ast::Fallback& fallback) { return control("Fallback", fallback.children); },
            [&](const ast::Repeat& repeat) {
              return decorator(prefixed("Repeat\\nnum_cycles=", repeat.count), repeat.child);
            },
            [&](const ast::Retry& retry) {
              return decorator(prefixed("RetryUntilSuccessful\\nnum_attempts=", retry.count), retry.child);
            },
            [&](const ast::SubTreeCall& call) {
              const std::string id = emit("SubTree\\n" + dot_escaped(call.name), "component");
              calls_.emplace_back(id, call.name);
              return id;
            },
            [&](const ast::Action& action) {
              const ActionSpec* spec = schema_.find_by_lf_name(action.name);
              std::string label = dot_escaped(node_id_of(action, spec));
              for (const auto& attribute : leaf_attributes(action, spec)) {
                label += "\\n" + dot_escaped(attribute.name) + "=" + dot_escaped(attribute.value);
              }
              return emit(label, "ellipse");
            },
            [&](const ast::Control& control) {
              std::string label(control.spec->v4_tag);
              for (const auto& attribute : codegen_detail::control_attributes(control, false)) {
                label += "\\n" + std::string(attribute.port) + "=" + dot_escaped(attribute.value);
              }
              // Shape by kind, as for the built-ins: lists boxes, one child hexagons, leaves ellipses.
              const char* shape = control.spec->max_children == 0 ? "ellipse"
                                  : control.spec->max_children == 1 ? "hexagon" : "box";
              const std::string id = emit(label, shape);
              for (const ast::NodePtr& child : control.children) {
                if (child) edge(id, node(*child));
              }
              if (control.spec->adds_implicit_last_child(control.children.size())) {
                edge(id, emit(std::string(control.spec->implicit_last_child), "ellipse"));
              }
              return id;
            },
        },
        n.data);
  }

  const Schema& schema_;
  std::string out_;
  int next_id_ = 0;
  std::vector<std::pair<std::string, std::string>> tree_roots_;
  std::vector<std::pair<std::string, std::string>> calls_;
};

}  // namespace

std::string emit_dot(const ast::Program& program, const Schema& schema) { return DotWriter(schema).write(program); }

}  // namespace nlbtc
