// The real BehaviorTree.CPP 4.10 (built only where find_package found it):
// nlbtc's XML for every golden case, seed LF, example and control node loads
// in BT.CPP's own factory and ticks in the order the LF says, with failures
// injected; the dry run's timings follow the simulated clock.
//
// The mock ticker (tests/codegen/btcpp_rules.hpp) stays for what the real
// library cannot tell without the library installed: golden .ticks files that
// every build checks. Here each .ticks scenario is replayed in BT.CPP with
// zero-time actions (so each leaf answers in the tick it starts, as in the
// mock) and the traces must agree; a scenario the mock cut short (a loop that
// runs forever) must agree up to the cut. <case>.run holds the dry-run log
// with one-second actions (NLBTC_UPDATE_GOLDEN=1 rewrites it).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "btcpp_rules.hpp"
#include "compile_fixture.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/control_nodes.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/run.hpp"
#include "nlbtc/sema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

namespace fs = std::filesystem;
using run::DryRunOptions;
using run::DryRunResult;
using run::Outcome;

const fs::path kSource = NLBTC_SOURCE_DIR;
const fs::path kGoldenDir = kSource / "tests" / "golden";

bool updating() {
  const char* flag = std::getenv("NLBTC_UPDATE_GOLDEN");
  return flag != nullptr && std::string(flag) == "1";
}

ast::Program compile(const SourceFile& source, const Schema& schema) { return testing::compile_lf(source, schema); }

std::string xml_of(const std::string& name, const std::string& lf, const Schema& schema,
                   XmlFormat format = XmlFormat::V4) {
  const SourceFile source(name, lf);
  return emit_xml(compile(source, schema), schema, {.format = format});
}

DryRunResult instant_run(const std::string& xml, const Schema& schema, std::vector<std::string> fail_ids = {}) {
  DryRunOptions options;
  options.fail_ids = std::move(fail_ids);
  options.action_msec = 0;  // every leaf answers in the tick it starts, as in the mock
  options.max_steps = 2000;
  return run::dry_run(xml, schema, options);
}

// One "# <who> -> RESULT[ (a loop ... at leaf tick N)]" block of a .ticks file.
struct Scenario {
  std::string failing;  // empty: all leaves succeed
  bool success = false;
  std::optional<std::size_t> cut_at;  // the mock stopped a forever loop after this many leaf ticks
  std::vector<std::string> ticks;
};

std::vector<Scenario> read_scenarios(const fs::path& path) {
  std::vector<Scenario> scenarios;
  std::istringstream in(testing::read_text(path.string()));
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with("# ")) {
      if (scenarios.empty()) throw std::runtime_error(path.string() + ": tick before any scenario");
      scenarios.back().ticks.push_back(line);
      continue;
    }
    Scenario s;
    const std::size_t arrow = line.find(" -> ");
    const std::string who = line.substr(2, arrow - 2);
    if (who != "all leaves succeed") s.failing = who.substr(0, who.find(' '));
    s.success = line.compare(arrow + 4, 7, "SUCCESS") == 0;
    if (const std::size_t cut = line.find("at leaf tick "); cut != std::string::npos) {
      s.cut_at = std::stoul(line.substr(cut + 13));
    }
    scenarios.push_back(std::move(s));
  }
  return scenarios;
}

std::vector<std::string> golden_cases() {
  std::vector<std::string> cases;
  for (const auto& entry : fs::directory_iterator(kGoldenDir)) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with(".lf") && !name.ends_with(".canon.lf")) cases.push_back(name.substr(0, name.size() - 3));
  }
  std::sort(cases.begin(), cases.end());
  return cases;
}

void expect_same_as_mock(const DryRunResult& real, const Scenario& mock, const std::string& what) {
  ASSERT_NE(real.outcome, Outcome::Error) << what << ": " << real.error;
  if (mock.cut_at) {
    // The real tree keeps looping (stopped by max_steps, or halted); up to the
    // mock's cut both must have ticked the same leaves.
    ASSERT_GE(real.trace.size(), *mock.cut_at) << what;
    EXPECT_EQ(std::vector<std::string>(real.trace.begin(), real.trace.begin() + static_cast<long>(*mock.cut_at)),
              std::vector<std::string>(mock.ticks.begin(), mock.ticks.begin() + static_cast<long>(*mock.cut_at)))
        << what;
    return;
  }
  EXPECT_EQ(real.outcome, mock.success ? Outcome::Success : Outcome::Failure) << what;
  EXPECT_EQ(real.trace, mock.ticks) << what;
}

TEST(RealBtcpp, EveryGoldenCaseTicksLikeItsTicksFile) {
  const Schema schema = testing::default_schema();
  const std::vector<std::string> cases = golden_cases();
  ASSERT_GE(cases.size(), 18u);
  for (const std::string& name : cases) {
    SCOPED_TRACE(name);
    const std::string xml = xml_of(name + ".lf", testing::read_text((kGoldenDir / (name + ".lf")).string()), schema);
    const std::vector<Scenario> scenarios = read_scenarios(kGoldenDir / (name + ".ticks"));
    ASSERT_FALSE(scenarios.empty());
    for (const Scenario& scenario : scenarios) {
      std::vector<std::string> fail;
      if (!scenario.failing.empty()) fail.push_back(scenario.failing);
      const DryRunResult real = instant_run(xml, schema, fail);
      expect_same_as_mock(real, scenario, name + " / " + (fail.empty() ? "all succeed" : fail[0] + " fails"));
    }
  }
}

