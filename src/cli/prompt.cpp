// The interactive prompt: stdin at a terminal is a conversation. Each command
// is compiled and answered at once with its plain-English read-back (`tree`
// shows its tree, one line per node; `xml` the XML); a bad one
// is explained without ending the session. Lines are edited and recalled with
// libedit; routines defined on one line ("patrol: ...") are known to the next.
#include <editline/readline.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <variant>
#include <vector>

#include "commands.hpp"
#include "nlbtc/ast.hpp"
#include "nlbtc/overloaded.hpp"
#include "nlbtc/text.hpp"

namespace nlbtc::cli {
namespace {

constexpr const char* kHelp =
    "Type a robot command and see the behavior tree it compiles to, for example\n"
    "  find the orange buoy, otherwise say \"no orange buoy\"\n"
    "  patrol: yaw 45 units then find the red buoy     (defines the routine patrol)\n"
    "  run patrol twice                                (calls it)\n"
    "Words the prompt itself understands:\n"
    "  help       this text\n"
    "  routines   the routines defined so far\n"
    "  tree       the behavior tree of the last answer, one line per node\n"
    "  xml        the BehaviorTree.CPP XML of the last answer\n"
    "  quit, exit leave (so does Ctrl-D)\n";

std::string value_text(const ast::Value& value) {
  return std::visit(overloaded{
                        [](const ast::Placeholder& p) { return "{s" + std::to_string(p.index) + "}"; },
                        [](const ast::Number& n) { return n.spelling; },
                        [](const ast::String& s) { return "\"" + printable(s.text) + "\""; },
                    },
                    value.data);
}

// One line per node, children two spaces in; a sequence of one node is just
// that node. Actions and ports by their BehaviorTree.CPP names, as in the XML.
void print_tree(const ast::Node& node, const Schema& schema, int depth, std::string& out) {
  const auto line = [&](const std::string& text) { out += std::string(2 * static_cast<std::size_t>(depth), ' ') + text + "\n"; };
  std::visit(overloaded{
                 [&](const ast::Sequence& s) {
                   if (s.children.size() == 1) return print_tree(*s.children.front(), schema, depth, out);
                   line("Sequence");
                   for (const ast::NodePtr& child : s.children) print_tree(*child, schema, depth + 1, out);
                 },
                 [&](const ast::Fallback& f) {
                   line("Fallback");
                   for (const ast::NodePtr& child : f.children) print_tree(*child, schema, depth + 1, out);
                 },
                 [&](const ast::Repeat& r) {
                   line("Repeat " + std::to_string(r.count) + " times");
                   print_tree(*r.child, schema, depth + 1, out);
                 },
                 [&](const ast::Retry& r) {
                   line("Retry up to " + std::to_string(r.count) + " times");
                   print_tree(*r.child, schema, depth + 1, out);
                 },
                 [&](const ast::SubTreeCall& call) { line("run " + call.name); },
                 [&](const ast::Control& control) {
                   line(std::string(control.spec->v4_tag));
                   for (const ast::NodePtr& child : control.children) print_tree(*child, schema, depth + 1, out);
                 },
                 [&](const ast::Action& action) {
                   const ActionSpec* spec = schema.find_by_lf_name(action.name);
                   std::string text = spec ? spec->node_id : action.name;
                   for (const ast::Param& param : action.params) {
                     const PortSpec* port = spec ? spec->find_port_by_lf_name(param.name) : nullptr;
                     text += " " + (port ? port->name : param.name) + "=" + value_text(param.value);
                   }
                   line(text);
                 },
             },
             node.data);
}

// The routines after the typed line compiled before: what is said about them
// now ("never run", or "no main tree" when the typed line failed) is not news,
// so only what is said about the typed line (line 1, and the notes that go
// with it) is shown -- everything, should an error lie elsewhere alone.
DiagnosticList about_typed_line(const DiagnosticList& diagnostics) {
  DiagnosticList typed;
  bool keep = false;
  for (const Diagnostic& d : diagnostics.all()) {
    if (d.severity != Severity::Note) keep = d.range.begin.line == 1;
    if (keep) typed.add(d);
  }
  return typed.has_errors() || !diagnostics.has_errors() ? typed : diagnostics;
}

struct Routine {
  std::string name;
  std::string line;  // the defining command, as typed
};

// What one session remembers between lines.
class Session {
 public:
  Session(const Compiler& compiler, std::ostream& out) : compiler_(compiler), out_(out) {}

