// The binary encoding: every event survives a round trip field by field; readers skip
// what they do not know and refuse what is cut short.
#include "proto/wire.hpp"

#include <gtest/gtest.h>

using namespace sketch;
using namespace sketch::wire;

namespace {

Event round_trip(const Event& in) {
  Writer w;
  w.event(in);
  std::vector<Record> recs;
  EXPECT_TRUE(records(w.bytes(), recs));
  EXPECT_EQ(recs.size(), 1u);
  bool known = false;
  auto out = read_event(recs.at(0), known);
  EXPECT_TRUE(known);
  EXPECT_TRUE(out);
  return out ? *out : Event{};
}

// A device record as an older writer made it: its last `cut` bytes gone (the length
// field says so), read back.
DeviceInfo read_cut(const DeviceInfo& device, std::size_t cut) {
  Writer w;
  w.device(device);
  std::vector<std::uint8_t> b = w.bytes();
  b.resize(b.size() - cut);
  b[2] = static_cast<std::uint8_t>(b.size() & 0xff), b[3] = static_cast<std::uint8_t>(b.size() >> 8);
  std::vector<Record> recs;
  bool known = false;
  const auto e = records(b, recs) && !recs.empty() ? read_event(recs.at(0), known) : std::nullopt;
  EXPECT_TRUE(e && std::holds_alternative<DeviceInfo>(*e));
  return e && std::holds_alternative<DeviceInfo>(*e) ? std::get<DeviceInfo>(*e) : DeviceInfo{};
}

}  // namespace

TEST(Wire, EveryEventRoundTrips) {
  DeviceInfo d{5, "Wacom Intuos S", 0x056a, 0x0374, 152.0, 95.0, 4095, 15200, 9500, "generic", true, 2, 4, 1, 2};
  const auto dd = std::get<DeviceInfo>(round_trip(d));
  EXPECT_EQ(dd.id, 5);
  EXPECT_EQ(dd.name, d.name);
  EXPECT_EQ(dd.vendor_id, 0x056a);
  EXPECT_EQ(dd.product_id, 0x0374);
  EXPECT_FLOAT_EQ(float(*dd.width_mm), 152.0f);
  EXPECT_EQ(dd.x_max, 15200);
  EXPECT_EQ(dd.y_max, 9500);
  EXPECT_EQ(dd.max_pressure, 4095);
  EXPECT_EQ(dd.protocol, "generic");  // 1.1 fields
  EXPECT_TRUE(dd.ranges_estimated);
  EXPECT_EQ(dd.pen_buttons, 2);  // 1.2 fields
  EXPECT_EQ(dd.pad_buttons, 4);
  EXPECT_EQ(dd.pad_wheels, 1);
  EXPECT_EQ(dd.pad_strips, 2);
  // A 1.1 daemon's record (no 1.2 bytes; the 1.3 monitor's length byte goes too): the
  // counts read as unknown.
  {
    const DeviceInfo od = read_cut(d, 5);
    EXPECT_EQ(od.protocol, "generic");
    EXPECT_EQ(od.pen_buttons + od.pad_buttons + od.pad_wheels + od.pad_strips, 0);
  }
  // 1.3: the monitor a pen display maps to; a 1.2 record (without it) reads as none, and
  // a length byte that runs past the record as none too, without reading past it.
  {
    DeviceInfo pd = d;
    pd.monitor = "DP-1";
    EXPECT_EQ(std::get<DeviceInfo>(round_trip(pd)).monitor, "DP-1");
    const DeviceInfo older = read_cut(pd, 5);
    EXPECT_EQ(older.pad_strips, 2);
    EXPECT_TRUE(older.monitor.empty());
    EXPECT_TRUE(read_cut(pd, 2).monitor.empty());
  }
  EXPECT_FALSE(std::get<DeviceInfo>(round_trip(DeviceInfo{1, "", 0, 0, {}, {}, 0, 0, 0, "", false})).width_mm);

  Sample s;
  s.device = 5, s.stroke = 9, s.seq = 1234567890123ull, s.t_us = -5, s.x = 0.1, s.y = 0.9, s.pressure = 0.33;
  s.tilt_x = -45.5, s.tilt_y = 10.25, s.buttons = 5, s.tool = Tool::eraser, s.pressure_raw = 70000;
  s.flags = kProximityIn | kTipDown;
  const auto ss = std::get<Sample>(round_trip(s));
  EXPECT_EQ(ss.device, 5);
  EXPECT_EQ(*ss.stroke, 9);
  EXPECT_EQ(ss.seq, s.seq);
  EXPECT_EQ(ss.t_us, -5);
  EXPECT_EQ(ss.x, 0.1);  // f64 on the wire: exact
  EXPECT_EQ(ss.pressure, 0.33);
  EXPECT_EQ(ss.tilt_x, -45.5);  // f32 on the wire: exact for these
  EXPECT_EQ(ss.buttons, 5u);
  EXPECT_EQ(ss.tool, Tool::eraser);
  EXPECT_EQ(ss.pressure_raw, 70000u);
  EXPECT_EQ(ss.flags, s.flags);
  // Smoothed: the raw position travels appended to the record (minor 1.1).
  Sample sm = s;
  sm.flags |= kSmoothed, sm.raw_x = 0.125, sm.raw_y = 0.875;
  const auto sms = std::get<Sample>(round_trip(sm));
  EXPECT_EQ(sms.flags, sm.flags);
  EXPECT_EQ(sms.raw_x, 0.125);
  EXPECT_EQ(sms.raw_y, 0.875);
  // Hover distance and the tool's identity (minor 1.3), after the raw position.
  Sample id = sm;
  id.flags |= kDistance | kToolId, id.distance = 0.375, id.tool_serial = 0x1234abcd5678ull, id.tool_type = 0x802;
  const auto ids = std::get<Sample>(round_trip(id));
  EXPECT_EQ(ids.flags, id.flags);
  EXPECT_EQ(ids.raw_x, 0.125);
  EXPECT_EQ(ids.distance, 0.375);
  EXPECT_EQ(ids.tool_serial, 0x1234abcd5678ull);
  EXPECT_EQ(ids.tool_type, 0x802u);
  Sample only_tool = s;
  only_tool.flags |= kToolId, only_tool.tool_serial = 7, only_tool.tool_type = 0x80a;
  const auto ots = std::get<Sample>(round_trip(only_tool));
  EXPECT_EQ(ots.tool_serial, 7u);
  EXPECT_EQ(ots.tool_type, 0x80au);
  EXPECT_EQ(ots.distance, 0.0);
  s.stroke.reset();
  EXPECT_FALSE(std::get<Sample>(round_trip(s)).stroke);  // hover: stroke 0 on the wire

  const auto se = std::get<StrokeEnd>(round_trip(StrokeEnd{2, 3, 44, StrokeEndReason::device_lost}));
  EXPECT_EQ(se.stroke, 3);
  EXPECT_EQ(se.reason, StrokeEndReason::device_lost);
  EXPECT_EQ(std::get<StrokeBegin>(round_trip(StrokeBegin{2, 3, 40})).t_us, 40);
  EXPECT_TRUE(std::get<Proximity>(round_trip(Proximity{2, 7, true})).in);
  const auto pad = std::get<PadEvent>(round_trip(PadEvent{2, 8, PadControl::strip, 1, -1, 13}));
  EXPECT_EQ(pad.control, PadControl::strip);
  EXPECT_EQ(pad.value, -1);
  EXPECT_EQ(pad.max, 13);
  EXPECT_EQ(std::get<DeviceRemoved>(round_trip(DeviceRemoved{2})).device, 2);
  EXPECT_EQ(std::get<Dropped>(round_trip(Dropped{77})).count, 77u);
  EXPECT_EQ(std::get<Dropped>(round_trip(Dropped{77})).device, 0);
  // 1.4: a tablet whose kernel queue overflowed.
  const auto lost = std::get<Dropped>(round_trip(Dropped{0, 5}));
  EXPECT_EQ(lost.count, 0u);
  EXPECT_EQ(lost.device, 5);
  // A 1.3 daemon's DROPPED (its 8-byte count only): this client's own.
  Writer w;
  w.dropped(Dropped{9, 5});
  std::vector<std::uint8_t> b = w.bytes();
  ASSERT_EQ(b.size(), 4u + 8u + 4u);  // header, u64 count, u32 device
  b.resize(b.size() - 4);
  b[2] = static_cast<std::uint8_t>(b.size() & 0xff), b[3] = static_cast<std::uint8_t>(b.size() >> 8);
  std::vector<Record> recs;
  bool known = false;
  ASSERT_TRUE(records(b, recs));
  const auto old = read_event(recs.at(0), known);
  ASSERT_TRUE(old && std::holds_alternative<Dropped>(*old));
  EXPECT_EQ(std::get<Dropped>(*old).count, 9u);
  EXPECT_EQ(std::get<Dropped>(*old).device, 0);
}

