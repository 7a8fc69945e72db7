// Where the shipped model and schema are found when the caller names none.
#pragma once

#include <string>

namespace nlbtc::compiler_detail {

// The path of a shipped file ("schema/robot.xml", "model/robot.nlbtc"): under
// $NLBTC_DATA_DIR, then share/nlbtc beside the running binary's bin/, then the
// source tree this library was built from. When none exists, the last
// candidate, so the caller's "cannot open" names a real place to look.
std::string default_resource(const std::string& relative);

}  // namespace nlbtc::compiler_detail
