// The vocabulary: names both ways, the C API's numbers, the helpers.
#include "sketch/events.hpp"

#include <gtest/gtest.h>

#include <type_traits>

using namespace sketch;

TEST(Events, NamesRoundTrip) {
  for (auto r : {StrokeEndReason::tip_up, StrokeEndReason::proximity_out, StrokeEndReason::tool_change,
                 StrokeEndReason::device_lost, StrokeEndReason::end_of_input})
    EXPECT_EQ(parse_stroke_end_reason(to_string(r)), r);
  for (auto t : {Tool::pen, Tool::eraser}) EXPECT_EQ(parse_tool(to_string(t)), t);
  for (auto p : {Phase::silhouette, Phase::shading}) EXPECT_EQ(parse_phase(to_string(p)), p);
  for (auto c : {PadControl::button, PadControl::ring, PadControl::strip, PadControl::dial})
    EXPECT_EQ(parse_pad_control(to_string(c)), c);
  EXPECT_STREQ(to_string(StrokeEndReason::device_lost), "device_lost");
  EXPECT_FALSE(parse_stroke_end_reason("lost"));
  EXPECT_FALSE(parse_tool("brush"));
}

TEST(Events, NumbersAreTheCApis) {
  EXPECT_EQ(static_cast<int>(StrokeEndReason::end_of_input), SKETCH_STROKE_END_END_OF_INPUT);
  EXPECT_EQ(static_cast<int>(StrokeEndReason::device_lost), 3);  // the wire's value (docs/protocol.md)
  EXPECT_EQ(static_cast<int>(Tool::eraser), SKETCH_TOOL_ERASER);
  EXPECT_EQ(kTipUp, 8u);
  EXPECT_EQ(kButtonsChange, 32u);
  EXPECT_EQ(static_cast<int>(PadControl::dial), SKETCH_PAD_DIAL);
}

TEST(Events, TabletEventsAreCheapAndCarryTheirDeviceAndTime) {
  EXPECT_TRUE(std::is_trivially_copyable_v<TabletEvent>);
  Sample s;
  s.device = 4, s.t_us = 99;
  const TabletEvent e = s;
  EXPECT_EQ(time_of(e), 99);
  EXPECT_EQ(device_of(to_event(e)), 4);
  EXPECT_EQ(device_of(DeviceInfo{7, "x", 0, 0, {}, {}, 0, 0, 0, "", false}), 7);
  EXPECT_EQ(device_of(PhaseChange{Phase::shading}), 0);
  EXPECT_EQ(time_of(StrokeEnd{1, 2, 33, StrokeEndReason::tip_up}), 33);
}
