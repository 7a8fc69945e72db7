#include "nlbtc/control_nodes.hpp"

#include <cmath>
#include <limits>

namespace nlbtc {

std::string ControlNodeSpec::children_text() const {
  const auto children = [](int n) { return std::to_string(n) + (n == 1 ? " child" : " children"); };
  if (is_list()) return "at least " + children(min_children);
  if (max_children == 0) return "no children";
  if (min_children == max_children) return "exactly " + children(min_children);
  if (max_children == min_children + 1) return std::to_string(min_children) + " or " + children(max_children);
  return std::to_string(min_children) + " to " + children(max_children);
}

const ControlNodeSpec* find_control_node(std::string_view keyword) {
  for (const ControlNodeSpec& spec : kControlNodes) {
    if (spec.keyword == keyword) return &spec;
  }
  return nullptr;
}

namespace {
constexpr TimeUnit kTimeUnits[] = {
    {"ms", 1, "milliseconds"},
    {"s", 1000, "seconds"},
    {"min", 60'000, "minutes"},
};
}  // namespace

std::span<const TimeUnit> time_units() { return kTimeUnits; }

const TimeUnit* find_time_unit(std::string_view name) {
  for (const TimeUnit& unit : kTimeUnits) {
    if (unit.name == name) return &unit;
  }
  return nullptr;
}

std::optional<long long> duration_msec(double value, std::string_view unit) {
  const TimeUnit* time_unit = find_time_unit(unit.empty() ? kDefaultTimeUnit : unit);
  if (time_unit == nullptr || !std::isfinite(value)) return std::nullopt;
  const double msec = value * static_cast<double>(time_unit->msec);
  const double whole = std::round(msec);
  // 2^53: beyond it a double no longer holds every integer.
  if (std::fabs(whole) > 9007199254740992.0 || std::fabs(msec - whole) > 1e-6) return std::nullopt;
  return static_cast<long long>(whole);
}

}  // namespace nlbtc
