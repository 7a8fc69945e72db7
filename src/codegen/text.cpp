#include "nlbtc/codegen.hpp"
#include "values.hpp"

namespace nlbtc {

namespace {

using codegen_detail::prefixed;
using codegen_detail::number_text;

// "2 ft" in the LF's own syntax; "2" when no unit was given.
std::string number_with_unit(const ast::Number& number) {
  std::string out = number_text(number);
  if (!number.unit.empty()) out += " " + number.unit;
  return out;
}

std::string escaped_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
  return out;
}

std::string position_text(const SourcePosition& p) { return std::to_string(p.line) + prefixed(":", p.column); }

std::string range_text(const SourceRange& r) { return " @" + position_text(r.begin) + "-" + position_text(r.end); }

class AstPrinter {
 public:
  std::string print(const ast::Program& program, const std::string& source_name) {
    out_ = "Program " + source_name + "\n";
    for (const ast::Form& form : program.forms) {
      if (form.subtree_name) {
        line(1, "Subtree " + *form.subtree_name + range_text(form.range));
      } else {
        line(1, "Main" + range_text(form.range));
      }
      if (form.body) node(*form.body, 2);
    }
    return std::move(out_);
  }

 private:
  void line(int depth, const std::string& text) { codegen_detail::append_line(out_, depth, text); }

  void children(const std::vector<ast::NodePtr>& nodes, int depth) {
    for (const ast::NodePtr& child : nodes) {
      if (child) node(*child, depth);
    }
  }

  void node(const ast::Node& n, int depth) {
    const std::string where = range_text(n.range);
    if (const auto* seq = std::get_if<ast::Sequence>(&n.data)) {
      line(depth, "Sequence" + where);
      children(seq->children, depth + 1);
    } else if (const auto* fallback = std::get_if<ast::Fallback>(&n.data)) {
      line(depth, "Fallback" + where);
      children(fallback->children, depth + 1);
    } else if (const auto* repeat = std::get_if<ast::Repeat>(&n.data)) {
      line(depth, prefixed("Repeat ", repeat->count) + where);
      if (repeat->child) node(*repeat->child, depth + 1);
    } else if (const auto* retry = std::get_if<ast::Retry>(&n.data)) {
      line(depth, prefixed("Retry ", retry->count) + where);
      if (retry->child) node(*retry->child, depth + 1);
    } else if (const auto* call = std::get_if<ast::SubTreeCall>(&n.data)) {
      line(depth, "Run " + call->name + where);
    } else if (const auto* control = std::get_if<ast::Control>(&n.data)) {
      line(depth, "Control " + std::string(control->spec->keyword) + " (" + std::string(control->spec->v4_tag) + ")" +
                      where);
      const auto args = control->spec->arguments();
      for (std::size_t i = 0; i < control->args.size(); ++i) {
        const std::string name = i < args.size() ? std::string(args[i].v4_port) : prefixed("arg", static_cast<long long>(i));
        line(depth + 1, "Arg " + name + " = " + value(control->args[i]) + range_text(control->args[i].range));
      }
      children(control->children, depth + 1);
    } else {
      const auto& action = std::get<ast::Action>(n.data);
      line(depth, "Action " + action.name + where);
      for (const ast::Param& param : action.params) {
        line(depth + 1, "Param " + param.name + prefixed(" $", param.lambda_index) + " = " +
                            value(param.value) + origin(param) + range_text(param.range));
      }
    }
  }

  static std::string value(const ast::Value& v) {
    if (const auto* s = std::get_if<ast::String>(&v.data)) return "string " + escaped_string(s->text);
    if (const auto* n = std::get_if<ast::Number>(&v.data)) return "number " + number_with_unit(*n);
    return prefixed("placeholder s", std::get<ast::Placeholder>(v.data).index);
  }

  // After resolve_motion, what the parameter said when that differs from what
  // it became: "Param z $0 = number -2 m (given: down number 2 m)".
  static std::string origin(const ast::Param& param) {
    if (!param.origin) return {};
    const std::string given = value(param.origin->value);
    if (param.origin->name == param.name && given == value(param.value)) return {};
    return " (given: " + param.origin->name + " " + given + ")";
  }

  std::string out_;
};

class LfPrinter {
 public:
  std::string print(const ast::Program& program) {
    for (const ast::Form& form : program.forms) {
      if (form.subtree_name) {
        out_ += "( subtree " + *form.subtree_name + " ";
        if (form.body) node(*form.body);
        out_ += ")";
      } else if (form.body) {
        node(*form.body);
      }
      if (!out_.empty() && out_.back() == ' ') out_.pop_back();
      out_ += '\n';
    }
    return std::move(out_);
  }

 private:
  // Every token is followed by one space; the form's last one is trimmed.
  void children(const char* keyword, const std::vector<ast::NodePtr>& nodes) {
    out_ += std::string("( ") + keyword + " ";
    for (const ast::NodePtr& child : nodes) {
      if (child) node(*child);
    }
    out_ += ") ";
  }

  void decorator(const char* keyword, long long count, const ast::NodePtr& child) {
    out_ += std::string("( ") + keyword + prefixed(" ", count) + " ";
    if (child) node(*child);
    out_ += ") ";
  }

  void node(const ast::Node& n) {
    if (const auto* seq = std::get_if<ast::Sequence>(&n.data)) {
      children("seq", seq->children);
    } else if (const auto* fallback = std::get_if<ast::Fallback>(&n.data)) {
      children("fallback", fallback->children);
    } else if (const auto* repeat = std::get_if<ast::Repeat>(&n.data)) {
      decorator("repeat", repeat->count, repeat->child);
    } else if (const auto* retry = std::get_if<ast::Retry>(&n.data)) {
      decorator("retry", retry->count, retry->child);
    } else if (const auto* call = std::get_if<ast::SubTreeCall>(&n.data)) {
      out_ += "( run " + call->name + " ) ";
    } else if (const auto* control = std::get_if<ast::Control>(&n.data)) {
      out_ += "( " + std::string(control->spec->keyword) + " ";
      const auto args = control->spec->arguments();
      for (std::size_t i = 0; i < control->args.size(); ++i) {
        const bool duration = i < args.size() && args[i].kind == ArgKind::Duration;
        out_ += duration ? "( " + value(control->args[i]) + " ) " : value(control->args[i]) + " ";
      }
      for (const ast::NodePtr& child : control->children) {
        if (child) node(*child);
      }
      out_ += ") ";
    } else {
      const auto& action = std::get<ast::Action>(n.data);
      out_ += "( " + action.name + " ";
      for (const ast::Param& param : action.params) {
        // The LF is frame-independent: a resolved parameter prints what it said.
        const std::string& name = param.origin ? param.origin->name : param.name;
        const ast::Value& given = param.origin ? param.origin->value : param.value;
        out_ += "( " + name + prefixed(" lambda ( $", param.lambda_index) + " ( " + value(given) + " ) ) ) ";
      }
      out_ += ") ";
    }
  }

  static std::string value(const ast::Value& v) {
    if (const auto* s = std::get_if<ast::String>(&v.data)) return escaped_string(s->text);
    if (const auto* n = std::get_if<ast::Number>(&v.data)) return number_with_unit(*n);
    return prefixed("s", std::get<ast::Placeholder>(v.data).index);
  }

  std::string out_;
};

}  // namespace

std::string emit_ast(const ast::Program& program, const std::string& source_name) {
  return AstPrinter().print(program, source_name);
}

std::string emit_lf(const ast::Program& program) { return LfPrinter().print(program); }

}  // namespace nlbtc
