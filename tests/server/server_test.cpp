// `nlbtc serve` through real HTTP on an ephemeral loopback port: the API's
// answers (the same as the Compiler's), its refusals of bad requests, the
// page, the limits, and concurrent clients against serial answers (this
// program also runs under ThreadSanitizer). The binary: serve_cli_test.cpp.
#include "nlbtc/server.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "running_server.hpp"

namespace nlbtc {
namespace {

using nlohmann::json;
using test::Answer;
using test::get;
using test::post;
using test::read_repo_file;
using test::RunningServer;
using test::shipped;

json text_request(const std::string& text) { return {{"text", text}}; }

TEST(ServerApi, HealthzSaysOk) {
  RunningServer s;
  const Answer a = get(s, "/healthz");
  EXPECT_EQ(a.status, 200);
  EXPECT_EQ(a.body, json({{"status", "ok"}}));
}

TEST(ServerApi, TheExampleMissionCompilesToTheGoldenXml) {
  RunningServer s;
  const Answer a = post(s, text_request(read_repo_file("examples/mission.txt")).dump());
  ASSERT_EQ(a.status, 200) << a.raw;
  EXPECT_EQ(a.content_type, "application/json; charset=utf-8");
  EXPECT_EQ(a.body["ok"], true);
  EXPECT_EQ(a.body["xml"], read_repo_file("examples/mission.xml"));
  EXPECT_EQ(a.body["diagnostics"], json::array());
  // The same function as the CLI: every view is the Compiler's.
  const CompileResult direct = shipped().compile_text(read_repo_file("examples/mission.txt"), "input");
  EXPECT_EQ(a.body["lf"], direct.lf);
  EXPECT_EQ(a.body["text"], direct.text);
  EXPECT_EQ(a.body["forms"], direct.forms);
}

TEST(ServerApi, ReadBackAndTreeOfOneCommand) {
  RunningServer s;
  const Answer a = post(s, text_request("dive 2 m then go forward 6 feet then turn left 90 degrees").dump());
  ASSERT_EQ(a.status, 200) << a.raw;
  EXPECT_EQ(a.body["text"], "1. dive 2 m (z = -2)\n2. move forward 6 ft (x = +1.8288)\n3. turn left 90\u00b0 (yaw = +90)\n");
  const json expected_tree = json::parse(R"({"main":"MainTree","trees":[{"id":"MainTree","root":
    {"name":"Sequence","kind":"control","attributes":[],"children":[
      {"name":"Move","kind":"action","attributes":[["z","-2"]],"children":[]},
      {"name":"Move","kind":"action","attributes":[["x","1.8288"]],"children":[]},
      {"name":"Move","kind":"action","attributes":[["yaw","90"]],"children":[]}]}}]})");
  EXPECT_EQ(a.body["tree"], expected_tree) << a.body["tree"].dump(2);
}

TEST(ServerApi, FallbackRepeatAndRoutineDrawAsTheirKinds) {
  RunningServer s;
  const Answer a =
      post(s, text_request("find the red buoy, otherwise say \"none\"\npatrol: yaw 45 units\nrun patrol twice").dump());
  ASSERT_EQ(a.status, 200) << a.raw;
  const json& trees = a.body["tree"]["trees"];
  ASSERT_EQ(trees.size(), 4u) << trees.dump(2);
  EXPECT_EQ(trees[0]["id"], "MainTree");
  EXPECT_EQ(trees[1]["root"]["children"][0]["name"], "Fallback");
  EXPECT_EQ(trees[1]["root"]["children"][0]["kind"], "control");
  EXPECT_EQ(trees[2]["root"]["children"][0]["name"], "Repeat");
  EXPECT_EQ(trees[2]["root"]["children"][0]["kind"], "decorator");
  EXPECT_EQ(trees[2]["root"]["children"][0]["attributes"], json::parse(R"([["num_cycles","2"]])"));
  EXPECT_EQ(trees[2]["root"]["children"][0]["children"][0]["kind"], "subtree");
  EXPECT_EQ(trees[2]["root"]["children"][0]["children"][0]["name"], "patrol");
  EXPECT_EQ(trees[3]["id"], "patrol");
}

