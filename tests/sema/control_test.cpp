// Validation of the control nodes (include/nlbtc/control_nodes.hpp): child
// counts, counts that cannot be met, durations (positive, time units only,
// whole milliseconds), placeholders bound to durations; exact diagnostics.
#include <gtest/gtest.h>

#include "diagnose.hpp"
#include "nlbtc/codegen.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

std::string diagnose(const std::string& lf) { return testing::diagnose(lf, testing::default_schema()); }

struct ControlCase {
  const char* name;
  const char* lf;
  const char* expected;
};

const ControlCase kControlCases[] = {
    {"parallel_success_count_above_children", "( parallel 3 1 ( gate ) ( goal ) )",
     "case.lf:1:12: error: parallel success count 3 can never be met: it has 2 children\n"
     "( parallel 3 1 ( gate ) ( goal ) )\n"
     "           ^\n"},
    {"parallel_failure_count_above_children", "( parallel -1 2 ( gate ) )",
     "case.lf:1:15: error: parallel failure count 2 can never be met: it has 1 child\n"
     "( parallel -1 2 ( gate ) )\n"
     "              ^\n"},
    {"parallel_zero_count", "( parallel -1 0 ( gate ) )",
     "case.lf:1:15: error: parallel failure count must be -1 (all children) or at least 1, got 0\n"
     "( parallel -1 0 ( gate ) )\n"
     "              ^\n"},
    {"empty_reactive_list", "( reactive_seq )",
     "case.lf:1:1: error: reactive_seq takes at least 1 child, got 0; write ( reactive_seq NODE+ )\n"
     "( reactive_seq )\n"
     "^~~~~~~~~~~~~~~~\n"},
    {"empty_parallel", "( parallel -1 1 )",
     "case.lf:1:1: error: parallel takes at least 1 child, got 0; write ( parallel SUCC FAIL NODE+ )\n"
     "( parallel -1 1 )\n"
     "^~~~~~~~~~~~~~~~~\n"
     "case.lf:1:15: error: parallel failure count 1 can never be met: it has 0 children\n"
     "( parallel -1 1 )\n"
     "              ^\n"},
    {"zero_duration", "( sleep ( 0 s ) )",
     "case.lf:1:11: error: sleep duration must be positive, got 0 s\n"
     "( sleep ( 0 s ) )\n"
     "          ^~~\n"},
    {"negative_duration", "( timeout ( -2 ) ( gate ) )",
     "case.lf:1:13: error: timeout duration must be positive, got -2\n"
     "( timeout ( -2 ) ( gate ) )\n"
     "            ^~\n"},
    {"length_unit_on_duration", "( timeout ( 3 m ) ( gate ) )",
     "case.lf:1:15: error: timeout duration needs a time unit (ms, s or min), got \"m\", a unit of length\n"
     "( timeout ( 3 m ) ( gate ) )\n"
     "              ^\n"},
    {"angle_unit_on_duration", "( delay ( 90 deg ) ( gate ) )",
     "case.lf:1:14: error: delay duration needs a time unit (ms, s or min), got \"deg\", a unit of angle\n"
     "( delay ( 90 deg ) ( gate ) )\n"
     "             ^~~\n"},
    {"unknown_time_unit", "( delay ( 5 mins ) ( gate ) )",
     "case.lf:1:13: error: unknown time unit \"mins\"; did you mean \"min\"?\n"
     "( delay ( 5 mins ) ( gate ) )\n"
     "            ^~~~\n"},
    {"not_whole_milliseconds", "( sleep ( 0.0001 ) )",
     "case.lf:1:11: error: sleep duration 0.0001 is not a whole number of milliseconds\n"
     "( sleep ( 0.0001 ) )\n"
     "          ^~~~~~\n"},
    {"string_duration", "( timeout ( \"long\" ) ( gate ) )",
     "case.lf:1:13: error: timeout duration must be a duration (a number with ms, s or min), got \"long\"\n"
     "( timeout ( \"long\" ) ( gate ) )\n"
     "            ^~~~~~\n"},
    {"time_unit_on_a_motion_port", "( move ( x lambda ( $0 ( 5 s ) ) ) )",
     "case.lf:1:28: error: \"s\" is a time unit, which only a duration takes (sleep, timeout, delay); this parameter takes m, cm, mm, km, ft, in, yd, deg, rad\n"
     "( move ( x lambda ( $0 ( 5 s ) ) ) )\n"
     "                           ^\n"},
    {"repeat_minus_two", "( repeat -2 ( gate ) )",
     "case.lf:1:10: error: repeat count must be a positive integer or -1 (forever), got -2\n"
     "( repeat -2 ( gate ) )\n"
     "         ^~\n"},
    {"errors_inside_children", "( if ( mvoe ) ( invert ( gate ( x lambda ( $0 ( 1 ) ) ) ) ) )",
     "case.lf:1:8: error: unknown action \"mvoe\"; did you mean \"move\"?\n"
     "( if ( mvoe ) ( invert ( gate ( x lambda ( $0 ( 1 ) ) ) ) ) )\n"
     "       ^~~~\n"
     "case.lf:1:33: error: unknown parameter \"x\" for action \"gate\": it takes no parameters\n"
     "( if ( mvoe ) ( invert ( gate ( x lambda ( $0 ( 1 ) ) ) ) ) )\n"
     "                                ^\n"},
    {"valid_forms", "( seq ( if ( gate ) ( goal ) ) ( while ( gate ) ( goal ) ( gate ) ) ( parallel 2 -1 ( gate ) ( goal ) )"
                    " ( sleep ( 1 min ) ) ( timeout ( 250 ms ) ( gate ) ) ( delay ( s0 ) ( gate ) ) ( repeat -1 ( gate ) )"
                    " ( retry -1 ( once ( force_failure ( gate ) ) ) ) )",
     ""},
};

