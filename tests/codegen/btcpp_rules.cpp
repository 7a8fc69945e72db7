#include "btcpp_rules.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <set>
#include <string_view>

#include "nlbtc/schema.hpp"

namespace nlbtc::testing {

namespace {

using tinyxml2::XMLElement;

const std::set<std::string, std::less<>> kControls = {"Sequence", "Fallback", "SequenceWithMemory",
                                                      "ReactiveSequence", "ReactiveFallback"};
// Decorator -> its integer port (empty when it has none).
const std::map<std::string, std::string, std::less<>> kDecorators = {
    {"Repeat", "num_cycles"}, {"RetryUntilSuccessful", "num_attempts"}, {"Inverter", ""},
    {"ForceSuccess", ""},     {"ForceFailure", ""},                      {"KeepRunningUntilFailure", ""},
    {"Timeout", "msec"},      {"Delay", "delay_msec"},                   {"RunOnce", ""}};
// Controls with a fixed number of children (2 or 3: condition, then, else).
const std::set<std::string, std::less<>> kConditionals = {"IfThenElse", "WhileDoElse"};

// BT.CPP treats these attributes as ports; the rest it keeps silently.
bool looks_like_port(std::string_view name) {
  if (name == "name") return false;
  return !name.empty() && name.front() != '_' && name.find_first_of(".:/ ") == std::string_view::npos;
}

bool is_integer(std::string_view text) {
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

std::string where(const XMLElement& e) { return "line " + std::to_string(e.GetLineNum()) + " <" + e.Name() + ">"; }

class RuleChecker {
 public:
  RuleChecker(const RuleOptions& options) : options_(options) {}

  std::vector<std::string> check(const std::string& xml) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
      fail(std::string("not well-formed XML: ") + doc.ErrorStr());
      return violations_;
    }
    const XMLElement* root = doc.RootElement();
    if (root == nullptr || std::string_view(root->Name()) != "root") {
      fail("the document element is not <root>");
      return violations_;
    }
    const char* format = root->Attribute("BTCPP_format");
    if (format == nullptr || options_.format != format) fail("<root> must carry BTCPP_format=\"" + options_.format + "\"");

    read_model(*root);
    std::vector<const XMLElement*> trees;
    for (const XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
      const std::string_view tag = e->Name();
      if (tag == "BehaviorTree") {
        trees.push_back(e);
      } else if (tag != "TreeNodesModel") {
        fail(where(*e) + ": unexpected element under <root>");
      }
    }
    if (trees.empty()) fail("no <BehaviorTree>");
    for (const XMLElement* tree : trees) {
      const char* id = tree->Attribute("ID");
      if (id == nullptr) {
        if (trees.size() > 1) fail(where(*tree) + ": a tree without ID must be the only one");
        continue;
      }
      if (!tree_ids_.insert(id).second) fail(where(*tree) + ": duplicate tree ID \"" + id + "\"");
      if (std::string_view(id).find_first_of(" \t\n") != std::string_view::npos) {
        fail(where(*tree) + ": tree ID \"" + id + "\" contains whitespace");
      }
      if (is_builtin_node_id(id) && std::string_view(id) != "MainTree") {
        fail(where(*tree) + ": tree ID \"" + id + "\" is a built-in node name");
      }
      if (model_.contains(id)) fail(where(*tree) + ": tree ID \"" + id + "\" is a node in the model");
    }
    const char* main = root->Attribute("main_tree_to_execute");
    if (trees.size() > 1 && main == nullptr) fail("several trees but no main_tree_to_execute");
    if (main != nullptr && !tree_ids_.contains(main)) {
      fail(std::string("main_tree_to_execute names no tree: \"") + main + "\"");
    }
    for (const XMLElement* tree : trees) {
      int children = 0;
      for (const XMLElement* c = tree->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) ++children;
      if (children != 1) fail(where(*tree) + ": has " + std::to_string(children) + " children, needs exactly 1");
      current_tree_ = tree->Attribute("ID") != nullptr ? tree->Attribute("ID") : "";
      for (const XMLElement* c = tree->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) node(*c);
    }
    check_cycles();
    return violations_;
  }

 private:
  void fail(std::string message) { violations_.push_back(std::move(message)); }

