// nlbtc::run::dry_run: the real BehaviorTree.CPP 4.10 loader and nodes, with
// simulated actions and a simulated clock (see include/nlbtc/run.hpp).
#include "nlbtc/run.hpp"

#include <behaviortree_cpp/action_node.h>
#include <behaviortree_cpp/bt_factory.h>
#include <behaviortree_cpp/condition_node.h>
#include <behaviortree_cpp/decorator_node.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>

namespace nlbtc::run {

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::Success: return "SUCCESS";
    case Outcome::Failure: return "FAILURE";
    case Outcome::StillRunning: return "RUNNING";
    case Outcome::Error: return "ERROR";
  }
  return "ERROR";
}

std::string seconds_text(long long msec) {
  const bool negative = msec < 0;
  const long long magnitude = negative ? -msec : msec;
  std::string out = (negative ? "-" : "") + std::to_string(magnitude / 1000);
  if (const long long rest = magnitude % 1000; rest != 0) {
    char fraction[8];
    std::snprintf(fraction, sizeof fraction, ".%03lld", rest);
    std::string digits(fraction);
    while (digits.back() == '0') digits.pop_back();
    out += digits;
  }
  return out + "s";
}

namespace {

// The run stops with the tree still running: out of simulated time, steps or
// ticks. Thrown by the tick loop only, between ticks.
struct RunStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The run's shared state: the simulated clock, the step counter, the log.
class Simulation {
 public:
  Simulation(const DryRunOptions& options) : options_(options) {}

  long long now() const { return now_; }
  void advance_to(long long t) { now_ = std::max(now_, t); }
  // A waiting node asks to be ticked again at `t`; the loop moves the clock
  // to the earliest such moment after each tick.
  void wake_at(long long t) {
    if (!next_wake_ || t < *next_wake_) next_wake_ = t;
  }
  std::optional<long long> take_next_wake() {
    std::optional<long long> next = next_wake_;
    next_wake_.reset();
    return next;
  }

  // A new action or condition step: its number, or 0 once max_steps have run
  // (the node then holds still and the tick loop stops the run: an exception
  // thrown inside a tick would reach the loop wrapped as a node error).
  long long start_step() {
    if (steps_ >= options_.max_steps) {
      out_of_steps_ = true;
      return 0;
    }
    return ++steps_;
  }
  bool out_of_steps() const { return out_of_steps_; }
  long long steps() const { return steps_; }
  bool fails(long long step, const ActionSpec& spec) const {
    const auto& ids = options_.fail_ids;
    return std::find(options_.fail_at.begin(), options_.fail_at.end(), step) != options_.fail_at.end() ||
           std::find(ids.begin(), ids.end(), spec.node_id) != ids.end() ||
           std::find(ids.begin(), ids.end(), spec.lf_name) != ids.end();
  }

  void say(const std::string& text) {
    std::string line = "t=" + seconds_text(now_);
    line.resize(std::max<std::size_t>(line.size() + 1, 10), ' ');
    result.log.push_back(line + text);
  }

  const DryRunOptions& options() const { return options_; }
  DryRunResult result;

 private:
  const DryRunOptions& options_;
  long long now_ = 0;
  std::optional<long long> next_wake_;
  long long steps_ = 0;
  bool out_of_steps_ = false;
};

// "Find val=red buoy": the node ID and its attributes in the schema's port order.
std::string describe(const BT::TreeNode& node, const ActionSpec* spec) {
  std::string text = node.registrationName();
  const auto& ports = node.config().input_ports;
  const auto add = [&](const std::string& name) {
    if (const auto it = ports.find(name); it != ports.end()) text += " " + name + "=" + it->second;
  };
  if (spec != nullptr) {
    for (const PortSpec& port : spec->ports) add(port.name);
  } else {
    std::vector<std::string> names;
    for (const auto& [name, value] : ports) names.push_back(name);
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) add(name);
  }
  return text;
}

const char* status_text(BT::NodeStatus status) { return status == BT::NodeStatus::SUCCESS ? "SUCCESS" : "FAILURE"; }

// A schema action: RUNNING for options.action_msec of simulated time, then
// SUCCESS, or FAILURE when --fail / --fail-at names it.
class SimAction final : public BT::StatefulActionNode {
 public:
  SimAction(const std::string& name, const BT::NodeConfig& config, Simulation* sim, const ActionSpec* spec)
      : StatefulActionNode(name, config), sim_(*sim), spec_(*spec) {}

  BT::NodeStatus onStart() override {
    step_ = sim_.start_step();
    if (step_ == 0) return BT::NodeStatus::RUNNING;
    const std::string what = describe(*this, &spec_);
    sim_.result.trace.push_back(what);
    result_ = sim_.fails(step_, spec_) ? BT::NodeStatus::FAILURE : BT::NodeStatus::SUCCESS;
    done_at_ = sim_.now() + sim_.options().action_msec;
    sim_.say(std::to_string(step_) + ". " + what + " ...");
    return onRunning();
  }