TEST(ControlSema, EveryRuleReportsItsExactDiagnostics) {
  for (const ControlCase& c : kControlCases) EXPECT_EQ(diagnose(c.lf), c.expected) << c.name;
}

TEST(ControlSema, BoundPlaceholderDurationsAreCheckedAndConverted) {
  const Schema schema = testing::default_schema();
  SourceFile source("case.lf", "( timeout ( s0 ) ( sleep ( s1 ) ) )");
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  const BoundValue values[] = {ast::Number{30, "30", "s"}, ast::Number{1.5, "1.5", ""}};
  bind_placeholders(program, values, diagnostics);
  validate_and_resolve(program, schema, diagnostics);
  ASSERT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
  const std::string xml = emit_xml(program, schema);
  EXPECT_NE(xml.find("<Timeout msec=\"30000\">"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Sleep msec=\"1500\"/>"), std::string::npos) << xml;

  // A length bound to a duration is an error at the placeholder.
  SourceFile wrong("wrong.lf", "( sleep ( s0 ) )");
  DiagnosticList errors;
  ast::Program bad = parse_lf(wrong, errors);
  const BoundValue metres[] = {ast::Number{2, "2", "m"}};
  bind_placeholders(bad, metres, errors);
  validate(bad, schema, errors);
  EXPECT_EQ(render_all(errors, wrong),
            "wrong.lf:1:11: error: sleep duration needs a time unit (ms, s or min), got \"m\", a unit of length\n"
            "( sleep ( s0 ) )\n"
            "          ^~\n");
}

TEST(ControlSema, DurationsConvertToWholeMilliseconds) {
  EXPECT_EQ(duration_msec(5, "s"), 5000);
  EXPECT_EQ(duration_msec(5, ""), 5000);  // a bare number is seconds
  EXPECT_EQ(duration_msec(1.5, "s"), 1500);
  EXPECT_EQ(duration_msec(250, "ms"), 250);
  EXPECT_EQ(duration_msec(1.5, "min"), 90000);
  EXPECT_EQ(duration_msec(0.0015, "s"), std::nullopt);  // 1.5 ms
  EXPECT_EQ(duration_msec(2, "m"), std::nullopt);
  EXPECT_EQ(duration_msec(-1, "s"), -1000);  // the sign is sema's to reject
}

}  // namespace
}  // namespace nlbtc
