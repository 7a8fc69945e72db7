// Dry run in the real BehaviorTree.CPP 4.10 (built only where find_package
// found it; NLBTC_HAVE_BTCPP): loads XML nlbtc wrote with BT.CPP's own
// factory and loader, registers a simulated node for every schema action
// (and condition), and ticks the tree on a simulated clock, so a 30-second
// timeout takes no time. This header names no BT.CPP type.
//
// How time is simulated: an action takes `action_msec` of simulated time (it
// returns RUNNING until then); a condition answers at once. BT.CPP's Timeout,
// Delay and Sleep wait on a real-time timer thread, so they are replaced,
// through the factory's own substitution rules (the mechanism BT.CPP offers
// for testing), by nodes that keep their ports and their tick-by-tick
// semantics but read the simulated clock. Every other node is BT.CPP's own.
// The tick loop calls Tree::tickExactlyOnce() and then moves the clock to the
// earliest moment a waiting node asked to be woken at.
#pragma once

#include <string>
#include <vector>

#include "nlbtc/schema.hpp"

namespace nlbtc::run {

struct DryRunOptions {
  // Actions that always fail: a node ID ("Find") or an LF action name ("find").
  std::vector<std::string> fail_ids = {};
  // Steps that fail: the N-th action or condition started (1-based), counted over the whole run.
  std::vector<int> fail_at = {};
  long long action_msec = 1000;     // simulated time one action takes
  long long max_msec = 3'600'000;   // simulated time after which a still-running tree is halted
  long long max_steps = 100'000;    // actions and conditions, a guard against zero-time loops
};

enum class Outcome { Success, Failure, StillRunning, Error };
const char* to_string(Outcome outcome);  // "SUCCESS", "FAILURE", "RUNNING", "ERROR"

struct DryRunResult {
  Outcome outcome = Outcome::Error;
  std::string error;               // Outcome::Error: what BT.CPP or the run reported
  long long end_msec = 0;          // simulated time when the run ended
  // What the robot would do, one line per event, in order:
  //   "t=0s      1. Find val=red buoy ..."  "t=1s      1. Find -> SUCCESS"  "t=1s      wait 5s" ...
  std::vector<std::string> log;
  // One entry per action/condition started and per Sleep, in order, in the
  // mock ticker's form (tests/codegen/btcpp_rules.hpp): the node ID, then
  // " port=value" per attribute in the schema's port order: "Move x=2.5", "Sleep msec=5000".
  std::vector<std::string> trace;
};

// Loads `xml` (v4; v3 where BT.CPP 4.10 reads it) and runs it to completion.
// Load errors (unknown node, bad port, malformed XML) are an Outcome::Error
// with BT.CPP's message, never an exception.
DryRunResult dry_run(const std::string& xml, const Schema& schema, const DryRunOptions& options = {});

// "1.5s", "90s", "0s": simulated milliseconds as seconds, shortest form.
std::string seconds_text(long long msec);

}  // namespace nlbtc::run
