// The control and decorator nodes of the LF beyond seq/fallback/repeat/retry,
// as one table: each row names the LF keyword, the BehaviorTree.CPP tag in
// both XML formats, the children it takes and its arguments (counts and
// durations) with the XML port each one is written to. The parser, sema,
// the XML/dot/text writers and `nlbtc run` read this table and nothing
// else, so supporting another node is one grammar rule in grammar/lf.y plus
// one row here (README.md, "Adding a control node").
//
// Standard library only (part of nlbtc_lf_tokens): the text stage, the
// generator and the decoder's constraint can read it without the parser.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace nlbtc {

enum class ArgKind {
  Count,     // an INTEGER token: "( parallel 2 1 ... )"
  Duration,  // "( VALUE )": s<k>, NUMBER or NUMBER TIMEUNIT (ms s min), converted to integer msec
};

// Which counts are meaningful (sema checks them against the node's children).
enum class CountRule {
  AllOrAtMostChildren,  // -1 = every child (as BT.CPP), else 1..number of children
};

struct ArgSpec {
  ArgKind kind = ArgKind::Count;
  std::string_view v4_port;  // the XML attribute in BT.CPP 4
  std::string_view v3_port;  // the XML attribute in BT.CPP 3.8
  std::string_view name;     // for messages, after the keyword: "parallel success count", "timeout duration"
  CountRule count_rule = CountRule::AllOrAtMostChildren;
};

inline constexpr int kAnyNumberOfChildren = -1;

struct ControlNodeSpec {
  std::string_view keyword;  // LF keyword, also a %token spelling in grammar/lf.y
  std::string_view v4_tag;   // BT.CPP 4.10 node ID
  std::string_view v3_tag;   // BT.CPP 3.8 node ID; empty: 3.8 has no such node (--format v3 is an error)
  int min_children = 1;
  int max_children = 1;  // kAnyNumberOfChildren: a list
  std::array<ArgSpec, 2> args{};
  std::size_t arg_count = 0;  // args before the children, in LF order
  std::string_view usage;     // for messages and the README: "( timeout DUR NODE )"
  // The read-back (emit_text): a heading before the children, where {0}, {1}
  // stand for the arguments ("within {0}:"); and for nodes whose children have
  // roles, one label per child position instead ("if:", "then:", "else:").
  std::string_view heading;
  std::array<std::string_view, 3> child_labels{};
  // Written (a leaf of this BT.CPP ID) as the last child when the LF leaves the
  // optional last child out. BT.CPP's IfThenElse and WhileDoElse with two
  // children return FAILURE when the condition fails, so "if you find the
  // buoy, grab it, then surface" would abort the mission whenever the buoy is
  // not there; an operator's "if" without "otherwise" means "otherwise
  // nothing", which is an AlwaysSuccess else-branch.
  std::string_view implicit_last_child;

  std::span<const ArgSpec> arguments() const { return {args.data(), arg_count}; }
  bool is_list() const { return max_children == kAnyNumberOfChildren; }
  bool takes_children(int n) const { return n >= min_children && (is_list() || n <= max_children); }
  // Whether a node with `children` children gets implicit_last_child written after them.
  bool adds_implicit_last_child(std::size_t children) const {
    return !implicit_last_child.empty() && !is_list() && children < static_cast<std::size_t>(max_children);
  }
  // "exactly 1 child", "2 or 3 children", "at least 1 child", "no children".
  std::string children_text() const;
};

namespace control_detail {
inline constexpr ArgSpec count(std::string_view v4_port, std::string_view v3_port, std::string_view name) {
  return ArgSpec{ArgKind::Count, v4_port, v3_port, name, CountRule::AllOrAtMostChildren};
}
inline constexpr ArgSpec duration(std::string_view v4_port, std::string_view v3_port, std::string_view name) {
  return ArgSpec{ArgKind::Duration, v4_port, v3_port, name, CountRule::AllOrAtMostChildren};
}
}  // namespace control_detail