TEST(ServerApi, V3FormatAndBeamAreHonoured) {
  RunningServer s;
  const Answer a = post(s, R"j({"lf": "( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) )", "format": "v3", "beam": 1})j");
  ASSERT_EQ(a.status, 200) << a.raw;
  const std::string xml = a.body["xml"];
  EXPECT_NE(xml.find("<root BTCPP_format=\"3\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Action ID=\"Move\" x=\"2.5\"/>"), std::string::npos) << xml;
  // v3's <Action ID="Move"> is still the node Move in the tree.
  EXPECT_EQ(a.body["tree"]["trees"][0]["root"]["children"][0],
            json::parse(R"({"name":"Move","kind":"action","attributes":[["x","2.5"]],"children":[]})"));
  const Answer greedy = post(s, R"({"text": "find the red buoy", "beam": 1})");
  EXPECT_EQ(greedy.body["lf"], "( seq ( find ( val lambda ( $0 ( \"red buoy\" ) ) ) ) )\n") << greedy.raw;
}

TEST(ServerApi, ErrorsAreOnTheirWordsWithClickableFixes) {
  RunningServer s;
  // "mvoe" is a typo the text stage reads as "move" (a warning with its fix);
  // "gaol" is a word it cannot place, refused with a did-you-mean.
  const std::string command = "go to the gaol then mvoe forward 2 m";
  const Answer a = post(s, text_request(command).dump());
  ASSERT_EQ(a.status, 200) << a.raw;
  EXPECT_EQ(a.body["ok"], false);
  EXPECT_EQ(a.body["xml"], "");
  EXPECT_EQ(a.body["tree"], nullptr);
  const json& d = a.body["diagnostics"];
  ASSERT_EQ(d.size(), 2u) << d.dump(2);
  EXPECT_EQ(d[0]["severity"], "warning");
  EXPECT_EQ(d[0]["message"], "read \"mvoe\" as \"move\"");
  EXPECT_EQ(d[0]["fixes"], json::parse(R"([{"line":1,"col":21,"end_col":25,"replacement":"move","label":"mvoe \u2192 move"}])"));
  EXPECT_EQ(d[1]["severity"], "error");
  EXPECT_EQ(d[1]["line"], 1);
  EXPECT_EQ(d[1]["col"], 11);
  EXPECT_EQ(d[1]["end_col"], 15);
  EXPECT_EQ(d[1]["fixes"], json::parse(R"([{"line":1,"col":11,"end_col":15,"replacement":"goal","label":"gaol \u2192 goal"}])"));
  EXPECT_EQ(a.body["rendered"], shipped().compile_text(command, "input").rendered_diagnostics());
}

TEST(ServerApi, UnknownActionInAnLfOffersTheClosestAction) {
  RunningServer s;
  const Answer a = post(s, json({{"lf", "( seq ( mvoe ( x lambda ( $0 ( 2 ) ) ) ) )"}}).dump());
  ASSERT_EQ(a.status, 200) << a.raw;
  const json& d = a.body["diagnostics"];
  ASSERT_EQ(d.size(), 1u) << d.dump(2);
  EXPECT_EQ(d[0]["message"], "unknown action \"mvoe\"; did you mean \"move\"?");
  EXPECT_EQ(d[0]["fixes"], json::parse(R"([{"line":1,"col":9,"end_col":13,"replacement":"move","label":"mvoe \u2192 move"}])"));
}

TEST(ServerApi, ANoteIntoTheDecodedLfQuotesItsLine) {
  RunningServer s;
  const Answer a = post(s, text_request("turn left 3 meters").dump());
  const json& d = a.body["diagnostics"];
  ASSERT_EQ(d.size(), 2u) << d.dump(2);
  EXPECT_EQ(d[0]["in_input"], true);
  EXPECT_EQ(d[1]["severity"], "note");
  EXPECT_EQ(d[1]["in_input"], false);
  EXPECT_EQ(d[1]["source_line"], "( seq ( move ( turn_left lambda ( $0 ( s0 ) ) ) ) )");
}

