// A stand-in for BehaviorTree.CPP 4.10, which Debian does not package: the
// loader rules of /work/shared/design/BTCPP-NOTES.md checked over emitted XML,
// and a mock "tick" that runs the tree with scripted leaf results.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace nlbtc::testing {

struct RuleOptions {
  // "4": compact leaves <Move x=".."/>; "3": explicit <Action ID="Move" ../>.
  std::string format = "4";
  bool require_nodes_model = true;
};

// Every rule the XML breaks, one message each; empty when BT.CPP would load it.
std::vector<std::string> check_btcpp_rules(const std::string& xml, const RuleOptions& options = {});

struct MockBehaviour {
  // Node ID -> how many of its ticks fail before it succeeds; -1 = always fails.
  // IDs not listed always succeed.
  std::map<std::string, int> failures;
};

struct TickResult {
  bool success = false;
  // One entry per leaf tick, in order: the node ID, then " name=value" for each
  // attribute in document order, e.g. "Move x=2.5" or "Say words={s0}".
  std::vector<std::string> ticks;
  std::string error;  // non-empty when the tree could not be run
};

// Ticks the tree named by main_tree_to_execute (or the only tree) once to
// completion with Sequence, Fallback, Repeat, RetryUntilSuccessful, SubTree and
// the control nodes of issue 11 (leaves finish at once: a Timeout never fires);
// a tree that would run forever is stopped after a few leaf ticks, with a note
// in `error`.
TickResult mock_tick(const std::string& xml, const MockBehaviour& behaviour = {});

}  // namespace nlbtc::testing
