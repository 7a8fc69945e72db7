// A server on 127.0.0.1:<any free port>, running in a thread for one test,
// and requests to it through cpp-httplib's client (server_test, transcribe_test).
#pragma once

#include <httplib.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "nlbtc/server.hpp"

namespace nlbtc::test {

inline const Compiler& shipped() {
  static const Compiler compiler = Compiler::load();
  return compiler;
}

inline std::string read_repo_file(const std::string& relative) {
  std::ifstream in(std::string(NLBTC_SOURCE_DIR) + "/" + relative, std::ios::binary);
  EXPECT_TRUE(in) << "missing test input " << relative;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class RunningServer {
 public:
  explicit RunningServer(ServerOptions options = {}, SpeechInput speech = {}) {
    options.host = "127.0.0.1";
    options.port = 0;
    server_ = std::make_unique<Server>(shipped(), options, std::move(speech));
    thread_ = std::thread([this] { server_->run(); });
  }
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  RunningServer(const RunningServer&) = delete;
  RunningServer& operator=(const RunningServer&) = delete;
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(60, 0);
    return c;
  }
  const Server& server() const { return *server_; }

 private:
  std::unique_ptr<Server> server_;
  std::thread thread_;
};

struct Answer {
  int status = 0;
  nlohmann::json body;
  std::string raw;
  std::string content_type;
};

// The listener may still be starting in its thread; a refused first connect is retried.
template <class Request>
Answer ask(const RunningServer& s, Request request) {
  httplib::Client c = s.client();
  for (int attempt = 0; attempt < 50; ++attempt) {
    if (auto res = request(c))
      return {res->status, nlohmann::json::parse(res->body, nullptr, false), res->body,
              res->get_header_value("Content-Type")};
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "no answer from the server";
  return {};
}

inline Answer post_to(const RunningServer& s, const std::string& path, const std::string& body, const std::string& type) {
  return ask(s, [&](httplib::Client& c) { return c.Post(path.c_str(), body, type.c_str()); });
}

inline Answer post(const RunningServer& s, const std::string& body, const std::string& type = "application/json") {
  return post_to(s, "/api/compile", body, type);
}

inline Answer get(const RunningServer& s, const std::string& path) {
  return ask(s, [&](httplib::Client& c) { return c.Get(path.c_str()); });
}

}  // namespace nlbtc::test