// The dry-run log with one-second actions: timeouts fire, waits take their time.
TEST(RealBtcpp, EveryGoldenCaseHasItsDryRunLog) {
  const Schema schema = testing::default_schema();
  for (const std::string& name : golden_cases()) {
    SCOPED_TRACE(name);
    const std::string xml = xml_of(name + ".lf", testing::read_text((kGoldenDir / (name + ".lf")).string()), schema);
    std::string log;
    for (const Scenario& scenario : read_scenarios(kGoldenDir / (name + ".ticks"))) {
      DryRunOptions options;
      if (!scenario.failing.empty()) options.fail_ids = {scenario.failing};
      options.max_msec = 20'000;  // enough for every finite case; a forever loop stops here
      const DryRunResult result = run::dry_run(xml, schema, options);
      ASSERT_NE(result.outcome, Outcome::Error) << result.error;
      log += "# " + (scenario.failing.empty() ? std::string("all actions succeed") : scenario.failing + " always fails") +
             "\n";
      for (const std::string& line : result.log) log += line + "\n";
    }
    const fs::path path = kGoldenDir / (name + ".run");
    if (updating()) std::ofstream(path, std::ios::binary) << log;
    ASSERT_TRUE(fs::exists(path)) << path << " is missing; run with NLBTC_UPDATE_GOLDEN=1 to create it";
    EXPECT_EQ(testing::read_text(path.string()), log) << "golden file " << path.filename() << " differs";
  }
}

// Every seed LF (train and test) that compiles, all actions succeeding and
// each of its node IDs failing in turn, ticks in BT.CPP as the mock ticks it
// (codegen_seed_test checks the mock ticks the LF's actions in order). The
// seed's malformed and off-schema lines are counted, as there.
TEST(RealBtcpp, EverySeedLfTicksInLfOrder) {
  const Schema schema = testing::default_schema();
  int compiled = 0;
  int rejected = 0;
  for (const char* file : {"data/seed/train_data.txt", "data/seed/test_data.txt"}) {
    std::istringstream in(testing::read_text((kSource / file).string()));
    int number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      const std::size_t tab = line.find('\t');
      const std::size_t start = tab != std::string::npos ? tab + 1 : line.find("( seq");
      const std::string where = std::string(file) + ":" + std::to_string(number);
      const SourceFile source(where, start == std::string::npos ? std::string() : line.substr(start));
      DiagnosticList diagnostics;
      ast::Program program = parse_lf(source, diagnostics);
      validate_and_resolve(program, schema, diagnostics);
      if (diagnostics.has_errors()) {
        ++rejected;
        continue;
      }
      ++compiled;
      const std::string xml = emit_xml(program, schema);
      std::set<std::string> ids;
      for (const std::string& tick : testing::mock_tick(xml).ticks) ids.insert(tick.substr(0, tick.find(' ')));
      const auto check = [&](std::vector<std::string> fail) {
        testing::MockBehaviour behaviour;
        for (const std::string& id : fail) behaviour.failures[id] = -1;
        const testing::TickResult mock = testing::mock_tick(xml, behaviour);
        const DryRunResult real = instant_run(xml, schema, fail);
        ASSERT_NE(real.outcome, Outcome::Error) << where << ": " << real.error;
        EXPECT_EQ(real.outcome, mock.success ? Outcome::Success : Outcome::Failure) << where;
        EXPECT_EQ(real.trace, mock.ticks) << where;
      };
      check({});
      for (const std::string& id : ids) check({id});
    }
  }
  EXPECT_EQ(compiled + rejected, 1250);
  EXPECT_GE(compiled, 1220);
}

// examples/mission.xml (what `nlbtc examples/mission.txt` writes) loads and
// ticks every line's subtree in order.
TEST(RealBtcpp, TheExampleMissionRuns) {
  const Schema schema = testing::default_schema();
  const std::string xml = testing::read_text((kSource / "examples" / "mission.xml").string());
  const testing::TickResult mock = testing::mock_tick(xml);
  const DryRunResult real = instant_run(xml, schema);
  ASSERT_EQ(real.outcome, Outcome::Success) << real.error;
  EXPECT_EQ(real.trace, mock.ticks);
  EXPECT_GE(real.trace.size(), 9u);
  const DryRunResult failing = instant_run(xml, schema, {"Gate"});
  EXPECT_EQ(failing.outcome, Outcome::Failure) << failing.error;
}