  void read_model(const XMLElement& root) {
    int models = 0;
    for (const XMLElement* m = root.FirstChildElement("TreeNodesModel"); m != nullptr;
         m = m->NextSiblingElement("TreeNodesModel")) {
      ++models;
      for (const XMLElement* a = m->FirstChildElement(); a != nullptr; a = a->NextSiblingElement()) {
        const char* id = a->Attribute("ID");
        if (id == nullptr) {
          fail(where(*a) + ": model entry without ID");
          continue;
        }
        std::set<std::string>& ports = model_[id];
        for (const XMLElement* p = a->FirstChildElement(); p != nullptr; p = p->NextSiblingElement()) {
          if (const char* name = p->Attribute("name")) ports.insert(name);
        }
      }
    }
    has_model_ = models > 0;
    if (models > 1) fail("more than one <TreeNodesModel>");
    if (models == 0 && options_.require_nodes_model) fail("no <TreeNodesModel>: Groot2 could not open the file");
  }

  int count_children(const XMLElement& e) {
    int n = 0;
    for (const XMLElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) ++n;
    return n;
  }

  void children(const XMLElement& e) {
    for (const XMLElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) node(*c);
  }

  // Port-like attributes must be exactly among `ports` (ID is handled by the caller).
  void check_ports(const XMLElement& e, const std::set<std::string>& ports) {
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a != nullptr; a = a->Next()) {
      const std::string_view name = a->Name();
      if (name == "ID" || !looks_like_port(name)) continue;
      if (!ports.contains(std::string(name))) {
        fail(where(e) + ": attribute \"" + std::string(name) + "\" is not a port of this node");
      }
    }
  }

  void leaf(const XMLElement& e, const std::string& id) {
    if (count_children(e) != 0) fail(where(e) + ": a leaf has children");
    if (!has_model_) return;  // without a model, leaves cannot be checked
    if (!model_.contains(id)) {
      fail(where(e) + ": unknown node \"" + id + "\" (not built in, not in the model)");
      return;
    }
    check_ports(e, model_.at(id));
  }

  void node(const XMLElement& e) {
    const std::string tag = e.Name();
    if (kControls.contains(tag)) {
      if (count_children(e) < 1) fail(where(e) + ": control node needs 1 or more children");
      check_ports(e, {});
      children(e);
    } else if (const auto d = kDecorators.find(tag); d != kDecorators.end()) {
      if (count_children(e) != 1) fail(where(e) + ": decorator needs exactly 1 child");
      if (tag == "RunOnce" && options_.format == "3") fail(where(e) + ": BT.CPP 3.8 has no RunOnce");
      std::set<std::string> ports;
      if (!d->second.empty()) {
        ports.insert(d->second);
        const char* count = e.Attribute(d->second.c_str());
        if (count == nullptr) {
          fail(where(e) + ": missing " + d->second);
        } else if (!is_integer(count)) {
          fail(where(e) + ": " + d->second + "=\"" + count + "\" is not an integer");
        }
      }
      check_ports(e, ports);
      children(e);
    } else if (kConditionals.contains(tag)) {
      if (count_children(e) < 2 || count_children(e) > 3) fail(where(e) + ": needs 2 or 3 children");
      check_ports(e, {});
      children(e);
    } else if (tag == "Parallel") {
      const bool v3 = options_.format == "3";
      const std::string success = v3 ? "success_threshold" : "success_count";
      const std::string failure = v3 ? "failure_threshold" : "failure_count";
      if (count_children(e) < 1) fail(where(e) + ": Parallel needs 1 or more children");
      for (const std::string& port : {success, failure}) {
        const char* count = e.Attribute(port.c_str());
        if (count != nullptr && !is_integer(count)) fail(where(e) + ": " + port + " is not an integer");
        if (count != nullptr && is_integer(count) && std::stoi(count) > count_children(e)) {
          fail(where(e) + ": " + port + " exceeds the number of children");
        }
      }
      check_ports(e, {success, failure});
      children(e);
    } else if (tag == "Sleep") {
      if (options_.format == "3") fail(where(e) + ": BT.CPP 3.8 has no Sleep");
      if (count_children(e) != 0) fail(where(e) + ": Sleep has children");
      const char* msec = e.Attribute("msec");
      if (msec == nullptr || !is_integer(msec)) fail(where(e) + ": Sleep needs an integer msec");
      check_ports(e, {"msec"});
    } else if (tag == "AlwaysSuccess" || tag == "AlwaysFailure") {
      // Built-in leaves in both 3.8 and 4.10, written by their tag in either format.
      if (count_children(e) != 0) fail(where(e) + ": " + tag + " has children");
      check_ports(e, {});
    } else if (tag == "SubTree") {
      const char* id = e.Attribute("ID");
      if (id == nullptr) {
        fail(where(e) + ": SubTree without ID");
        return;
      }
      calls_[current_tree_].push_back(id);
      if (count_children(e) != 0) fail(where(e) + ": SubTree has children");
      if (!tree_ids_.contains(id)) fail(where(e) + ": SubTree to missing tree \"" + id + "\"");
    } else if (tag == "Action" || tag == "Condition") {
      if (options_.format == "4") fail(where(e) + ": v4 output must use compact leaf tags");
      const char* id = e.Attribute("ID");
      if (id == nullptr) {
        fail(where(e) + ": explicit leaf without ID");
        return;
      }
      leaf(e, id);
    } else {
      if (options_.format == "3") fail(where(e) + ": v3 output must use <Action ID=...> leaves");
      if (e.Attribute("ID") != nullptr) fail(where(e) + ": a compact tag must not carry ID");
      leaf(e, tag);
    }
  }

