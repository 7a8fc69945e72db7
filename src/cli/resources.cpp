#include <cstdlib>
#include <filesystem>
#include <vector>

#include "commands.hpp"

namespace nlbtc::cli {

namespace fs = std::filesystem;

std::string find_resource(const std::string& relative, const std::string& argv0) {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::absolute(argv0, ec);
  // schema/ lives in data/ in the source tree but directly in share/nlbtc/ when installed.
  const std::string in_source = relative.starts_with("schema/") ? "data/" + relative : relative;
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("NLBTC_DATA_DIR")) candidates.push_back(fs::path(dir) / relative);
  candidates.push_back(exe.parent_path().parent_path() / "share" / "nlbtc" / relative);
  candidates.push_back(fs::path(NLBTC_SOURCE_DIR) / in_source);
  for (const fs::path& candidate : candidates) {
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return (fs::path(NLBTC_SOURCE_DIR) / in_source).string();  // reported as missing by the caller
}

}  // namespace nlbtc::cli