// Every row of the control-node table, v4 and (where BT.CPP 4.10 reads it) v3.
TEST(RealBtcpp, EveryControlNodeLoadsAndTicks) {
  const Schema schema = testing::default_schema();
  for (const ControlNodeSpec& spec : kControlNodes) {
    std::string lf = "( " + std::string(spec.keyword) + " ";
    for (const ArgSpec& arg : spec.arguments()) lf += arg.kind == ArgKind::Count ? "-1 " : "( 2 s ) ";
    for (int i = 0; i < std::max(spec.min_children, 2) && (spec.is_list() || i < spec.max_children); ++i) {
      lf += "( gate ) ";
    }
    lf += ")";
    SCOPED_TRACE(lf);
    const DryRunResult v4 = run::dry_run(xml_of("row.lf", lf, schema), schema, {.max_msec = 60'000});
    EXPECT_NE(v4.outcome, Outcome::Error) << v4.error;
    // v3 XML is for BT.CPP 3.8; 4.10 reads most of it, with two exceptions checked here:
    // 3.8's Parallel ports (success_threshold) are not 4.10's, and 4.10's loader looks up a
    // ReactiveSequence's children by tag, so it rejects v3's <Action ID=..> there.
    if (!spec.v3_tag.empty()) {
      const DryRunResult v3 = run::dry_run(xml_of("row.lf", lf, schema, XmlFormat::V3), schema, {.max_msec = 60'000});
      if (spec.v4_tag == "Parallel") {
        EXPECT_EQ(v3.outcome, Outcome::Error);
        EXPECT_NE(v3.error.find("success_threshold"), std::string::npos) << v3.error;
      } else if (spec.v4_tag == "ReactiveSequence") {
        EXPECT_EQ(v3.outcome, Outcome::Error);
        EXPECT_NE(v3.error.find("Unknown node type: Action"), std::string::npos) << v3.error;
      } else {
        EXPECT_EQ(v3.outcome, v4.outcome) << v3.error;
        EXPECT_EQ(v3.trace, v4.trace);
      }
    }
  }
}

TEST(RealBtcpp, WaitsAndTimeoutsFollowTheSimulatedClock) {
  const Schema schema = testing::default_schema();
  const std::string find = "( find ( val lambda ( $0 ( \"flare\" ) ) ) )";
  // A 30 s timeout around "keep looking": 30 one-second attempts, then FAILURE at 30 s.
  const std::string timeout = xml_of("t.lf", "( timeout ( 30 s ) ( retry -1 " + find + " ) )", schema);
  const DryRunResult gave_up = run::dry_run(timeout, schema, {.fail_ids = {"Find"}});
  EXPECT_EQ(gave_up.outcome, Outcome::Failure);
  EXPECT_EQ(gave_up.end_msec, 30'000);
  EXPECT_EQ(gave_up.trace.size(), 30u);
  EXPECT_EQ(run::dry_run(timeout, schema).end_msec, 1000);  // found at once

  const std::string waits = xml_of("w.lf", "( seq ( sleep ( 5 s ) ) ( delay ( 1.5 min ) ( gate ) ) )", schema);
  const DryRunResult waited = run::dry_run(waits, schema);
  EXPECT_EQ(waited.outcome, Outcome::Success);
  EXPECT_EQ(waited.end_msec, 5000 + 90'000 + 1000);
  EXPECT_EQ(waited.log.front(), "t=0s      wait 5s");

  // --fail-at: the second step fails, so the fallback's second child runs.
  const std::string fallback = xml_of("f.lf", "( seq ( gate ) ( fallback ( goal ) ( gate ) ) )", schema);
  const DryRunResult second = run::dry_run(fallback, schema, {.fail_at = {2}});
  EXPECT_EQ(second.outcome, Outcome::Success);
  EXPECT_EQ(second.trace, (std::vector<std::string>{"Gate", "Goal", "Gate"}));

  // Forever is stopped at max_msec, reported as still running.
  const std::string forever = xml_of("r.lf", "( repeat -1 ( gate ) )", schema);
  const DryRunResult stopped = run::dry_run(forever, schema, {.max_msec = 10'000});
  EXPECT_EQ(stopped.outcome, Outcome::StillRunning);
  EXPECT_EQ(stopped.end_msec, 10'000);
}

TEST(RealBtcpp, LoadErrorsAreReportedNotThrown) {
  const Schema schema = testing::default_schema();
  const DryRunResult unknown = run::dry_run(
      "<root BTCPP_format=\"4\"><BehaviorTree ID=\"MainTree\"><Teleport/></BehaviorTree></root>", schema);
  EXPECT_EQ(unknown.outcome, Outcome::Error);
  EXPECT_NE(unknown.error.find("Teleport"), std::string::npos) << unknown.error;
  const DryRunResult bad_port = run::dry_run(
      "<root BTCPP_format=\"4\"><BehaviorTree ID=\"MainTree\"><Gate speed=\"2\"/></BehaviorTree></root>", schema);
  EXPECT_EQ(bad_port.outcome, Outcome::Error);
  EXPECT_NE(bad_port.error.find("speed"), std::string::npos) << bad_port.error;
}

}  // namespace
}  // namespace nlbtc
