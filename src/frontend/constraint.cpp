// The decoder's constraint. Syntax comes from the Bison automaton (an
// LfPrefixState per hypothesis, stepped through the parser's own tables); this
// file only adds what the grammar cannot know: the schema's names and types and
// the values this utterance actually holds. Each hypothesis carries both as its
// nn::Constraint::State, advanced by one token per step and copied when beam
// search branches, so no step re-reads the prefix.
#include <algorithm>
#include <charconv>
#include <optional>

#include "nlbtc/frontend.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/parser.hpp"

namespace nlbtc::frontend {
namespace {

// The port an LF parameter name sets on `action`: a port's own LF name, or a
// direction name (forward, down, turn_left, ...) standing for the port on its
// axis, whose value is that port's number. Both spellings of an axis give the
// same port, so once "forward" is written "x" counts as used, as sema wants.
const PortSpec* port_of_param(const ActionSpec& action, const std::string& lf_name) {
  if (const PortSpec* port = action.find_port_by_lf_name(lf_name)) return port;
  if (const Direction* direction = action.find_direction_param(lf_name)) return action.find_port_on_axis(direction->axis);
  return nullptr;
}

enum class FrameKind { Open, Control, Decorator, Run, SubTree, Action, Param, LambdaBody, Value };

struct Frame {
  FrameKind kind = FrameKind::Open;
  const ActionSpec* action = nullptr;  // Action frames
  std::vector<const PortSpec*> used_ports;
  const PortSpec* port = nullptr;      // Param frames
  int lambda_index = -1;               // LambdaBody frames
  int children = 0;                    // Control and Decorator frames
  bool count_seen = false;             // Decorator frames
  bool is_sequence = false;            // Control frames: seq rather than fallback
  bool unknown = false;                // an action or parameter outside the schema
};

// What the prefix has built so far, read token by token. The prefix is already
// known to be grammatical, so this only records where the decoder stands.
struct PrefixContext {
  std::vector<Frame> stack;
  std::vector<bool> value_used;
  std::vector<bool> count_used;
  bool finished = false;  // a whole top-level form has been closed

  void read(std::string_view token, Terminal terminal, const Schema& schema, const DecodeContext& context) {
    if (terminal == Terminal::LParen) {
      FrameKind kind = FrameKind::Open;
      if (!stack.empty() && stack.back().kind == FrameKind::Param) kind = FrameKind::LambdaBody;
      else if (!stack.empty() && stack.back().kind == FrameKind::LambdaBody) kind = FrameKind::Value;
      Frame frame;
      frame.kind = kind;
      stack.push_back(std::move(frame));
      return;
    }
    if (terminal == Terminal::RParen) {
      if (stack.empty()) return;
      stack.pop_back();
      if (stack.empty()) {
        finished = true;
      } else if (stack.back().kind == FrameKind::Control || stack.back().kind == FrameKind::Decorator) {
        ++stack.back().children;
      }
      return;
    }
    if (stack.empty()) return;
    Frame& top = stack.back();
    if (top.kind == FrameKind::Open) {
      if (terminal == Terminal::Seq || terminal == Terminal::Fallback) {
        top.kind = FrameKind::Control;
        top.is_sequence = terminal == Terminal::Seq;
      }
      else if (terminal == Terminal::Repeat || terminal == Terminal::Retry) top.kind = FrameKind::Decorator;
      else if (terminal == Terminal::Run) top.kind = FrameKind::Run;
      else if (terminal == Terminal::SubTree) top.kind = FrameKind::SubTree;
      else if (stack.size() >= 2 && stack[stack.size() - 2].kind == FrameKind::Action) {
        Frame& action = stack[stack.size() - 2];
        top.kind = FrameKind::Param;
        top.port = action.action ? port_of_param(*action.action, std::string(token)) : nullptr;
        top.unknown = top.port == nullptr;
        if (top.port) action.used_ports.push_back(top.port);
      } else {
        top.kind = FrameKind::Action;
        top.action = schema.find_by_lf_name(std::string(token));
        top.unknown = top.action == nullptr;
      }
      return;
    }
    if (top.kind == FrameKind::LambdaBody) {
      if (const auto k = lf::parse_lambda_var(token)) {
        top.lambda_index = *k;
        if (*k >= 0 && static_cast<std::size_t>(*k) < value_used.size()) value_used[static_cast<std::size_t>(*k)] = true;
      }
      return;
    }
    if (top.kind == FrameKind::Decorator && !top.count_seen) {
      top.count_seen = true;
      long long count = 0;
      const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), count);
      if (ec == std::errc() && end == token.data() + token.size()) {
        for (std::size_t i = 0; i < context.counts.size(); ++i) {
          if (!count_used[i] && context.counts[i] == count) {
            count_used[i] = true;
            break;
          }
        }
      }
    }
  }

