#include "nlbtc/resources.hpp"

#include "commands.hpp"

namespace nlbtc::cli {

// The lookup is the library's (nlbtc_resources), shared with `nlbtc eval` and
// the Compiler API; argv0 is no longer needed (it reads /proc/self/exe).
std::string find_resource(const std::string& relative, const std::string& /*argv0*/) {
  return nlbtc::find_resource(relative);
}

}  // namespace nlbtc::cli
