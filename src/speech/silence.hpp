// Audio that holds no speech at all, found before the decoder runs.
#pragma once

#include <optional>
#include <string>

#include "nlbtc/speech.hpp"

namespace nlbtc::speech {

// Why `audio` cannot hold a command (too short, silent), or nullopt.
std::optional<std::string> silence_problem(const Audio& audio);

}  // namespace nlbtc::speech
