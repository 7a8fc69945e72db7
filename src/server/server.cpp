// The HTTP side: cpp-httplib's fixed pool of connection threads in front, a
// fixed pool of compile workers behind a bounded queue, and a deadline per
// request.
#include "nlbtc/server.hpp"

#include <httplib.h>
#include <pthread.h>
#include <signal.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <atomic>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "server_internal.hpp"

namespace nlbtc {
namespace {

using Clock = std::chrono::steady_clock;

// Compile jobs: `workers` threads take them in order from a queue of at most
// `max_queued`. A job whose requester gave up (deadline passed) before a
// worker reached it is skipped.
class CompilePool {
 public:
  enum class Outcome { Done, QueueFull, TimedOut };

  CompilePool(int workers, std::size_t max_queued) : max_queued_(max_queued) {
    for (int k = 0; k < workers; ++k) threads_.emplace_back([this] { work(); });
  }
  ~CompilePool() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  CompilePool(const CompilePool&) = delete;
  CompilePool& operator=(const CompilePool&) = delete;

  Outcome run(std::function<ApiResponse()> task, Clock::time_point deadline, ApiResponse& answer) {
    auto job = std::make_shared<Job>();
    job->task = std::move(task);
    {
      std::lock_guard lock(mutex_);
      if (queue_.size() >= max_queued_) return Outcome::QueueFull;
      queue_.push_back(job);
    }
    wake_.notify_one();
    std::unique_lock lock(mutex_);
    if (!done_.wait_until(lock, deadline, [&] { return job->done; })) {
      job->abandoned = true;
      return Outcome::TimedOut;
    }
    answer = std::move(job->answer);
    return Outcome::Done;
  }

 private:
  struct Job {
    std::function<ApiResponse()> task;
    ApiResponse answer;
    bool done = false;       // guarded by the pool's mutex_
    bool abandoned = false;  // likewise
  };

  void work() {
    for (;;) {
      std::shared_ptr<Job> job;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping, and nothing left to answer
        job = std::move(queue_.front());
        queue_.pop_front();
        if (job->abandoned) continue;
      }
      ApiResponse answer;
      try {
        answer = job->task();
      } catch (const std::exception& e) {
        answer = server::error_response(500, std::string("internal error: ") + e.what());
      }
      {
        std::lock_guard lock(mutex_);
        job->answer = std::move(answer);
        job->done = true;
      }
      done_.notify_all();
    }
  }

  const std::size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable wake_;  // a job was queued, or stopping
  std::condition_variable done_;  // a job finished
  std::deque<std::shared_ptr<Job>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

void send(httplib::Response& res, const ApiResponse& answer) {
  res.status = answer.status;
  res.set_content(answer.body, "application/json; charset=utf-8");
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.starts_with("127.");
}

// Runs `task` on a compile worker within the request's time limit, and sends its answer (or the 503 of a
// full queue or a missed deadline). The task must own what it reads: after a timeout the handler returns
// (and the request is gone) while a worker may still be running it.
void answer_from_pool(CompilePool& pool, std::chrono::milliseconds time_limit, std::function<ApiResponse()> task,
                      httplib::Response& res) {
  const Clock::time_point deadline = Clock::now() + time_limit;
  ApiResponse answer;
  switch (pool.run(std::move(task), deadline, answer)) {
    case CompilePool::Outcome::Done: break;
    case CompilePool::Outcome::QueueFull:
      answer = server::error_response(503, "the server is busy (too many requests waiting); try again shortly");
      res.set_header("Retry-After", "1");
      break;
    case CompilePool::Outcome::TimedOut:
      answer = server::error_response(503, "the request took longer than the server's limit of " +
                                               std::to_string(time_limit.count()) +
                                               " ms; send fewer commands per request");
      res.set_header("Retry-After", "1");
      break;
  }
  send(res, answer);
}

}  // namespace

struct Server::Impl {
  Impl(Compiler c, ServerOptions o, SpeechInput h)
      : compiler(std::move(c)),
        options(std::move(o)),
        speech(std::move(h)),
        pool(options.compile_workers > 0 ? options.compile_workers
                                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
             options.max_queued) {}

