#include <tinyxml2.h>

#include <deque>
#include <map>
#include <set>
#include <variant>

#include "nlbtc/codegen.hpp"
#include "nlbtc/overloaded.hpp"
#include "values.hpp"

namespace nlbtc {

namespace {

using codegen_detail::prefixed;
using codegen_detail::leaf_attributes;
using codegen_detail::node_id_of;

// tinyxml2 indents with four spaces; the project's XML uses two.
class TwoSpacePrinter : public tinyxml2::XMLPrinter {
 public:
  TwoSpacePrinter() : tinyxml2::XMLPrinter(nullptr, false, 0) {}

 protected:
  void PrintSpace(int depth) override {
    for (int i = 0; i < depth; ++i) Write("  ", 2);
  }
};

class XmlWriter {
 public:
  XmlWriter(const Schema& schema, const XmlOptions& options) : schema_(schema), options_(options) {}

  std::string write(const ast::Program& program) {
    const std::vector<std::string> main_ids = main_tree_ids(program);
    std::size_t tree_count = main_ids.size() > 1 ? main_ids.size() + 1 : main_ids.size();
    for (const ast::Form& form : program.forms) tree_count += form.subtree_name ? 1 : 0;
    const bool has_main = !main_ids.empty();

    out_.PushDeclaration("xml version=\"1.0\" encoding=\"UTF-8\"");
    out_.OpenElement("root");
    out_.PushAttribute("BTCPP_format", v3() ? "3" : "4");
    if (has_main && (v3() || tree_count > 1)) out_.PushAttribute("main_tree_to_execute", "MainTree");

    if (main_ids.size() > 1) {
      out_.OpenElement("BehaviorTree");
      out_.PushAttribute("ID", "MainTree");
      out_.OpenElement("Sequence");
      for (const std::string& id : main_ids) write_subtree_call(id);
      out_.CloseElement();
      out_.CloseElement();
    }
    std::size_t main_index = 0;
    for (const ast::Form& form : program.forms) {
      if (form.subtree_name) continue;
      write_tree(main_ids[main_index++], form);
    }
    for (const ast::Form& form : program.forms) {
      if (form.subtree_name) write_tree(*form.subtree_name, form);
    }
    if (options_.include_nodes_model) write_nodes_model();
    out_.CloseElement();
    return std::string(out_.CStr(), out_.CStrSize() - 1);
  }

 private:
  bool v3() const { return options_.format == XmlFormat::V3; }

  void write_tree(const std::string& id, const ast::Form& form) {
    out_.OpenElement("BehaviorTree");
    out_.PushAttribute("ID", id.c_str());
    if (form.body) write_node(*form.body);
    out_.CloseElement();
  }

  void write_subtree_call(const std::string& id) {
    out_.OpenElement("SubTree");
    out_.PushAttribute("ID", id.c_str());
    if (v3()) {
      out_.PushAttribute("__shared_blackboard", "true");
    } else {
      out_.PushAttribute("_autoremap", "true");
    }
    out_.CloseElement();
  }

  void write_children(const char* tag, const std::vector<ast::NodePtr>& children) {
    out_.OpenElement(tag);
    for (const ast::NodePtr& child : children) {
      if (child) write_node(*child);
    }
    out_.CloseElement();
  }

  void write_decorator(const char* tag, const char* count_port, long long count, const ast::NodePtr& child) {
    out_.OpenElement(tag);
    out_.PushAttribute(count_port, std::to_string(count).c_str());
    if (child) write_node(*child);
    out_.CloseElement();
  }

  void write_node(const ast::Node& node) {
    std::visit(overloaded{
                   [&](const ast::Sequence& seq) { write_children("Sequence", seq.children); },
                   [&](const ast::Fallback& fallback) { write_children("Fallback", fallback.children); },
                   [&](const ast::Repeat& repeat) {
                     write_decorator("Repeat", "num_cycles", repeat.count, repeat.child);
                   },
                   [&](const ast::Retry& retry) {
                     write_decorator("RetryUntilSuccessful", "num_attempts", retry.count, retry.child);
                   },
                   [&](const ast::SubTreeCall& call) { write_subtree_call(call.name); },
                   [&](const ast::Action& action) { write_action(action); },
                   [&](const ast::Control& control) { write_control(control); },
               },
               node.data);
  }

  // A node v3 lacks is written with its v4 tag: check_xml_format reports it
  // first on every compile path.
  void write_control(const ast::Control& control) {
    const std::string_view tag = v3() && !control.spec->v3_tag.empty() ? control.spec->v3_tag : control.spec->v4_tag;
    // XMLPrinter keeps the name pointer until CloseElement: hand it one that lives as long as the writer.
    out_.OpenElement(tag_names_.emplace_back(tag).c_str());
    for (const auto& attribute : codegen_detail::control_attributes(control, v3())) {
      out_.PushAttribute(std::string(attribute.port).c_str(), attribute.value.c_str());
    }
    for (const ast::NodePtr& child : control.children) {
      if (child) write_node(*child);
    }
    if (control.spec->adds_implicit_last_child(control.children.size())) {
      out_.OpenElement(tag_names_.emplace_back(control.spec->implicit_last_child).c_str());
      out_.CloseElement();
    }
    out_.CloseElement();
  }