  void check_cycles() {
    std::map<std::string, int> state;
    for (const auto& [tree, callees] : calls_) visit(tree, state);
  }

  void visit(const std::string& tree, std::map<std::string, int>& state) {
    if (state[tree] == 2) return;
    if (state[tree] == 1) {
      fail("SubTree cycle through \"" + tree + "\"");
      return;
    }
    state[tree] = 1;
    for (const std::string& callee : calls_[tree]) visit(callee, state);
    state[tree] = 2;
  }

  const RuleOptions& options_;
  std::vector<std::string> violations_;
  std::map<std::string, std::set<std::string>> model_;
  std::set<std::string> tree_ids_;
  bool has_model_ = false;
  std::string current_tree_;
  std::map<std::string, std::vector<std::string>> calls_;
};

class MockTicker {
 public:
  MockTicker(const MockBehaviour& behaviour) : remaining_failures_(behaviour.failures) {}

  TickResult run(const std::string& xml) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS || doc.RootElement() == nullptr) {
      result_.error = "not well-formed XML";
      return result_;
    }
    const XMLElement* root = doc.RootElement();
    const XMLElement* only = nullptr;
    int count = 0;
    for (const XMLElement* t = root->FirstChildElement("BehaviorTree"); t != nullptr;
         t = t->NextSiblingElement("BehaviorTree")) {
      ++count;
      only = t;
      if (const char* id = t->Attribute("ID")) trees_[id] = t;
    }
    const XMLElement* main = count == 1 ? only : nullptr;
    if (const char* name = root->Attribute("main_tree_to_execute")) {
      main = trees_.contains(name) ? trees_.at(name) : nullptr;
    }
    if (main == nullptr || main->FirstChildElement() == nullptr) {
      result_.error = "no main tree to tick";
      return result_;
    }
    result_.success = tick(*main->FirstChildElement(), 0);
    return result_;
  }

 private:
  bool error(const std::string& message) {
    if (result_.error.empty()) result_.error = message;
    return false;
  }

  // A loop that runs forever (repeat -1, retry -1, until_failure) is stopped
  // before its round `round`, once it has run kForeverRounds.
  bool stop_forever_loop(int round) {
    if (round < kForeverRounds) return false;
    error(" (a loop that runs forever stopped after " + std::to_string(kForeverRounds) + " rounds, at leaf tick " +
          std::to_string(result_.ticks.size()) + ")");
    return true;
  }
  static constexpr int kForeverRounds = 3;

  int count_attribute(const XMLElement& e, const char* name) {
    const char* text = e.Attribute(name);
    return text != nullptr && is_integer(text) ? std::stoi(text) : 0;
  }

  bool tick(const XMLElement& e, int depth) {
    if (depth > 200) return error("tree nesting too deep (SubTree cycle?)");
    const std::string_view tag = e.Name();
    if (tag == "Sequence" || tag == "SequenceWithMemory" || tag == "ReactiveSequence") {
      for (const XMLElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
        if (!tick(*c, depth + 1)) return false;
      }
      return true;
    }
    if (tag == "Fallback" || tag == "ReactiveFallback") {
      for (const XMLElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
        if (tick(*c, depth + 1)) return true;
      }
      return false;
    }
    if (tag == "Repeat") {
      const XMLElement* child = e.FirstChildElement();
      if (child == nullptr) return error("Repeat without child");
      const int cycles = count_attribute(e, "num_cycles");
      for (int i = 0; cycles < 0 ? !stop_forever_loop(i) : i < cycles; ++i) {
        if (!tick(*child, depth + 1)) return false;
      }
      return cycles >= 0;
    }
    if (tag == "RetryUntilSuccessful") {
      const XMLElement* child = e.FirstChildElement();
      if (child == nullptr) return error("RetryUntilSuccessful without child");
      const int attempts = count_attribute(e, "num_attempts");
      for (int i = 0; attempts < 0 ? !stop_forever_loop(i) : i < attempts; ++i) {
        if (tick(*child, depth + 1)) return true;
      }
      return false;
    }
    // Leaves finish at once here, so a Timeout never fires and a Delay only
    // passes its child on; WhileDoElse returns its DO child's result.
    if (tag == "IfThenElse" || tag == "WhileDoElse") {
      const XMLElement* condition = e.FirstChildElement();
      const XMLElement* then = condition != nullptr ? condition->NextSiblingElement() : nullptr;
      if (then == nullptr) return error(std::string(tag) + " with fewer than 2 children");
      if (tick(*condition, depth + 1)) return tick(*then, depth + 1);
      const XMLElement* otherwise = then->NextSiblingElement();
      return otherwise != nullptr && tick(*otherwise, depth + 1);
    }
    if (tag == "Parallel") {
      int children = 0;
      for (const XMLElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) ++children;
      const auto threshold = [&](const char* port, int fallback) {
        const char* text = e.Attribute(port);
        const int n = text != nullptr && is_integer(text) ? std::stoi(text) : fallback;
        return n < 0 ? children + n + 1 : n;
      };
      const int need_success = threshold("success_count", -1);
      const int need_failure = threshold("failure_count", 1);
      int successes = 0;
      int failures = 0;
      for (const XMLElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
        (tick(*c, depth + 1) ? successes : failures) += 1;
        if (successes >= need_success) return true;
        if (failures >= need_failure || children - failures < need_success) return false;
      }
      return false;
    }
    if (tag == "Inverter" || tag == "ForceSuccess" || tag == "ForceFailure" || tag == "Timeout" || tag == "Delay" ||
        tag == "RunOnce" || tag == "KeepRunningUntilFailure") {
      const XMLElement* child = e.FirstChildElement();
      if (child == nullptr) return error(std::string(tag) + " without child");
      if (tag == "KeepRunningUntilFailure") {
        for (int i = 0; !stop_forever_loop(i); ++i) {
          if (!tick(*child, depth + 1)) return false;
        }
        return false;
      }
      const bool result = tick(*child, depth + 1);
      if (tag == "Inverter") return !result;
      if (tag == "ForceSuccess") return true;
      if (tag == "ForceFailure") return false;
      return result;
    }
    if (tag == "SubTree") {
      const char* id = e.Attribute("ID");
      if (id == nullptr || !trees_.contains(id) || trees_.at(id)->FirstChildElement() == nullptr) {
        return error("SubTree to a missing tree");
      }
      return tick(*trees_.at(id)->FirstChildElement(), depth + 1);
    }
    // Built-in leaves are not the robot's actions: BT.CPP runs them without a trace line.
    if (tag == "AlwaysSuccess") return true;
    if (tag == "AlwaysFailure") return false;
    const bool explicit_form = tag == "Action" || tag == "Condition";
    std::string id = explicit_form && e.Attribute("ID") != nullptr ? e.Attribute("ID") : std::string(tag);
    std::string entry = id;
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a != nullptr; a = a->Next()) {
      if (explicit_form && std::string_view(a->Name()) == "ID") continue;
      entry += std::string(" ") + a->Name() + "=" + a->Value();
    }
    result_.ticks.push_back(std::move(entry));
    const auto failing = remaining_failures_.find(id);
    if (failing == remaining_failures_.end() || failing->second == 0) return true;
    if (failing->second > 0) --failing->second;
    return false;
  }

  std::map<std::string, int> remaining_failures_;
  std::map<std::string, const XMLElement*> trees_;
  TickResult result_;
};

}  // namespace

std::vector<std::string> check_btcpp_rules(const std::string& xml, const RuleOptions& options) {
  return RuleChecker(options).check(xml);
}

TickResult mock_tick(const std::string& xml, const MockBehaviour& behaviour) { return MockTicker(behaviour).run(xml); }

}  // namespace nlbtc::testing