  Compiler compiler;
  ServerOptions options;
  SpeechInput speech;
  CompilePool pool;
  httplib::Server http;
  int port = 0;
};

Server::Server(Compiler compiler, ServerOptions options, SpeechInput speech)
    : impl_(std::make_unique<Impl>(std::move(compiler), std::move(options), std::move(speech))) {
  Impl& s = *impl_;
  const ServerOptions& o = s.options;
  const int threads = std::max(1, o.connection_threads);
  s.http.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  // SO_REUSEADDR only: httplib's default also sets SO_REUSEPORT, which lets a
  // second server bind the same port and silently take half the connections.
  // TCP_NODELAY (accepted sockets inherit it): httplib writes the headers and
  // the body separately, and Nagle's algorithm against the client's delayed
  // ACK held every answer back by about 40 ms.
  s.http.set_socket_options([](socket_t sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    ::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  });
  s.http.set_payload_max_length(std::max(o.max_body_bytes, o.max_audio_bytes));  // each endpoint checks its own
  s.http.set_keep_alive_max_count(1000);
  s.http.set_read_timeout(5, 0);
  s.http.set_write_timeout(5, 0);
  // Every response: no MIME sniffing (a JSON body holding "<script>" stays JSON).
  s.http.set_default_headers({{"X-Content-Type-Options", "nosniff"}, {"Cache-Control", "no-store"}});

  s.http.Post("/api/compile", [&s](const httplib::Request& req, httplib::Response& res) {
    answer_from_pool(s.pool, s.options.time_limit, [&s, content_type = req.get_header_value("Content-Type"), body = req.body] {
      return api_compile(s.compiler, s.options, content_type, body);
    }, res);
  });
  // Recognition takes the same workers and time limit as compiling.
  s.http.Post("/api/transcribe", [&s](const httplib::Request& req, httplib::Response& res) {
    answer_from_pool(s.pool, s.options.time_limit, [&s, content_type = req.get_header_value("Content-Type"), body = req.body] {
      return api_transcribe(s.speech, s.compiler, s.options, content_type, body);
    }, res);
  });
  s.http.Get("/api/speech", [&s](const httplib::Request&, httplib::Response& res) {
    send(res, api_speech(s.speech, s.options));
  });
  s.http.Get("/api/schema", [&s](const httplib::Request&, httplib::Response& res) { send(res, api_schema(s.compiler)); });
  s.http.Get("/healthz", [](const httplib::Request&, httplib::Response& res) {
    send(res, {200, "{\"status\":\"ok\"}\n"});
  });
  const auto wrong_method = [](const char* allowed) {
    return [allowed](const httplib::Request& req, httplib::Response& res) {
      res.set_header("Allow", allowed);
      send(res, server::error_response(405, req.method + " " + req.path + " is not served; use " + allowed));
    };
  };
  s.http.Get("/api/compile", wrong_method("POST"));
  s.http.Put("/api/compile", wrong_method("POST"));
  s.http.Delete("/api/compile", wrong_method("POST"));
  s.http.Get("/api/transcribe", wrong_method("POST"));
  s.http.Get(R"(/[A-Za-z0-9_.\-]*)", [](const httplib::Request& req, httplib::Response& res) {
    const server::Asset* asset = server::find_asset(req.path == "/" ? "/index.html" : req.path);
    if (asset == nullptr) {
      send(res, server::error_response(404, "nothing at " + req.path + " (the page is /, the API is /api/compile)"));
      return;
    }
    // The page loads only its own script and style: no inline script, nothing from elsewhere.
    res.set_header("Content-Security-Policy",
                   "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
                   "connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
    res.set_content(asset->bytes.data(), asset->bytes.size(), std::string(asset->content_type).c_str());
  });
  // httplib's own refusals (404 of an unknown path, 413 of a body over the cap, 400 of a bad request line).
  s.http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string message = "request refused";
    if (res.status == 404) message = "nothing at " + req.path + " (the page is /, the API is /api/compile)";
    else if (res.status == 413 && req.get_header_value("Content-Type").starts_with("application/x-www-form-urlencoded"))
      message = "a form body (application/x-www-form-urlencoded) is limited to " +
                std::to_string(CPPHTTPLIB_FORM_URL_ENCODED_PAYLOAD_MAX_LENGTH) +
                " bytes; send application/json to /api/compile, audio/wav to /api/transcribe";
    else if (res.status == 413) message = "the body is larger than the server's limit";
    else if (res.status == 400) message = "malformed HTTP request";
    else if (res.status == 405) message = req.method + " is not served here";
    send(res, server::error_response(res.status, message));
  });
  s.http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    send(res, server::error_response(500, "internal error: " + what));
  });

  if (o.port == 0) {
    s.port = s.http.bind_to_any_port(o.host);
    if (s.port <= 0) throw ServerError("cannot listen on " + o.host + " (not an address of this machine?)");
  } else {
    if (!s.http.bind_to_port(o.host, o.port))
      throw ServerError("cannot listen on " + o.host + ":" + std::to_string(o.port) +
                        " (port in use, or not an address of this machine)");
    s.port = o.port;
  }
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->port; }

std::string Server::startup_line() const {
  const std::string& host = impl_->options.host;
  const std::string shown = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  std::string line = "nlbtc serve: listening on http://" + shown + ":" + std::to_string(impl_->port) + "/";
  if (is_loopback(host)) line += " (loopback only: reachable from this machine alone)";
  else if (host == "0.0.0.0" || host == "::")
    line += " on EVERY network interface: anyone who can reach this machine can use it";
  else line += " (reachable from the network of " + host + ")";
  return line;
}

void Server::run() { impl_->http.listen_after_bind(); }

void Server::stop() { impl_->http.stop(); }

void block_stop_signals() {
  // A shell starts background jobs with SIGINT ignored; an ignored signal is
  // discarded before sigtimedwait could take it, so restore the default first.
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  sigaction(SIGINT, &default_action, nullptr);
  sigaction(SIGTERM, &default_action, nullptr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int run_until_signalled(Server& server) {
  block_stop_signals();
  std::atomic<bool> finished{false};
  std::atomic<int> received{0};
  // The watcher takes SIGINT/SIGTERM synchronously (no handler, no global).
  // It polls, so it also ends when the server stops for another reason, and
  // repeats stop() until run() returns (a stop() before the listener runs is
  // a no-op in httplib).
  std::thread watcher([&] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    const timespec tick{0, 100'000'000};
    while (!finished.load()) {
      if (received.load() != 0) {
        server.stop();
        nanosleep(&tick, nullptr);
      } else if (const int signal = sigtimedwait(&set, nullptr, &tick); signal > 0) {
        received = signal;
      }
    }
  });
  server.run();
  finished = true;
  watcher.join();
  return received.load();
}

}  // namespace nlbtc