  const Frame* parent_of_top() const { return stack.size() >= 2 ? &stack[stack.size() - 2] : nullptr; }
};

bool port_takes_number(const PortSpec& port) { return port.type != PortType::String; }

class GrammarConstraint final : public nn::Constraint {
 public:
  GrammarConstraint(const nn::Vocabulary& vocabulary, const Schema& schema, DecodeContext context)
      : vocabulary_(vocabulary), schema_(schema), context_(std::move(context)) {
    terminals_.reserve(static_cast<std::size_t>(vocabulary.size()));
    for (int id = 0; id < vocabulary.size(); ++id) terminals_.push_back(classify_lf_token(vocabulary.token(id)));
  }

  // Where one hypothesis stands: the parser state and what the prefix built.
  struct Hypothesis final : State {
    LfPrefixState syntax;
    PrefixContext where;
    std::unique_ptr<State> clone() const override { return std::make_unique<Hypothesis>(*this); }
  };

  std::unique_ptr<State> start() const override {
    auto state = std::make_unique<Hypothesis>();
    state->where.value_used.assign(context_.value_is_number.size(), false);
    state->where.count_used.assign(context_.counts.size(), false);
    return state;
  }

  void advance(State& state, int id) const override {
    auto& hypothesis = static_cast<Hypothesis&>(state);
    const std::string& token = vocabulary_.token(id);
    hypothesis.syntax.push(token);
    // Nothing follows a non-viable prefix, so what it built no longer matters.
    if (hypothesis.syntax.viable()) hypothesis.where.read(token, terminal_of(id), schema_, context_);
  }

  void allow(const State& state, std::vector<std::uint8_t>& allowed) const override {
    const auto& hypothesis = static_cast<const Hypothesis&>(state);
    if (!hypothesis.syntax.viable()) return;
    const PrefixContext& where = hypothesis.where;
    if (where.finished) {  // the model writes one form per command
      const bool all_values_used = std::all_of(where.value_used.begin(), where.value_used.end(), [](bool b) { return b; });
      if (all_values_used) allowed[nn::Vocabulary::kEnd] = 1;
      return;
    }
    for (int id = 0; id < vocabulary_.size(); ++id) {
      const Terminal terminal = terminal_of(id);
      if (terminal == Terminal::Invalid || terminal == Terminal::EndOfInput || !hypothesis.syntax.expects(terminal)) continue;
      if (permits(terminal, vocabulary_.token(id), where)) allowed[static_cast<std::size_t>(id)] = 1;
    }
  }