TEST(ServerApi, ScriptInAQuotedValueIsEscapedInTheXml) {
  RunningServer s;
  const Answer a = post(s, text_request("say \"<script>alert('x')</script> & more\"").dump());
  ASSERT_EQ(a.status, 200) << a.raw;
  const std::string xml = a.body["xml"];
  EXPECT_NE(xml.find("<Say words=\"&lt;script&gt;alert(&apos;x&apos;)&lt;/script&gt; &amp; more\"/>"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("<script"), std::string::npos);
  // JSON carries the value as data; the page puts it in with textContent.
  EXPECT_EQ(a.body["tree"]["trees"][0]["root"]["children"][0]["attributes"][0][1], "<script>alert('x')</script> & more");
}

struct BadRequest {
  const char* name;
  std::string body;
  std::string content_type;
  int status;
  std::string error_contains;
};

TEST(ServerApi, BadRequestsGetAClearJsonError) {
  RunningServer s;
  const std::vector<BadRequest> cases = {
      {"form content type", "text=hi", "application/x-www-form-urlencoded", 415, "Content-Type must be application/json"},
      {"not JSON", "{text: hi}", "application/json", 400, "not valid JSON"},
      {"invalid UTF-8", "{\"text\": \"say \xff\xfe\"}", "application/json", 400, "not valid JSON"},
      {"lone surrogate", R"({"text": "say \udc00"})", "application/json", 400, "not valid JSON"},
      {"deep nesting", std::string(100000, '[') + std::string(100000, ']'), "application/json", 400, "nests deeper"},
      {"an array", R"(["find the red buoy"])", "application/json", 400, "must be a JSON object"},
      {"unknown field", R"({"txt": "find it"})", "application/json", 400, "unknown field \"txt\""},
      {"both text and lf", R"({"text": "a", "lf": "b"})", "application/json", 400, "exactly one of"},
      {"neither", R"({"beam": 2})", "application/json", 400, "exactly one of"},
      {"text a number", R"({"text": 5})", "application/json", 400, "\"text\" must be a string"},
      {"huge beam", R"({"text": "find it", "beam": 1e400})", "application/json", 400, "out of range: number overflow"},
      {"beam past 64 bits", R"({"text": "find it", "beam": 123456789012345678901234567890})", "application/json", 400,
       "\"beam\" must be an integer"},
      {"beam 0", R"({"text": "find it", "beam": 0})", "application/json", 400, "must be an integer 1..64 (got 0)"},
      {"beam fraction", R"({"text": "find it", "beam": 2.5})", "application/json", 400, "must be an integer"},
      {"format v5", R"({"text": "find it", "format": "v5"})", "application/json", 400, "\"format\" must be"},
      {"keep_going string", R"({"text": "find it", "keep_going": "yes"})", "application/json", 400, "true or false"},
  };
  for (const BadRequest& c : cases) {
    const Answer a = post(s, c.body, c.content_type);
    EXPECT_EQ(a.status, c.status) << c.name << ": " << a.raw;
    EXPECT_EQ(a.content_type, "application/json; charset=utf-8") << c.name;
    EXPECT_EQ(a.body["ok"], false) << c.name << ": " << a.raw;
    EXPECT_NE(a.body.value("error", "").find(c.error_contains), std::string::npos) << c.name << ": " << a.raw;
  }
}

TEST(ServerApi, HugeNumbersAndControlCharactersInCommandsAreDiagnosedNotCrashed) {
  RunningServer s;
  const std::vector<std::string> texts = {"move 1e400 meters forward", "flatten 99999999999999999999999999999999",
                                         std::string("say \"a\0b\" then find it", 22), "\x1b[31m find the red buoy"};
  for (const std::string& text : texts) {
    const Answer a = post(s, text_request(text).dump());
    ASSERT_EQ(a.status, 200) << a.raw;
    EXPECT_TRUE(a.body["ok"].is_boolean());
    if (a.body["ok"] == false) {
      EXPECT_FALSE(a.body["diagnostics"].empty()) << text;
    }
  }
}

TEST(ServerLimits, BodyOverTheCapIs413) {
  ServerOptions options;
  options.max_body_bytes = 1000;
  RunningServer s(options);
  const Answer a = post(s, text_request(std::string(2000, 'a')).dump());
  EXPECT_EQ(a.status, 413) << a.raw;
  EXPECT_EQ(a.body["ok"], false) << a.raw;
}

TEST(ServerLimits, TheDefaultCapIsOneMebibyte) {
  RunningServer s;
  const Answer a = post(s, text_request(std::string((1 << 20) + 10, 'a')).dump());
  EXPECT_EQ(a.status, 413) << a.raw;
}

TEST(ServerLimits, TooManyCommandsIs413) {
  ServerOptions options;
  options.max_commands = 3;
  RunningServer s(options);
  const Answer ok = post(s, text_request("# comment\nsay a\n\nsay b\nsay c\n").dump());
  EXPECT_EQ(ok.status, 200) << ok.raw;
  const Answer a = post(s, text_request("say a\nsay b\nsay c\nsay d\n").dump());
  EXPECT_EQ(a.status, 413) << a.raw;
  EXPECT_EQ(a.body["error"], "4 commands in one request; at most 3 are allowed (send the rest in another request)");
  const Answer lf = post(s, json({{"lf", "( seq ( gate ) ) ( seq ( gate ) ) ( seq ( gate ) ) ( seq ( gate ) )"}}).dump());
  EXPECT_EQ(lf.status, 413) << lf.raw;
}

TEST(ServerLimits, ARequestPastTheTimeLimitIs503) {
  ServerOptions options;
  options.time_limit = std::chrono::milliseconds(1);
  RunningServer s(options);
  std::string mission;
  for (int k = 0; k < 150; ++k) mission += "find the red buoy then say \"found " + std::to_string(k) + "\" then dive 2 m\n";
  const Answer a = post(s, text_request(mission).dump());
  EXPECT_EQ(a.status, 503) << a.raw.substr(0, 300);
  EXPECT_NE(a.body.value("error", "").find("longer than the server's limit of 1 ms"), std::string::npos) << a.raw;
}

TEST(ServerLimits, AFullQueueIs503) {
  ServerOptions options;
  options.max_queued = 0;
  RunningServer s(options);
  const Answer a = post(s, text_request("find the red buoy").dump());
  EXPECT_EQ(a.status, 503) << a.raw;
  EXPECT_NE(a.body.value("error", "").find("busy"), std::string::npos) << a.raw;
}

TEST(ServerApi, WrongMethodAndUnknownPath) {
  RunningServer s;
  const Answer a = get(s, "/api/compile");
  EXPECT_EQ(a.status, 405) << a.raw;
  EXPECT_EQ(a.body["ok"], false);
  const Answer b = get(s, "/no/such/thing");
  EXPECT_EQ(b.status, 404) << b.raw;
  EXPECT_EQ(b.body["ok"], false);
}

TEST(ServerApi, SchemaListsTheActionsAndPorts) {
  RunningServer s;
  const Answer a = get(s, "/api/schema");
  ASSERT_EQ(a.status, 200) << a.raw;
  EXPECT_EQ(a.body["frame"], "FLU");
  const json& actions = a.body["actions"];
  ASSERT_EQ(actions.size(), shipped().schema().actions().size());
  const json& move = actions[0];
  EXPECT_EQ(move["id"], "Move");
  EXPECT_EQ(move["lf"], "move");
  EXPECT_EQ(move["ports"][0]["name"], "x");
  EXPECT_EQ(move["ports"][0]["type"], "double");
  EXPECT_EQ(move["ports"][0]["unit"], "m");
  EXPECT_EQ(move["ports"][0]["axis"], "x");
}

TEST(ServerPage, PageAndAssetsAreServedFromTheBinary) {
  RunningServer s;
  httplib::Client c = s.client();
  auto page = c.Get("/");
  for (int attempt = 0; !page && attempt < 50; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    page = c.Get("/");
  }
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->body.find("<script src=\"app.js\""), std::string::npos);
  EXPECT_EQ(page->body.find("http://"), std::string::npos) << "the page must load nothing from elsewhere";
  EXPECT_EQ(page->body.find("https://"), std::string::npos) << "the page must load nothing from elsewhere";
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("script-src 'self'"), std::string::npos);
  for (const char* asset : {"/app.js", "/tree.js", "/speech.js", "/recorder.js", "/style.css"}) {
    auto res = c.Get(asset);
    ASSERT_TRUE(res) << asset;
    EXPECT_EQ(res->status, 200) << asset;
    EXPECT_GT(res->body.size(), 100u) << asset;
  }
  EXPECT_EQ(c.Get("/app.js")->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
}

