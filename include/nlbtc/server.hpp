// `nlbtc serve`: one process holding one loaded Compiler, answering the web
// page and the JSON API over HTTP (cpp-httplib).
//
//   GET  /                 the page (compiled into the binary; works offline)
//   POST /api/compile      {"text": ...} or {"lf": ...}, options "format" (v4|v3), "beam" (1..64),
//                          "keep_going" -> {ok, xml, lf, text, tree, diagnostics, rendered}
//   GET  /api/schema       the schema's actions and ports (the TreeNodesModel)
//   POST /api/transcribe   WAV bytes (Content-Type audio/wav) -> {ok, hearing, heard, command, confidence,
//                          seconds, error}; 422 when the audio holds no usable command, 501 without speech
//   GET  /api/speech       {"available": true, ...} or {"available": false, "reason": ...}
//   GET  /healthz          {"status": "ok", ...}
//
// Compiles run on a fixed pool of compile workers behind a bounded queue; a
// request that waits or runs past the time limit is answered 503 (its result
// is dropped). Every request error is a 4xx JSON {"ok": false, "error": ...}.
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "nlbtc/compiler.hpp"
#include "nlbtc/speech.hpp"

namespace nlbtc {

struct ServerOptions {
  std::string host = "127.0.0.1";  // loopback unless the caller asks otherwise
  int port = 8080;                 // 0: any free port (port() tells which)
  std::size_t max_body_bytes = std::size_t{1} << 20;
  std::size_t max_commands = 200;  // non-blank, non-comment lines of "text" (forms of "lf") per request
  std::chrono::milliseconds time_limit{10'000};  // per request, queueing included
  int compile_workers = 0;      // 0: one per hardware thread
  int connection_threads = 32;  // HTTP connections served at once (keep-alive holds one each)
  std::size_t max_queued = 256;  // compiles waiting for a worker; beyond it 503
  // Largest POST /api/transcribe body: 120 s of 16 kHz mono 16-bit audio (speech::kMaxSeconds).
  std::size_t max_audio_bytes = std::size_t{3'840'044};
};

// What POST /api/transcribe hears with: a loaded recognizer, or why there is none.
struct SpeechInput {
  std::shared_ptr<const speech::Recognizer> recognizer;  // null: no speech input (load it with alternatives > 1)
  std::string unavailable;  // why not (empty: "started without speech recognition")
};

class ServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A JSON answer: HTTP status and body.
struct ApiResponse {
  int status = 200;
  std::string body;
};

// The API without the sockets (the server calls these; tests may too).
// `content_type` is the request's Content-Type header.
ApiResponse api_compile(const Compiler& compiler, const ServerOptions& options, std::string_view content_type,
                        std::string_view body);
ApiResponse api_schema(const Compiler& compiler);
// Recognizes the WAV and lets `compiler` choose among the N best hypotheses (speech::hear_command, as
// `nlbtc listen` does); returns the words only: the page puts them in the box, it does not compile them.
ApiResponse api_transcribe(const SpeechInput& speech, const Compiler& compiler, const ServerOptions& options,
                           std::string_view content_type, std::string_view body);
ApiResponse api_speech(const SpeechInput& speech, const ServerOptions& options);

class Server {
 public:
  // Binds host:port (throws ServerError if it cannot); serves nothing until run().
  Server(Compiler compiler, ServerOptions options, SpeechInput speech = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;  // the bound port
  // "nlbtc serve: listening on http://127.0.0.1:8080/ (loopback only)" -- or,
  // bound to every interface, says that others on the network can reach it.
  std::string startup_line() const;
  // Serves until stop(); returns once in-flight requests are answered.
  void run();
  // From any thread (a signal watcher): stop accepting, finish in-flight requests.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs `server` until SIGINT or SIGTERM, then drains it. Call before any
// other thread starts (it blocks those signals so one watcher thread takes
// them); returns the signal that ended it.
int run_until_signalled(Server& server);
// Blocks SIGINT and SIGTERM in the calling thread (and every thread it starts
// afterwards), so run_until_signalled's watcher is the one to receive them.
void block_stop_signals();

}  // namespace nlbtc
