// `nlbtc serve`: the web page and the JSON API (src/server, include/nlbtc/server.hpp).
#pragma once

#include <string>

#include "commands.hpp"
#include "nlbtc/speech.hpp"
#include "nlbtc/server.hpp"

namespace nlbtc::cli {

struct ServeCommand {
  std::string host = "127.0.0.1";
  int port = 8080;
  DecodingFlags decoding;
  std::size_t max_body_bytes = std::size_t{1} << 20;
  std::size_t max_commands = 200;
  int time_limit_ms = 10'000;
  int workers = 0;
  // POST /api/transcribe (src/server/transcribe.cpp): the recognizer's files beside the model unless named.
  bool speech = true;
  std::string speech_lm, speech_dict, acoustic_means;  // empty: beside the model (robot.means: where it exists)
  double min_confidence = speech::RecognizerOptions{}.min_confidence;
  double noise_floor_db = speech::RecognizerOptions{}.noise_floor_db;
  bool vtln = false;      // RecognizerOptions::vtln_warps = kVtlnWarps (as nlbtc listen --vtln)
  bool narrow_cepstral_spread = speech::RecognizerOptions{}.narrow_cepstral_spread;
  double silence_around_seconds = speech::RecognizerOptions{}.silence_around_seconds;
  int alternatives = 10;  // N-best hypotheses the compiler chooses among (as nlbtc listen)
  std::size_t max_audio_bytes = ServerOptions{}.max_audio_bytes;
};

void add_serve_command(CLI::App& app, ServeCommand& command);
int run_serve(const ServeCommand& command);

}  // namespace nlbtc::cli
