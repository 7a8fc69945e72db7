#include "resources.hpp"

#include "nlbtc/compiler.hpp"
#include "nlbtc/resources.hpp"

namespace nlbtc::compiler_detail {

// The lookup itself is nlbtc_resources' (shared with `nlbtc eval`); the
// Compiler reports a missing file as its own error type.
std::string default_resource(const std::string& relative) {
  try {
    return nlbtc::find_resource(relative);
  } catch (const ResourceError& e) {
    throw CompilerError(e.what());
  }
}

}  // namespace nlbtc::compiler_detail