  BT::NodeStatus onRunning() override {
    if (step_ == 0) return BT::NodeStatus::RUNNING;
    if (sim_.now() < done_at_) {
      sim_.wake_at(done_at_);
      return BT::NodeStatus::RUNNING;
    }
    sim_.say(std::to_string(step_) + ". " + spec_.node_id + " -> " + status_text(result_));
    return result_;
  }

  void onHalted() override {
    if (step_ != 0) sim_.say(std::to_string(step_) + ". " + spec_.node_id + " halted");
  }

 private:
  Simulation& sim_;
  const ActionSpec& spec_;
  long long step_ = 0;  // 0: not started, out of steps
  long long done_at_ = 0;
  BT::NodeStatus result_ = BT::NodeStatus::SUCCESS;
};

// A schema <Condition>: answers at once (BT.CPP conditions never run).
class SimCondition final : public BT::ConditionNode {
 public:
  SimCondition(const std::string& name, const BT::NodeConfig& config, Simulation* sim, const ActionSpec* spec)
      : ConditionNode(name, config), sim_(*sim), spec_(*spec) {}

  BT::NodeStatus tick() override {
    const long long step = sim_.start_step();
    if (step == 0) return BT::NodeStatus::FAILURE;  // out of steps: the run stops after this tick
    const std::string what = describe(*this, &spec_);
    sim_.result.trace.push_back(what);
    const BT::NodeStatus result = sim_.fails(step, spec_) ? BT::NodeStatus::FAILURE : BT::NodeStatus::SUCCESS;
    sim_.say(std::to_string(step) + ". " + what + " -> " + status_text(result));
    return result;
  }

 private:
  Simulation& sim_;
  const ActionSpec& spec_;
};

unsigned read_msec(const BT::TreeNode& node, const char* port) {
  unsigned msec = 0;
  if (auto found = node.getInput(port, msec); !found) {
    throw BT::RuntimeError(node.registrationName() + ": cannot read " + port + ": " + found.error());
  }
  return msec;
}

// BT.CPP's SleepNode (actions/sleep_node.cpp) on the simulated clock.
class SimSleep final : public BT::StatefulActionNode {
 public:
  SimSleep(const std::string& name, const BT::NodeConfig& config, Simulation* sim)
      : StatefulActionNode(name, config), sim_(*sim) {}
  static BT::PortsList providedPorts() { return {BT::InputPort<unsigned>("msec")}; }

  BT::NodeStatus onStart() override {
    const unsigned msec = read_msec(*this, "msec");
    sim_.result.trace.push_back("Sleep msec=" + std::to_string(msec));
    if (msec == 0) return BT::NodeStatus::SUCCESS;
    sim_.say("wait " + seconds_text(msec));
    until_ = sim_.now() + msec;
    return onRunning();
  }
  BT::NodeStatus onRunning() override {
    if (sim_.now() < until_) {
      sim_.wake_at(until_);
      return BT::NodeStatus::RUNNING;
    }
    sim_.say("waited");
    return BT::NodeStatus::SUCCESS;
  }
  void onHalted() override { sim_.say("wait halted"); }

 private:
  Simulation& sim_;
  long long until_ = 0;
};

// What the simulated Timeout and Delay share: the clock starts on the first
// tick after the node was idle, is read from `port`, and a completed child
// (or a halt) makes the node idle again.
class SimTimedDecorator : public BT::DecoratorNode {
 protected:
  SimTimedDecorator(const std::string& name, const BT::NodeConfig& config, Simulation* sim)
      : DecoratorNode(name, config), sim_(*sim) {}

  // True on the tick that starts the clock.
  bool start_once(const char* port) {
    if (started_) return false;
    msec_ = read_msec(*this, port);
    started_ = true;
    until_ = sim_.now() + msec_;
    setStatus(BT::NodeStatus::RUNNING);
    return true;
  }
  BT::NodeStatus tick_child() {
    const BT::NodeStatus status = child()->executeTick();
    if (BT::isStatusCompleted(status)) {
      started_ = false;
      resetChild();
    }
    return status;
  }
  void halt() override {
    started_ = false;
    DecoratorNode::halt();
  }

  Simulation& sim_;
  bool started_ = false;
  unsigned msec_ = 0;
  long long until_ = 0;
};

// BT.CPP's TimeoutNode (decorators/timeout_node.cpp) on the simulated clock:
// when the time is up while the child still runs, the child is halted and
// the node fails.
class SimTimeout final : public SimTimedDecorator {
 public:
  SimTimeout(const std::string& name, const BT::NodeConfig& config, Simulation* sim)
      : SimTimedDecorator(name, config, sim) {}
  static BT::PortsList providedPorts() { return {BT::InputPort<unsigned>("msec")}; }