TEST(Wire, ReadersSkipTheUnknownAndRefuseTheShort) {
  Writer w;
  w.stroke_begin({1, 2, 3});
  std::vector<std::uint8_t> bytes = w.bytes();
  // A newer minor version appends a field: ignored.
  bytes.insert(bytes.end(), {0xaa, 0xbb});
  bytes[2] = static_cast<std::uint8_t>(bytes.size());
  std::vector<Record> recs;
  ASSERT_TRUE(records(bytes, recs));
  bool known = false;
  EXPECT_EQ(std::get<StrokeBegin>(*read_event(recs[0], known)).stroke, 2);
  // A record type this reader does not know.
  const std::vector<std::uint8_t> unknown = {0x99, 0x00, 0x06, 0x00, 1, 2};
  ASSERT_TRUE(records(unknown, recs));
  EXPECT_FALSE(read_event(recs[0], known));
  EXPECT_FALSE(known);
  // A 1.2 writer's sample (no appended fields) that sets the new flags by accident: the
  // flags whose fields are missing are cleared, nothing past the record is read.
  w.clear();
  Sample flagged;
  flagged.flags = kTipDown | kDistance | kToolId;
  w.sample(flagged);
  std::vector<std::uint8_t> old(w.bytes().begin(), w.bytes().end() - 20);  // without f64 + u64 + u32
  old[2] = static_cast<std::uint8_t>(old.size());
  ASSERT_TRUE(records(old, recs));
  const auto older = std::get<Sample>(*read_event(recs[0], known));
  EXPECT_EQ(older.flags, std::uint32_t(kTipDown));
  // A sample cut short is malformed, not unknown.
  w.clear();
  w.sample(Sample{});
  std::vector<std::uint8_t> cut(w.bytes().begin(), w.bytes().end() - 4);
  cut[2] = static_cast<std::uint8_t>(cut.size());
  ASSERT_TRUE(records(cut, recs));
  EXPECT_FALSE(read_event(recs[0], known));
  EXPECT_TRUE(known);
  // A length running past the packet.
  EXPECT_FALSE(records(std::vector<std::uint8_t>{0x20, 0x00, 0xff, 0x00}, recs));
}
