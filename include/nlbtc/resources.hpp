// The data nlbtc ships -- the default action schema and the default model --
// found the same way by the CLI, `nlbtc eval` and the library:
//
//   1. an explicit path (a flag, CompilerOptions): used as given, never looked up;
//   2. $NLBTC_DATA_DIR/<relative>;
//   3. <directory of the executable>/../share/nlbtc/<relative>: an installed nlbtc;
//   4. the source tree, only while the executable is inside the build tree
//      configured from it (CMake writes a marker file naming the source tree at
//      the top of the build tree; a binary copied elsewhere has none).
//
// <relative> uses the installed layout of share/nlbtc: kDefaultSchema, kDefaultModel.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace nlbtc {

inline constexpr std::string_view kDefaultSchema = "schema/robot.xml";
inline constexpr std::string_view kDefaultModel = "model/robot.nlbtc";
// The marker file at the top of a build tree: its first line is the source tree.
inline constexpr std::string_view kBuildTreeMarker = "nlbtc-build-tree.txt";

// No candidate exists; what() names every place looked, in order.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ResourceSearch {
  std::string found;                  // the first candidate that exists; empty if none
  std::vector<std::string> searched;  // every candidate, in lookup order (steps 2-4)
};

// Looks up `relative` (steps 2-4) for the running executable.
ResourceSearch search_resource(std::string_view relative);

// The same for an executable at `executable` with NLBTC_DATA_DIR = `data_dir`
// (null: unset), so the order can be tested without moving binaries.
ResourceSearch search_resource(std::string_view relative, const std::string& executable, const char* data_dir);

// `explicit_path` when not empty, else the first existing candidate for
// `relative`; throws ResourceError naming every place looked.
std::string find_resource(std::string_view relative, std::string_view explicit_path = {});

}  // namespace nlbtc
