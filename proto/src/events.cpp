#include "sketch/events.hpp"

#include <array>
#include <type_traits>
#include <utility>

namespace sketch {

static_assert(std::is_trivially_copyable_v<TabletEvent>, "tablet events are copied without allocating");

namespace {

template <class E, std::size_t N>
const char* name_of(E value, const std::array<std::pair<E, const char*>, N>& names) {
  for (const auto& [v, n] : names)
    if (v == value) return n;
  return "unknown";
}

template <class E, std::size_t N>
std::optional<E> value_of(std::string_view name, const std::array<std::pair<E, const char*>, N>& names) {
  for (const auto& [v, n] : names)
    if (name == n) return v;
  return std::nullopt;
}

constexpr std::array<std::pair<Tool, const char*>, 2> kTools{{{Tool::pen, "pen"}, {Tool::eraser, "eraser"}}};
constexpr std::array<std::pair<Phase, const char*>, 2> kPhases{
    {{Phase::silhouette, "silhouette"}, {Phase::shading, "shading"}}};
constexpr std::array<std::pair<StrokeEndReason, const char*>, 5> kReasons{{
    {StrokeEndReason::tip_up, "tip_up"},
    {StrokeEndReason::proximity_out, "proximity_out"},
    {StrokeEndReason::tool_change, "tool_change"},
    {StrokeEndReason::device_lost, "device_lost"},
    {StrokeEndReason::end_of_input, "end_of_input"},
}};
constexpr std::array<std::pair<PadControl, const char*>, 4> kControls{{
    {PadControl::button, "button"},
    {PadControl::ring, "ring"},
    {PadControl::strip, "strip"},
    {PadControl::dial, "dial"},
}};

}  // namespace

const char* to_string(Tool tool) { return name_of(tool, kTools); }
const char* to_string(Phase phase) { return name_of(phase, kPhases); }
const char* to_string(StrokeEndReason reason) { return name_of(reason, kReasons); }
const char* to_string(PadControl control) { return name_of(control, kControls); }
std::optional<Tool> parse_tool(std::string_view name) { return value_of(name, kTools); }
std::optional<Phase> parse_phase(std::string_view name) { return value_of(name, kPhases); }
std::optional<StrokeEndReason> parse_stroke_end_reason(std::string_view name) { return value_of(name, kReasons); }
std::optional<PadControl> parse_pad_control(std::string_view name) { return value_of(name, kControls); }

Event to_event(const TabletEvent& event) {
  return std::visit([](const auto& e) -> Event { return e; }, event);
}

int device_of(const Event& event) {
  return std::visit(
      [](const auto& e) -> int {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, DeviceInfo>) return e.id;
        else if constexpr (std::is_same_v<T, PhaseChange> || std::is_same_v<T, Dropped>) return 0;
        else return e.device;
      },
      event);
}

std::int64_t time_of(const TabletEvent& event) {
  return std::visit([](const auto& e) { return e.t_us; }, event);
}

}  // namespace sketch