  BT::NodeStatus tick() override {
    if (start_once("msec")) sim_.say("timeout " + seconds_text(msec_) + " starts");
    if (msec_ > 0 && sim_.now() >= until_ && child()->status() == BT::NodeStatus::RUNNING) {
      sim_.say("timeout " + seconds_text(msec_) + " is up: halting what runs");
      haltChild();
      started_ = false;
      return BT::NodeStatus::FAILURE;
    }
    const BT::NodeStatus status = tick_child();
    if (status == BT::NodeStatus::RUNNING && msec_ > 0) sim_.wake_at(until_);
    return status;
  }
};

// BT.CPP's DelayNode (decorators/delay_node.cpp) on the simulated clock.
class SimDelay final : public SimTimedDecorator {
 public:
  SimDelay(const std::string& name, const BT::NodeConfig& config, Simulation* sim)
      : SimTimedDecorator(name, config, sim) {}
  static BT::PortsList providedPorts() { return {BT::InputPort<unsigned>("delay_msec")}; }

  BT::NodeStatus tick() override {
    if (start_once("delay_msec")) sim_.say("delay " + seconds_text(msec_));
    if (sim_.now() < until_) {
      sim_.wake_at(until_);
      return BT::NodeStatus::RUNNING;
    }
    return tick_child();
  }
};

BT::PortsList ports_of(const ActionSpec& spec) {
  BT::PortsList ports;
  for (const PortSpec& port : spec.ports) {
    switch (port.type) {
      case PortType::Double: ports.insert(BT::InputPort<double>(port.name, port.description)); break;
      case PortType::Int: ports.insert(BT::InputPort<int>(port.name, port.description)); break;
      case PortType::String: ports.insert(BT::InputPort<std::string>(port.name, port.description)); break;
    }
  }
  return ports;
}

void register_nodes(BT::BehaviorTreeFactory& factory, const Schema& schema, Simulation& sim) {
  for (const ActionSpec& spec : schema.actions()) {
    if (spec.is_condition) {
      factory.registerNodeType<SimCondition>(spec.node_id, ports_of(spec), &sim, &spec);
    } else {
      factory.registerNodeType<SimAction>(spec.node_id, ports_of(spec), &sim, &spec);
    }
  }
  // The timer-driven built-ins, swapped for their simulated-clock twins.
  factory.registerNodeType<SimSleep>("nlbtc_SimSleep", &sim);
  factory.registerNodeType<SimTimeout>("nlbtc_SimTimeout", &sim);
  factory.registerNodeType<SimDelay>("nlbtc_SimDelay", &sim);
  factory.addSubstitutionRule("Sleep", std::string("nlbtc_SimSleep"));
  factory.addSubstitutionRule("Timeout", std::string("nlbtc_SimTimeout"));
  factory.addSubstitutionRule("Delay", std::string("nlbtc_SimDelay"));
}

// Ticks until the tree finishes; between ticks the clock jumps to the earliest
// wake-up a waiting node asked for. A tick that leaves the tree RUNNING with
// no such request (a Repeat handing back control between cycles, as BT.CPP
// does after a wake-up signal) is followed by another at the same moment.
void run_ticks(BT::Tree& tree, Simulation& sim) {
  constexpr long long kMaxTicks = 1'000'000;
  for (long long ticks = 1;; ++ticks) {
    const BT::NodeStatus status = tree.tickExactlyOnce();
    if (status == BT::NodeStatus::SUCCESS || status == BT::NodeStatus::FAILURE) {
      sim.result.outcome = status == BT::NodeStatus::SUCCESS ? Outcome::Success : Outcome::Failure;
      return;
    }
    if (sim.out_of_steps()) {
      throw RunStopped("stopped after " + std::to_string(sim.options().max_steps) + " steps: still running");
    }
    if (ticks == kMaxTicks) throw RunStopped("stopped after " + std::to_string(kMaxTicks) + " ticks");
    const std::optional<long long> next = sim.take_next_wake();
    if (!next) continue;
    if (*next > sim.options().max_msec) {
      sim.advance_to(sim.options().max_msec);
      throw RunStopped("still running after " + seconds_text(sim.options().max_msec) + ": halted");
    }
    sim.advance_to(*next);
  }
}

}  // namespace

DryRunResult dry_run(const std::string& xml, const Schema& schema, const DryRunOptions& options) {
  Simulation sim(options);
  try {
    BT::BehaviorTreeFactory factory;
    register_nodes(factory, schema, sim);
    BT::Tree tree = factory.createTreeFromText(xml);
    try {
      run_ticks(tree, sim);
    } catch (const RunStopped& stopped) {
      sim.say(stopped.what());
      tree.haltTree();
      sim.result.outcome = Outcome::StillRunning;
    }
  } catch (const std::exception& e) {
    sim.result.outcome = Outcome::Error;
    sim.result.error = e.what();
  }
  sim.result.end_msec = sim.now();
  if (sim.result.outcome != Outcome::Error) {
    sim.say(std::string("tree ") + to_string(sim.result.outcome) + " after " + std::to_string(sim.steps()) +
            (sim.steps() == 1 ? " step" : " steps"));
  }
  return std::move(sim.result);
}

}  // namespace nlbtc::run
