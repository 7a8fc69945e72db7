#include "nlbtc/resources.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace nlbtc {

namespace fs = std::filesystem;

namespace {

fs::path running_executable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

// The source tree named by the marker of the build tree `executable` is in
// (the marker at the top of the build tree, in the executable's directory or
// one of its parents: tests and benches sit in subdirectories); empty when
// the executable is not in a build tree.
fs::path source_tree_of(const fs::path& executable) {
  std::error_code ec;
  for (fs::path dir = executable.parent_path(); !dir.empty(); dir = dir.parent_path()) {
    const fs::path marker = dir / kBuildTreeMarker;
    if (fs::is_regular_file(marker, ec)) {
      std::ifstream in(marker);
      std::string source;
      std::getline(in, source);
      return source;
    }
    if (dir == dir.parent_path()) break;
  }
  return {};
}

// share/nlbtc/schema is data/schema in the source tree; the rest has the same layout.
fs::path in_source_tree(std::string_view relative) {
  return relative.starts_with("schema/") ? fs::path("data") / relative : fs::path(relative);
}

}  // namespace

ResourceSearch search_resource(std::string_view relative, const std::string& executable, const char* data_dir) {
  ResourceSearch search;
  if (data_dir && *data_dir) search.searched.push_back((fs::path(data_dir) / relative).string());
  const fs::path exe(executable);
  if (!exe.empty()) {
    search.searched.push_back((exe.parent_path().parent_path() / "share" / "nlbtc" / relative).string());
    const fs::path source = source_tree_of(exe);
    if (!source.empty()) search.searched.push_back((source / in_source_tree(relative)).string());
  }
  std::error_code ec;
  for (const std::string& candidate : search.searched) {
    if (fs::is_regular_file(candidate, ec)) {
      search.found = candidate;
      break;
    }
  }
  return search;
}

ResourceSearch search_resource(std::string_view relative) {
  return search_resource(relative, running_executable().string(), std::getenv("NLBTC_DATA_DIR"));
}

std::string find_resource(std::string_view relative, std::string_view explicit_path) {
  if (!explicit_path.empty()) return std::string(explicit_path);
  ResourceSearch search = search_resource(relative);
  if (!search.found.empty()) return search.found;
  std::string message = "cannot find " + std::string(relative) + "; looked in:";
  for (const std::string& place : search.searched) message += "\n  " + place;
  if (search.searched.empty()) message += " nowhere (no NLBTC_DATA_DIR, executable path unknown)";
  message += "\nset NLBTC_DATA_DIR to a directory holding " + std::string(relative) + " or name the file explicitly";
  throw ResourceError(message);
}

}  // namespace nlbtc