 private:
  bool permits(Terminal terminal, const std::string& token, const PrefixContext& where) const {
    const Frame* top = where.stack.empty() ? nullptr : &where.stack.back();
    const Frame* parent = where.parent_of_top();
    const bool in_action_slot = top && top->kind == FrameKind::Open && !(parent && parent->kind == FrameKind::Action);
    switch (terminal) {
      case Terminal::LParen:
        if (top && top->kind == FrameKind::Action) return top->action && has_unused_port(*top);
        return true;
      case Terminal::RParen:
        if (!top) return false;
        if (top->kind == FrameKind::Action) return top->action && action_complete(*top);
        if (top->kind == FrameKind::Control) return top->children > 0;
        return true;
      case Terminal::Seq:
        // A sequence directly inside a sequence changes nothing but lets a
        // weak hypothesis nest forever; the root and decorated or fallback
        // children are where a sequence means something.
        return in_action_slot && !(parent && parent->kind == FrameKind::Control && parent->is_sequence);
      case Terminal::Fallback:
        return in_action_slot;
      case Terminal::Repeat:
      case Terminal::Retry:
        return in_action_slot && std::find(where.count_used.begin(), where.count_used.end(), false) != where.count_used.end();
      case Terminal::Run:
        return in_action_slot && context_.routines > 0;
      case Terminal::SubTree:
        return false;  // routines come from labelled lines, never from the model
      case Terminal::Identifier: {
        if (!top) return false;
        if (top->kind == FrameKind::Run) {
          const auto k = lf::parse_routine(token);
          return k && *k < context_.routines;
        }
        if (top->kind != FrameKind::Open) return false;
        if (parent && parent->kind == FrameKind::Action) {
          const PortSpec* port = parent->action ? port_of_param(*parent->action, token) : nullptr;
          return port && std::find(parent->used_ports.begin(), parent->used_ports.end(), port) == parent->used_ports.end();
        }
        return schema_.find_by_lf_name(token) != nullptr;
      }
      case Terminal::LambdaVar: {
        const auto k = lf::parse_lambda_var(token);
        if (!k || *k < 0 || static_cast<std::size_t>(*k) >= where.value_used.size() || where.value_used[static_cast<std::size_t>(*k)]) {
          return false;
        }
        if (!parent || parent->kind != FrameKind::Param) return false;
        const Frame& param = *parent;
        if (!context_.value_types_known || !param.port) return true;
        const auto value = static_cast<std::size_t>(*k);
        if (port_takes_number(*param.port)) return context_.value_is_number[value];
        return value >= context_.value_is_measurement.size() || !context_.value_is_measurement[value];
      }
      case Terminal::Placeholder: {
        const auto k = lf::parse_placeholder(token);
        return k && parent && parent->kind == FrameKind::LambdaBody && *k == parent->lambda_index;
      }
      case Terminal::Integer: {
        if (!top || top->kind != FrameKind::Decorator || top->count_seen) return false;
        long long count = 0;
        const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), count);
        if (ec != std::errc() || end != token.data() + token.size()) return false;
        for (std::size_t i = 0; i < context_.counts.size(); ++i) {
          if (!where.count_used[i] && context_.counts[i] == count) return true;
        }
        return false;
      }
      case Terminal::Lambda:
        return true;
      default:
        return false;  // literal values never come from the model: they are bound from the utterance
    }
  }

  static bool has_unused_port(const Frame& action) { return action.used_ports.size() < action.action->ports.size(); }

  bool action_complete(const Frame& action) const {
    const ActionSpec& spec = *action.action;
    if (static_cast<int>(action.used_ports.size()) < spec.min_params) return false;
    for (const PortSpec& port : spec.ports) {
      const bool used = std::find(action.used_ports.begin(), action.used_ports.end(), &port) != action.used_ports.end();
      if (port.required && !port.default_value && !used) return false;
    }
    return true;
  }

  Terminal terminal_of(int id) const { return terminals_[static_cast<std::size_t>(id)]; }

  const nn::Vocabulary& vocabulary_;
  const Schema& schema_;
  DecodeContext context_;
  std::vector<Terminal> terminals_;  // of each output id
};

}  // namespace

std::shared_ptr<const nn::Constraint> make_constraint(const nn::Vocabulary& target_vocabulary, const Schema& schema,
                                                      const DecodeContext& context) {
  return std::make_shared<GrammarConstraint>(target_vocabulary, schema, context);
}

}  // namespace nlbtc::frontend