TEST(ServerStartup, TheLineSaysWhoCanReachIt) {
  ServerOptions loopback;
  loopback.port = 0;
  const Server local(shipped(), loopback);
  EXPECT_EQ(local.startup_line(), "nlbtc serve: listening on http://127.0.0.1:" + std::to_string(local.port()) +
                                      "/ (loopback only: reachable from this machine alone)");
  ServerOptions everywhere;
  everywhere.host = "0.0.0.0";
  everywhere.port = 0;
  const Server open(shipped(), everywhere);
  EXPECT_EQ(open.startup_line(), "nlbtc serve: listening on http://0.0.0.0:" + std::to_string(open.port()) +
                                     "/ on EVERY network interface: anyone who can reach this machine can use it");
}

TEST(ServerStartup, APortInUseIsAClearError) {
  ServerOptions options;
  options.port = 0;
  const Server first(shipped(), options);
  options.port = first.port();
  try {
    const Server second(shipped(), options);
    FAIL() << "a second server bound the same port";
  } catch (const ServerError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot listen on 127.0.0.1:" + std::to_string(first.port()) +
                  " (port in use, or not an address of this machine)");
  }
}

// Several clients at once get exactly the answers one client gets in turn:
// the model and schema are shared read-only (run under ThreadSanitizer in CI).
TEST(ServerLoad, ConcurrentClientsGetTheSerialAnswers) {
  ServerOptions patient;  // a loaded sanitizer build must not turn queueing into 503s
  patient.time_limit = std::chrono::minutes(5);
  RunningServer s(patient);
  const std::vector<std::string> commands = {
      "find the red buoy then say \"done\"", "dive 2 m then go forward 6 feet", "turn left 90 degrees",
      "keep trying to grab object marker up to 3 times", "find the orange buoy, otherwise say \"no\"",
      "roll 30 degrees then flatten 1.5", "fnd the red buoy", "pass through the gate"};
  std::vector<std::string> serial;
  for (const std::string& c : commands) serial.push_back(post(s, text_request(c).dump()).raw);
  constexpr int kClients = 8, kRounds = 4;
  std::vector<std::vector<std::string>> seen(kClients);
  std::vector<std::thread> clients;
  for (int k = 0; k < kClients; ++k) {
    clients.emplace_back([&, k] {
      for (int round = 0; round < kRounds; ++round)
        for (std::size_t i = 0; i < commands.size(); ++i)
          seen[k].push_back(post(s, text_request(commands[(i + k) % commands.size()]).dump()).raw);
    });
  }
  for (std::thread& t : clients) t.join();
  for (int k = 0; k < kClients; ++k) {
    ASSERT_EQ(seen[k].size(), commands.size() * kRounds);
    for (std::size_t n = 0; n < seen[k].size(); ++n)
      EXPECT_EQ(seen[k][n], serial[(n % commands.size() + k) % commands.size()]) << "client " << k << " answer " << n;
  }
}

}  // namespace
}  // namespace nlbtc
