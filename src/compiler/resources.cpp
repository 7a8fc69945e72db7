#include "resources.hpp"

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace nlbtc::compiler_detail {

namespace fs = std::filesystem;

std::string default_resource(const std::string& relative) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  // schema/ lives in data/ in the source tree but directly in share/nlbtc/ when installed.
  const std::string in_source = relative.starts_with("schema/") ? "data/" + relative : relative;
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("NLBTC_DATA_DIR")) candidates.push_back(fs::path(dir) / relative);
  if (!exe.empty()) candidates.push_back(exe.parent_path().parent_path() / "share" / "nlbtc" / relative);
  candidates.push_back(fs::path(NLBTC_SOURCE_DIR) / in_source);
  for (const fs::path& candidate : candidates) {
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return candidates.back().string();
}

}  // namespace nlbtc::compiler_detail