// The table. Order is the order of keywords in the decoder's Terminal numbering
// (Terminal::FirstControl + row), so append new rows at the end.
// v3 tags follow BehaviorTree.CPP 3.8's bt_factory.cpp: it has no Sleep and no
// RunOnce (both new in 4.0); its Parallel counts are success_threshold/failure_threshold.
inline constexpr std::array<ControlNodeSpec, 13> kControlNodes{{
    {"if", "IfThenElse", "IfThenElse", 2, 3, {}, 0, "( if COND THEN [ELSE] )", "", {"if:", "then:", "otherwise:"},
     "AlwaysSuccess"},
    {"while", "WhileDoElse", "WhileDoElse", 2, 3, {}, 0, "( while COND DO [ELSE] )", "",
     {"while this succeeds:", "do:", "otherwise:"}, "AlwaysSuccess"},
    {"reactive_seq", "ReactiveSequence", "ReactiveSequence", 1, kAnyNumberOfChildren, {}, 0,
     "( reactive_seq NODE+ )", "in order, re-checking the earlier steps on every tick:", {}, ""},
    {"reactive_fallback", "ReactiveFallback", "ReactiveFallback", 1, kAnyNumberOfChildren, {}, 0,
     "( reactive_fallback NODE+ )", "try in order, re-checking the earlier ones on every tick:", {}, ""},
    {"parallel", "Parallel", "Parallel", 1, kAnyNumberOfChildren,
     {control_detail::count("success_count", "success_threshold", "success count"),
      control_detail::count("failure_count", "failure_threshold", "failure count")},
     2, "( parallel SUCC FAIL NODE+ )", "at the same time (done when {0} succeed, failed when {1} fail):", {}, ""},
    {"timeout", "Timeout", "Timeout", 1, 1, {control_detail::duration("msec", "msec", "duration")}, 1,
     "( timeout DUR NODE )", "within {0}:", {}, ""},
    {"delay", "Delay", "Delay", 1, 1, {control_detail::duration("delay_msec", "delay_msec", "duration")}, 1,
     "( delay DUR NODE )", "after waiting {0}:", {}, ""},
    {"sleep", "Sleep", "", 0, 0, {control_detail::duration("msec", "", "duration")}, 1, "( sleep DUR )",
     "wait {0}", {}, ""},
    {"invert", "Inverter", "Inverter", 1, 1, {}, 0, "( invert NODE )", "succeed if this fails:", {}, ""},
    {"force_success", "ForceSuccess", "ForceSuccess", 1, 1, {}, 0, "( force_success NODE )",
     "even if it fails:", {}, ""},
    {"force_failure", "ForceFailure", "ForceFailure", 1, 1, {}, 0, "( force_failure NODE )",
     "fail even if it succeeds:", {}, ""},
    {"until_failure", "KeepRunningUntilFailure", "KeepRunningUntilFailure", 1, 1, {}, 0,
     "( until_failure NODE )", "until it fails:", {}, ""},
    {"once", "RunOnce", "", 1, 1, {}, 0, "( once NODE )", "only the first time:", {}, ""},
}};

// The row for an LF keyword, nullptr if none.
const ControlNodeSpec* find_control_node(std::string_view keyword);

// ---- Durations -------------------------------------------------------------
struct TimeUnit {
  std::string_view name;  // canonical LF spelling
  long long msec;         // one of this unit in milliseconds
  std::string_view words;
};
// ms s min, in that order. A duration with no unit is in seconds.
std::span<const TimeUnit> time_units();
const TimeUnit* find_time_unit(std::string_view name);
inline constexpr std::string_view kDefaultTimeUnit = "s";

// `value` in `unit` ("" = seconds) as whole milliseconds; nullopt when the unit
// is not a time unit, or the result is not a whole number of milliseconds
// (within 1e-6) or does not fit a long long. Sign is kept (sema rejects <= 0).
std::optional<long long> duration_msec(double value, std::string_view unit);

}  // namespace nlbtc