  void write_action(const ast::Action& action) {
    const ActionSpec* spec = schema_.find_by_lf_name(action.name);
    if (spec != nullptr) used_.insert(spec);
    const std::string id = node_id_of(action, spec);
    if (v3()) {
      out_.OpenElement(spec != nullptr && spec->is_condition ? "Condition" : "Action");
      out_.PushAttribute("ID", id.c_str());
    } else {
      out_.OpenElement(id.c_str());
    }
    for (const auto& attribute : leaf_attributes(action, spec)) {
      out_.PushAttribute(attribute.name.c_str(), attribute.value.c_str());
    }
    out_.CloseElement();
  }

  // Schema order, so the model does not depend on which action came first.
  void write_nodes_model() {
    out_.OpenElement("TreeNodesModel");
    for (const ActionSpec& action : schema_.actions()) {
      if (!used_.contains(&action)) continue;
      out_.OpenElement(action.is_condition ? "Condition" : "Action");
      out_.PushAttribute("ID", action.node_id.c_str());
      for (const PortSpec& port : action.ports) {
        out_.OpenElement("input_port");
        out_.PushAttribute("name", port.name.c_str());
        out_.PushAttribute("type", to_string(port.type));
        if (port.default_value) out_.PushAttribute("default", port.default_value->c_str());
        if (!port.description.empty()) out_.PushText(port.description.c_str());
        out_.CloseElement();
      }
      out_.CloseElement();
    }
    out_.CloseElement();
  }

  const Schema& schema_;
  const XmlOptions& options_;
  TwoSpacePrinter out_;
  std::set<const ActionSpec*> used_;
  std::deque<std::string> tag_names_;  // stable addresses (see write_control)
};

}  // namespace

std::vector<std::string> main_tree_ids(const ast::Program& program) {
  std::vector<const ast::Form*> mains;
  for (const ast::Form& form : program.forms) {
    if (!form.subtree_name) mains.push_back(&form);
  }
  if (mains.size() == 1) return {"MainTree"};
  std::map<int, int> forms_per_line;
  for (const ast::Form* form : mains) ++forms_per_line[form->range.begin.line];
  std::vector<std::string> ids;
  for (const ast::Form* form : mains) {
    const SourcePosition& at = form->range.begin;
    std::string id = prefixed("Line", at.line);
    if (forms_per_line[at.line] > 1) id += prefixed("_", at.column);
    ids.push_back(std::move(id));
  }
  return ids;
}

namespace {

void check_node_format(const ast::Node& node, XmlFormat format, DiagnosticList& diagnostics) {
  std::visit(overloaded{
                 [&](const ast::Sequence& seq) {
                   for (const ast::NodePtr& child : seq.children) {
                     if (child) check_node_format(*child, format, diagnostics);
                   }
                 },
                 [&](const ast::Fallback& fallback) {
                   for (const ast::NodePtr& child : fallback.children) {
                     if (child) check_node_format(*child, format, diagnostics);
                   }
                 },
                 [&](const ast::Repeat& repeat) {
                   if (repeat.child) check_node_format(*repeat.child, format, diagnostics);
                 },
                 [&](const ast::Retry& retry) {
                   if (retry.child) check_node_format(*retry.child, format, diagnostics);
                 },
                 [](const ast::SubTreeCall&) {},
                 [](const ast::Action&) {},
                 [&](const ast::Control& control) {
                   if (format == XmlFormat::V3 && control.spec->v3_tag.empty()) {
                     diagnostics.error(node.range, "--format v3: BehaviorTree.CPP 3.8 has no " +
                                                       std::string(control.spec->v4_tag) + " node (for \"" +
                                                       std::string(control.spec->keyword) +
                                                       "\"); write BT.CPP 4 XML (--format v4) instead");
                   }
                   for (const ast::NodePtr& child : control.children) {
                     if (child) check_node_format(*child, format, diagnostics);
                   }
                 },
             },
             node.data);
}

}  // namespace

void check_xml_format(const ast::Program& program, XmlFormat format, DiagnosticList& diagnostics) {
  for (const ast::Form& form : program.forms) {
    if (form.body) check_node_format(*form.body, format, diagnostics);
  }
}

std::string emit_xml(const ast::Program& program, const Schema& schema, const XmlOptions& options) {
  return XmlWriter(schema, options).write(program);
}

}  // namespace nlbtc
