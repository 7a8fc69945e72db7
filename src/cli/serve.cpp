// `nlbtc serve`: flags in, one loaded Compiler, the server until SIGINT/SIGTERM.
#include "serve.hpp"

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <iterator>

#include "nlbtc/server.hpp"
#include "nlbtc/speech.hpp"
#include "nlbtc/speech_model.hpp"

namespace nlbtc::cli {
namespace {

// ---- speech input: POST /api/transcribe --------------------------------------

void add_speech_options(CLI::App& serve, ServeCommand& command) {
  serve.add_flag("!--no-speech", command.speech, "no speech input (the page hides its microphone button)");
  serve.add_option("--speech-lm", command.speech_lm, "speech language model (default: beside the model, robot.lm)");
  serve.add_option("--speech-dict", command.speech_dict, "pronunciations (default: beside the model, robot.dic)");
  serve.add_option("--acoustic-means", command.acoustic_means,
                   "Gaussian means in place of the acoustic model's (default: beside the model, robot.means, where it "
                   "exists; 'none': the model's own)");
  serve.add_option("--min-confidence", command.min_confidence, "below this confidence (0-1) nothing heard is used")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  serve.add_option("--noise-floor", command.noise_floor_db, "white noise up to a floor this many dB under the recording's level, as a real room has (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  serve.add_option("--silence-around", command.silence_around_seconds,
                   "quiet (seconds) a recording gets at least at either end, silence added where it has less (0: as recorded)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));
  serve.add_flag("!--no-spread-narrowing", command.narrow_cepstral_spread,
                 "hear the cepstra as PocketSphinx makes them, without narrowing their spread (as nlbtc listen)");
  serve.add_flag("--vtln", command.vtln,
                 "decode again at the vocal-tract-length warp that best fits the words first heard (as nlbtc listen)");
  serve.add_option("--alternatives", command.alternatives,
                   "hypotheses of the recognizer the compiler chooses among (as nlbtc listen)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  serve.add_option("--max-audio", command.max_audio_bytes, "largest recording (POST /api/transcribe) in bytes")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{64} << 20));
}

// The recognizer the server hears with, or why there is none (said once at startup; the server runs either way).
SpeechInput load_speech(const ServeCommand& command, const Compiler& compiler) {
  SpeechInput speech;
  if (!command.speech) {
    speech.unavailable = "speech input was turned off (nlbtc serve --no-speech)";
    return speech;
  }
  speech::RecognizerOptions options;
  options.min_confidence = command.min_confidence;
  options.noise_floor_db = command.noise_floor_db;
  options.alternatives = command.alternatives;
  options.narrow_cepstral_spread = command.narrow_cepstral_spread;
  options.silence_around_seconds = command.silence_around_seconds;
  if (command.vtln) options.vtln_warps.assign(std::begin(speech::kVtlnWarps), std::end(speech::kVtlnWarps));
  speech::SpeechModelPaths paths{command.speech_lm, command.speech_dict, command.acoustic_means};
  if (!compiler.model_path().empty()) paths = speech::speech_model_paths(paths, compiler.model_path());
  options.language_model = paths.language_model;
  options.dictionary = paths.dictionary;
  options.acoustic_means = paths.acoustic_means == "none" ? "" : paths.acoustic_means;
  try {
    speech.recognizer = std::make_shared<const speech::Recognizer>(speech::Recognizer::load(options));
  } catch (const speech::SpeechError& e) {
    speech.unavailable = e.what();
    std::cerr << "nlbtc serve: note: no speech input (POST /api/transcribe): " << e.what() << "\n";
  }
  return speech;
}

}  // namespace

void add_serve_command(CLI::App& app, ServeCommand& command) {
  CLI::App* serve = app.add_subcommand(
      "serve", "serve the web page and the JSON API (POST /api/compile, POST /api/transcribe, GET /api/schema, GET /healthz)");
  serve->add_option("--host", command.host,
                    "address to listen on (default loopback; 0.0.0.0 lets every machine that can reach this one in)")
      ->capture_default_str();
  serve->add_option("--port", command.port, "TCP port (0: any free port, printed at startup)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  add_decoding_options(*serve, command.decoding);
  serve->add_option("--max-body", command.max_body_bytes, "largest request body in bytes")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{64} << 20));
  serve->add_option("--max-commands", command.max_commands, "most commands (or LF forms) in one request")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{100'000}));
  serve->add_option("--time-limit", command.time_limit_ms, "per-request time limit in milliseconds, queueing included")
      ->capture_default_str()
      ->check(CLI::Range(1, 600'000));
  serve->add_option("--workers", command.workers, "compile workers (0: one per hardware thread)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  add_speech_options(*serve, command);
}

int run_serve(const ServeCommand& command) {
  // Before any thread exists, so that only the signal watcher takes SIGINT/SIGTERM.
  block_stop_signals();
  const std::optional<Compiler> compiler = load_compiler(compiler_options(command.decoding));
  if (!compiler) return kExitUsage;
  ServerOptions options;
  options.host = command.host;
  options.port = command.port;
  options.max_body_bytes = command.max_body_bytes;
  options.max_commands = command.max_commands;
  options.time_limit = std::chrono::milliseconds(command.time_limit_ms);
  options.compile_workers = command.workers;
  options.max_audio_bytes = command.max_audio_bytes;
  try {
    Server server(*compiler, options, load_speech(command, *compiler));
    std::cout << server.startup_line() << std::endl;
    const int signal = run_until_signalled(server);
    std::cerr << "nlbtc serve: " << (signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "stopped")
              << ", in-flight requests answered; exiting\n";
  } catch (const ServerError& e) {
    report_error(e.what());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace nlbtc::cli