  // Handles one typed line; false once the user asked to leave.
  bool handle(const std::string& line) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) return true;
    const std::string word = line.substr(first, line.find_last_not_of(" \t") + 1 - first);
    if (word == "quit" || word == "exit") return false;
    if (word == "help" || word == "?") {
      out_ << kHelp;
    } else if (word == "routines") {
      if (routines_.empty()) out_ << "no routines yet (define one with \"name: command\")\n";
      for (const Routine& routine : routines_) out_ << printable(routine.line) << "\n";
    } else if (word == "tree") {
      out_ << (last_tree_.empty() ? "nothing compiled yet\n" : last_tree_);
    } else if (word == "xml") {
      out_ << (last_xml_.empty() ? "nothing compiled yet\n" : last_xml_);
    } else {
      compile(line);
    }
    out_ << std::flush;
    return true;
  }

 private:
  void compile(const std::string& line) {
    // A definition is checked by calling it, so the mission has a main tree;
    // a redefinition replaces the routine of that name.
    const std::optional<std::string> label = text::anonymize(line).utterance.label;
    std::string mission = line + "\n";
    if (label) mission += "do " + *label + "\n";
    for (const Routine& routine : routines_) {
      if (routine.name != label) mission += routine.line + "\n";
    }
    const CompileResult result = compiler_.compile_text(mission, "<prompt>");
    std::cerr << render_all(about_typed_line(result.diagnostics)) << std::flush;
    if (!result.ok() || !result.program) return;
    // The typed line is line 1 of the mission, so its form is the first.
    const ast::Form& form = result.program->forms.front();
    std::string tree;
    if (form.body) print_tree(*form.body, compiler_.schema(), label ? 1 : 0, tree);
    if (label) {
      std::erase_if(routines_, [&](const Routine& r) { return r.name == *label; });
      routines_.push_back({*label, line});
      tree = printable(*label) + ":\n" + tree;
    }
    last_tree_ = tree;
    last_xml_ = result.xml;
    out_ << read_back(result.text, label);
  }

  // The plain-English read-back (emit_text) of what was typed: the main
  // trees' part for a command, the routine's part for a definition (the
  // other routines of the session are not news).
  static std::string read_back(const std::string& text, const std::optional<std::string>& label) {
    std::size_t begin = 0;
    if (label) {
      const std::string heading = "routine " + *label + ":\n";
      begin = text.rfind(text.starts_with(heading) ? heading : "\n" + heading);
      if (begin == std::string::npos) return text;
      if (text[begin] == '\n') ++begin;
    }
    const std::size_t end = std::min(text.find("\n\n", begin), text.size());
    std::string out;
    for (std::size_t at = begin; at < end;) {
      const std::size_t stop = std::min(text.find('\n', at), end);
      out += printable(std::string_view(text).substr(at, stop - at)) + "\n";
      at = stop + 1;
    }
    return out;
  }

  const Compiler& compiler_;
  std::ostream& out_;
  std::vector<Routine> routines_;
  std::string last_tree_;
  std::string last_xml_;
};

}  // namespace

int run_prompt(const Compiler& compiler, bool terminal) {
  Session session(compiler, std::cout);
  std::cerr << "nlbtc: type a command, or help (Ctrl-D or quit to leave)\n";
  if (!terminal) {
    // Scripts and tests: the same conversation, one line at a time, without
    // line editing or prompts.
    std::string line;
    while (std::getline(std::cin, line) && session.handle(line)) {
    }
    return kExitOk;
  }
  using_history();
  while (true) {
    const std::unique_ptr<char, decltype(&std::free)> typed(readline("nlbtc> "), &std::free);
    if (!typed) {
      std::cout << "\n";
      break;
    }
    const std::string line = typed.get();
    if (line.find_first_not_of(" \t") != std::string::npos) add_history(typed.get());
    if (!session.handle(line)) break;
  }
  clear_history();
  return kExitOk;
}

}  // namespace nlbtc::cli
