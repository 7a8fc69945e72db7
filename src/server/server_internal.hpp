// Pieces of the server shared between its files (not installed).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/server.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::server {

// A did-you-mean as an edit the page can apply: replace bytes
// [column, end_column) of `line` (1-based, as diagnostics count) with `replacement`.
struct Fix {
  int line = 0;
  int column = 0;
  int end_column = 0;
  std::string replacement;
  std::string label;  // what the button says: "fnd -> find"
};

// The fixes a diagnostic suggests in its message ("did you mean "move"?",
// "did you mean "fnd" -> "find"?", a warning's "read "mvoe" as "move""),
// located on `line_text`, the text of the diagnostic's line. Only fixes whose
// wrong word is found there are returned.
std::vector<Fix> suggested_fixes(const Diagnostic& diagnostic, std::string_view line_text);

// The BehaviorTrees of a BehaviorTree.CPP XML document (v4 or v3) as
// {"main": ID, "trees": [{"id", "root": NODE}]}, NODE = {"name", "kind",
// "attributes": [[k, v]...], "children": [NODE...]}; kind is "control",
// "decorator", "action", "condition" or "subtree", from the document's
// TreeNodesModel, BehaviorTree.CPP's own node list, or else the child count.
// Built from the XML alone, so a new node kind draws without code here.
nlohmann::json tree_from_xml(const std::string& xml);

ApiResponse error_response(int status, const std::string& message);

// A file of web/ compiled into the binary; nullptr when there is none at `path`.
struct Asset {
  std::string_view path;  // "/app.js"
  std::string_view content_type;
  std::string_view bytes;
};
const Asset* find_asset(std::string_view path);

}  // namespace nlbtc::server
