// The tree the page draws, read from the XML the compiler wrote: every
// element of a <BehaviorTree> is a node, so the picture shows exactly what
// BehaviorTree.CPP will load, and a node kind added to the compiler later
// draws without a change here.
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <string_view>

#include "server_internal.hpp"

namespace nlbtc::server {
namespace {

using nlohmann::json;

// BehaviorTree.CPP 4's own control and decorator nodes (its builtin_nodes),
// which a TreeNodesModel never lists.
constexpr std::string_view kControls[] = {
    "Sequence", "SequenceWithMemory", "ReactiveSequence", "Fallback", "ReactiveFallback", "Parallel", "ParallelAll",
    "IfThenElse", "WhileDoElse", "Switch2", "Switch3", "Switch4", "Switch5", "Switch6", "ManualSelector"};
constexpr std::string_view kDecorators[] = {
    "Repeat", "RetryUntilSuccessful", "KeepRunningUntilFailure", "Inverter", "ForceSuccess", "ForceFailure",
    "Timeout", "Delay", "RunOnce", "Precondition", "LoopInt", "LoopDouble", "LoopString", "LoopBool"};
constexpr std::string_view kConditions[] = {"ScriptCondition", "WasEntryUpdated"};
// v3 spells a node as its category: <Action ID="Move"/>, <Control ID="..."/>.
constexpr std::string_view kCategories[] = {"Action", "Condition", "Control", "Decorator", "SubTree"};

template <std::size_t N>
bool listed(const std::string_view (&names)[N], std::string_view name) {
  return std::find(std::begin(names), std::end(names), name) != std::end(names);
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

using Model = std::map<std::string, std::string, std::less<>>;  // node ID -> kind

std::string kind_of(std::string_view name, std::string_view element, const Model& model, std::size_t children) {
  if (element == "SubTree" || name == "SubTree") return "subtree";
  if (const auto it = model.find(name); it != model.end()) return it->second;
  if (listed(kControls, name)) return "control";
  if (listed(kDecorators, name)) return "decorator";
  if (listed(kConditions, name)) return "condition";
  if (listed(kCategories, element)) return lower(element);
  return children == 0 ? "action" : children == 1 ? "decorator" : "control";
}

json node_json(const tinyxml2::XMLElement& element, const Model& model) {
  const std::string_view tag = element.Name();
  const char* id = element.Attribute("ID");
  const bool named_by_id = listed(kCategories, tag) && id != nullptr;
  json attributes = json::array();
  for (const tinyxml2::XMLAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
    if (named_by_id && std::string_view(a->Name()) == "ID") continue;
    attributes.push_back(json::array({a->Name(), a->Value()}));
  }
  json children = json::array();
  for (const tinyxml2::XMLElement* child = element.FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement())
    children.push_back(node_json(*child, model));
  const std::string name = named_by_id ? id : std::string(tag);
  return {{"name", name},
          {"kind", kind_of(name, tag, model, children.size())},
          {"attributes", std::move(attributes)},
          {"children", std::move(children)}};
}

}  // namespace

json tree_from_xml(const std::string& xml) {
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) return nullptr;
  const tinyxml2::XMLElement* root = document.RootElement();
  if (root == nullptr) return nullptr;
  Model model;
  if (const tinyxml2::XMLElement* nodes = root->FirstChildElement("TreeNodesModel")) {
    for (const tinyxml2::XMLElement* n = nodes->FirstChildElement(); n != nullptr; n = n->NextSiblingElement())
      if (const char* id = n->Attribute("ID")) model[id] = lower(n->Name());
  }
  json trees = json::array();
  for (const tinyxml2::XMLElement* tree = root->FirstChildElement("BehaviorTree"); tree != nullptr;
       tree = tree->NextSiblingElement("BehaviorTree")) {
    const tinyxml2::XMLElement* body = tree->FirstChildElement();
    trees.push_back({{"id", tree->Attribute("ID") ? tree->Attribute("ID") : ""},
                     {"root", body ? node_json(*body, model) : json(nullptr)}});
  }
  const char* main = root->Attribute("main_tree_to_execute");
  std::string main_id = main ? main : (trees.empty() ? "" : trees.front()["id"].get<std::string>());
  return {{"main", main_id}, {"trees", std::move(trees)}};
}

}  // namespace nlbtc::server
