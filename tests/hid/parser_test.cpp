// Each protocol family on reports built from its documented layout (the kernel or
// OpenTabletDriver source named in hid/src/parsers/<family>.cpp), plus quirks and strokes.
#include "hid/parser.hpp"

#include <gtest/gtest.h>

#include "hid/strokes.hpp"
#include "support/parsers.hpp"

using namespace sketch;
using namespace sketch::hid;

namespace {

using test::parser_for;

PenFrame parse_ok(PenParser& p, std::vector<std::uint8_t> report) {
  PenFrame f;
  ReportResult r = p.parse(report, f);
  EXPECT_EQ(r.kind, ReportKind::pen) << r.reason;
  return f;
}

}  // namespace

TEST(WacomBpt, ProximityReadyTipAndEraser) {
  auto p = parser_for("wacom-bpt", 0x056a, 0x037a);
  EXPECT_EQ(p->native_ranges().x_max, 15200);
  EXPECT_EQ(p->native_ranges().pressure_max, 2047);
  PenFrame hover = parse_ok(*p, {0x02, 0xe0, 0x4f, 0x01, 0x79, 0x02, 0x00, 0x00, 0x10, 0x00});
  EXPECT_TRUE(hover.in_range);
  EXPECT_FALSE(hover.tip);
  EXPECT_EQ(hover.x, 335);
  EXPECT_EQ(hover.y, 633);
  PenFrame tip = parse_ok(*p, {0x02, 0xe1, 0x10, 0x27, 0x88, 0x13, 0x07, 0x03, 0x00, 0x00});
  EXPECT_TRUE(tip.tip);
  EXPECT_EQ(tip.pressure, 775);
  PenFrame eraser = parse_ok(*p, {0x02, 0xe8, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(eraser.eraser);
  PenFrame out = parse_ok(*p, {0x02, 0x80, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_FALSE(out.in_range);
  PenFrame f;
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xe0}, f).kind, ReportKind::malformed);
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x01, 0x00, 0x00, 0x00}, f).kind, ReportKind::other);
}

TEST(WacomIntuos, EnterPacketsAndExit) {
  auto p = parser_for("wacom-intuos", 0x056a, 0x00b1);
  PenFrame f;
  // A pen packet before any tool entered carries no tool: not a pen frame.
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xa0, 0, 0, 0, 0, 0, 0, 0, 0}, f).kind, ReportKind::other);
  // Enter: tool id 0x802 (pen), serial 0x0abcdef1 (wacom_intuos_inout).
  // Enter: tool id (d2 << 4 | d3 >> 4) = 0x802, a pen; serial from bytes 3-7.
  PenFrame e = parse_ok(*p, {0x02, 0xc2, 0x80, 0x21, 0x23, 0x45, 0x67, 0x80, 0x00, 0x00});
  EXPECT_TRUE(e.in_range);
  EXPECT_FALSE(e.eraser);
  EXPECT_EQ(e.serial, (0x1ull << 28) | (0x23ull << 20) | (0x45ull << 12) | (0x67ull << 4) | 0x8);
  // General pen packet: X = (be16 @2 << 1) | (d9 >> 1 & 1), pressure = d6<<3 | (d7 & 0xc0)>>5 | d1&1,
  // halved because the Intuos3 has 1023 levels.
  PenFrame g = parse_ok(*p, {0x02, 0xa1, 0x12, 0x34, 0x0a, 0xbc, 0x40, 0xc0, 0x40 | 0x80, 0x03});
  EXPECT_EQ(g.x, (0x1234 << 1) | 1);
  EXPECT_EQ(g.y, (0x0abc << 1) | 1);
  EXPECT_EQ(g.pressure, ((0x40 << 3) | (0xc0 >> 5) | 1) >> 1);
  EXPECT_TRUE(g.tip);
  EXPECT_DOUBLE_EQ(g.tilt_x_deg, static_cast<double>((((0xc0 << 1) & 0x7e) | (0xc0 >> 7)) - 64));
  EXPECT_DOUBLE_EQ(g.tilt_y_deg, static_cast<double>((0xc0 & 0x7f) - 64));
  PenFrame x = parse_ok(*p, {0x02, 0x80, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_FALSE(x.in_range);
  // Eraser tool id has bit 3 set (e.g. 0x80a).
  PenFrame er = parse_ok(*p, {0x02, 0xc2, 0x80, 0xa0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(er.eraser);
}

TEST(WacomGraphire, PenEraserAndMouse) {
  auto p = parser_for("wacom-graphire", 0x056a, 0x0061);
  PenFrame pen = parse_ok(*p, {0x02, 0x91, 0x35, 0x04, 0x00, 0x02, 0xc2, 0x00});
  EXPECT_TRUE(pen.in_range);
  EXPECT_TRUE(pen.tip);
  EXPECT_FALSE(pen.eraser);
  EXPECT_EQ(pen.x, 0x0435);
  EXPECT_EQ(pen.pressure, 194);
  PenFrame er = parse_ok(*p, {0x02, 0xa0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(er.eraser);
  PenFrame f;
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xc0, 0, 0, 0, 0, 0, 0}, f).kind, ReportKind::other);
}

TEST(WacomPenPartner, SignedPressure) {
  auto p = parser_for("wacom-penpartner", 0x056a, 0x0000);
  PenFrame f = parse_ok(*p, {0x01, 0x10, 0x00, 0x20, 0x00, 0x80, 0x00, 0x00});
  EXPECT_TRUE(f.in_range);
  EXPECT_EQ(f.pressure, 127);
  EXPECT_TRUE(f.tip);  // (s8)0 > -127
  PenFrame up = parse_ok(*p, {0x01, 0x10, 0x00, 0x20, 0x00, 0x80, 0x81, 0x00});
  EXPECT_FALSE(up.tip);  // (s8)0x81 = -127
}

TEST(HuionV1, InvertedInRange) {
  auto p = parser_for("huion-v1");
  EXPECT_FALSE(parse_ok(*p, {0x07, 0xc0, 0, 0, 0, 0, 0, 0}).in_range);
  PenFrame in = parse_ok(*p, {0x07, 0x81, 0x00, 0x7d, 0x20, 0x4e, 0xff, 0x07});
  EXPECT_TRUE(in.in_range);
  EXPECT_TRUE(in.tip);
  EXPECT_EQ(in.x, 32000);
  EXPECT_EQ(in.y, 20000);
  EXPECT_EQ(in.pressure, 2047);
}

TEST(HuionV2, HighResolutionBytesTiltAndPad) {
  auto p = parser_for("huion-v2", 0x256c, 0x2008);
  // Kamvas 13 Gen 3 caption "Bottom-right": X 58760, Y 33040.
  PenFrame br = parse_ok(*p, {0x08, 0x80, 0x88, 0xe5, 0x10, 0x81, 0, 0, 0, 0, 0, 0, 0x03, 0});
  EXPECT_EQ(br.x, 58760);
  EXPECT_EQ(br.y, 33040);
  // Byte 8 is X bits 16-23 (Kamvas GT191 goes past 65535).
  PenFrame wide = parse_ok(*p, {0x08, 0x80, 0x5e, 0x38, 0xc6, 0x54, 0, 0, 0x01, 0, 0, 0});
  EXPECT_EQ(wide.x, 0x1385e);
  // Tilt: X as sent, Y negated to the firmware-mode sense (hid-uclogic negates it too).
  PenFrame tilt = parse_ok(*p, {0x08, 0x80, 0, 0, 0, 0, 0, 0, 0, 0, 0x09, 0x3c, 0x03, 0});
  EXPECT_DOUBLE_EQ(tilt.tilt_x_deg, 9);
  EXPECT_DOUBLE_EQ(tilt.tilt_y_deg, -60);
  PenFrame f;
  // Frame sub-reports are the pad's: buttons (bitmap from byte 4), strip (byte 5, 0 = off),
  // dial (byte 3 its number, byte 5 the direction).
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x08, 0xe0, 0x01, 0x01, 0x20, 0x01, 0, 0, 0, 0, 0, 0}, f).kind,
            ReportKind::pad);
  EXPECT_TRUE(p->pad_frame().has_buttons);
  EXPECT_EQ(p->pad_frame().buttons, 0x120u);
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x08, 0xf0, 0x01, 0x01, 0x00, 0x05, 0, 0, 0, 0, 0, 0}, f).kind,
            ReportKind::pad);
  EXPECT_EQ(p->pad_frame().strip, 0);
  EXPECT_EQ(p->pad_frame().strip_value, 5);
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x08, 0xf0, 0x01, 0x01, 0x00, 0x00, 0, 0, 0, 0, 0, 0}, f).kind,
            ReportKind::pad);
  EXPECT_EQ(p->pad_frame().strip_value, -1);
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x08, 0xf1, 0x01, 0x02, 0x00, 0x02, 0, 0, 0, 0, 0, 0}, f).kind,
            ReportKind::pad);
  EXPECT_EQ(p->pad_frame().dial, 1);
  EXPECT_EQ(p->pad_frame().dial_steps, -1);
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x08, 0xf1, 0x01, 0x00, 0x00, 0x01, 0, 0, 0, 0, 0, 0}, f).kind,
            ReportKind::malformed);
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x08, 0xe3, 0x01, 0x01, 0x20, 0, 0, 0, 0, 0, 0, 0}, f).kind,
            ReportKind::other);
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x78, 0xcc, 0x00, 0x08}, f).kind, ReportKind::malformed);
  PenFrame b3 = parse_ok(*p, {0x08, 0x88, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(b3.barrel3);
}

TEST(XpPenV2, LayoutAndFrameReports) {
  auto p = parser_for("xppen-v2", 0x28bd, 0x0905);
  PenFrame f = parse_ok(*p, {0x02, 0xa1, 0x38, 0x63, 0x03, 0x3e, 0xff, 0x1f, 0xc4, 0x3c});
  EXPECT_TRUE(f.in_range);
  EXPECT_TRUE(f.tip);
  EXPECT_EQ(f.x, 25400);
  EXPECT_EQ(f.pressure, 8191);
  EXPECT_DOUBLE_EQ(f.tilt_x_deg, -60);
  EXPECT_FALSE(parse_ok(*p, {0x02, 0xc0, 0, 0, 0, 0, 0, 0, 0, 0}).in_range);
  PenFrame g;
  // The frame report is the pad's (tests/hid/pad_test.cpp reads it).
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xf0, 0, 0, 0, 0, 0, 0, 0, 0}, g).kind, ReportKind::pad);
}

TEST(Generic, QuirksRemapFirmwareButtons) {
  // XP-Pen Artist 24 sends its second button as Eraser (heyzec/udev-hid-bpf XPPen__Artist24).
  const std::vector<std::uint8_t> desc = {
      0x05, 0x0d, 0x09, 0x02, 0xa1, 0x01, 0x85, 0x07, 0x09, 0x20, 0xa1, 0x00, 0x09, 0x42, 0x09, 0x44,
      0x09, 0x45, 0x09, 0x32, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x04, 0x81, 0x02, 0x95, 0x04,
      0x81, 0x03, 0x05, 0x01, 0x09, 0x30, 0x09, 0x31, 0x26, 0xff, 0x7f, 0x75, 0x10, 0x95, 0x02, 0x81,
      0x02, 0x05, 0x0d, 0x09, 0x30, 0x26, 0xff, 0x1f, 0x95, 0x01, 0x81, 0x02, 0xc0, 0xc0};
  auto artist = parser_for("", 0x28bd, 0x093a, desc);
  PenFrame f = parse_ok(*artist, {0x07, 0x0c, 0, 0, 0, 0, 0, 0});  // eraser bit + in range
  EXPECT_FALSE(f.eraser);
  EXPECT_TRUE(f.barrel2);
  // The same descriptor on a device without the quirk: the eraser is the eraser.
  auto plain = parser_for("", 0x28bd, 0x0042, desc);
  EXPECT_TRUE(parse_ok(*plain, {0x07, 0x0c, 0, 0, 0, 0, 0, 0}).eraser);
}

TEST(ParamStrings, UcLogicV1AndV2) {
  // DIGImend/tablets probe.txt: Huion 580 string 100, HS610 string 200.
  auto v1 = parse_param_string(ParamString::uclogic_v1, std::vector<std::uint8_t>{0x12, 0x03, 0x00, 0x7d, 0x20, 0x4e, 0x03, 0x00, 0xff,
                                                              0x07, 0xa0, 0x0f});
  ASSERT_TRUE(v1);
  EXPECT_EQ(v1->x_max, 32000);
  EXPECT_EQ(v1->y_max, 20000);
  EXPECT_EQ(v1->pressure_max, 2047);
  EXPECT_NEAR(*v1->width_mm, 32000 / 4000.0 * 25.4, 1e-9);
  auto v2 = parse_param_string(ParamString::uclogic_v2, std::vector<std::uint8_t>{0x13, 0x03, 0x70, 0xc6, 0x00, 0x06, 0x7c, 0x00, 0xff, 0x1f,
                                                              0xd8, 0x13, 0x03, 0x0d, 0x10, 0x01, 0x04, 0x3c, 0x3e});
  ASSERT_TRUE(v2);
  EXPECT_EQ(v2->x_max, 50800);
  EXPECT_EQ(v2->y_max, 31750);
  EXPECT_EQ(v2->pressure_max, 8191);
  EXPECT_NEAR(*v2->width_mm, 254.0, 1e-9);
  EXPECT_FALSE(parse_param_string(ParamString::uclogic_v2, std::vector<std::uint8_t>{0x04, 0x03, 0x48, 0x00}));
}

TEST(Ranges, DeviceTableBeatsParameterStringBeatsDescriptor) {
  PenRanges desc;
  desc.x_max = 32767, desc.y_max = 32767, desc.pressure_max = 1023, desc.source = "report descriptor";
  PenRanges param;
  param.x_max = 40000, param.y_max = 25000, param.pressure_max = 2047, param.source = "parameter string 100";
  EXPECT_EQ(resolve_ranges(desc, nullptr, std::nullopt, "generic").x_max, 32767);
  EXPECT_EQ(resolve_ranges(desc, nullptr, param, "generic").x_max, 40000);
  const DeviceEntry* g430 = find_device(0x28bd, 0x0075);  // quirk: pressure really 2047
  ASSERT_NE(g430, nullptr);
  PenRanges r = resolve_ranges(desc, g430, std::nullopt, "generic");
  EXPECT_EQ(r.pressure_max, 2047);
  EXPECT_EQ(r.source, "device table");
}

// A vendor protocol's entry gives the vendor mode's maxima; the firmware-mode report the
// descriptor describes keeps its own (the Artist Pro 16 Gen2: 68920 x 43078 and 16383
// levels in vendor mode, 32767 x 32767 in the descriptor), and the entry's size.
TEST(Ranges, VendorMaximaAreNotTheDescriptorsReport) {
  const DeviceEntry* pro16 = find_device(0x28bd, 0x095b);
  ASSERT_NE(pro16, nullptr);
  ASSERT_TRUE(pro16->x_max && pro16->width_mm);
  PenRanges desc;
  desc.x_max = 32767, desc.y_max = 32767, desc.pressure_max = 16383, desc.source = "report descriptor";
  const PenRanges firmware = resolve_ranges(desc, pro16, std::nullopt, "generic");
  EXPECT_EQ(firmware.x_max, 32767);
  EXPECT_EQ(firmware.y_max, 32767);
  EXPECT_EQ(firmware.source, "report descriptor");
  EXPECT_EQ(firmware.width_mm, *pro16->width_mm);
  const PenRanges vendor = resolve_ranges(desc, pro16, std::nullopt, pro16->protocol);
  EXPECT_EQ(vendor.x_max, *pro16->x_max);
  EXPECT_EQ(vendor.y_max, *pro16->y_max);
}

// ---- strokes

namespace {
PenFrame frame(bool in_range, bool tip, std::int64_t x = 100, std::int64_t p = 500, bool eraser = false) {
  PenFrame f;
  f.in_range = in_range, f.tip = tip, f.x = x, f.y = x, f.pressure = p, f.eraser = eraser;
  return f;
}
PenRanges ranges() {
  PenRanges r;
  r.x_max = r.y_max = 1000, r.pressure_max = 1000;
  return r;
}
enum class T { sample, stroke_begin, stroke_end, proximity_in, proximity_out };
T type_of(const sketch::TabletEvent& e) {
  if (std::holds_alternative<sketch::Sample>(e)) return T::sample;
  if (std::holds_alternative<sketch::StrokeBegin>(e)) return T::stroke_begin;
  if (std::holds_alternative<sketch::StrokeEnd>(e)) return T::stroke_end;
  return std::get<sketch::Proximity>(e).in ? T::proximity_in : T::proximity_out;
}
std::vector<T> types(const std::vector<sketch::TabletEvent>& ev) {
  std::vector<T> t;
  for (const auto& e : ev) t.push_back(type_of(e));
  return t;
}
const sketch::Sample& sample(const sketch::TabletEvent& e) { return std::get<sketch::Sample>(e); }
sketch::StrokeEndReason end_reason(const sketch::TabletEvent& e) { return std::get<sketch::StrokeEnd>(e).reason; }
}  // namespace

TEST(Strokes, TipDownUpProximity) {
  StrokeSegmenter s(1, ranges());
  std::vector<sketch::TabletEvent> ev;
  s.feed(frame(true, false), 0, ev);
  s.feed(frame(true, true), 10, ev);
  s.feed(frame(true, true, 200), 20, ev);
  s.feed(frame(true, false), 30, ev);
  s.feed(frame(false, false), 40, ev);
  EXPECT_EQ(types(ev), (std::vector<T>{T::proximity_in, T::sample, T::stroke_begin, T::sample, T::sample,
                                        T::stroke_end, T::sample, T::proximity_out}));
  EXPECT_FALSE(sample(ev[1]).stroke);
  EXPECT_EQ(*sample(ev[3]).stroke, 1);
  EXPECT_DOUBLE_EQ(sample(ev[4]).x, 0.2);
  EXPECT_DOUBLE_EQ(sample(ev[4]).pressure, 0.5);
  EXPECT_EQ(end_reason(ev[5]), StrokeEndReason::tip_up);
  EXPECT_TRUE(sample(ev[3]).flags & kTipDown);
  EXPECT_TRUE(sample(ev[1]).flags & kProximityIn);
}

TEST(Strokes, ProximityOutToolChangeAndLossEndTheStroke) {
  StrokeSegmenter s(1, ranges());
  std::vector<sketch::TabletEvent> ev;
  s.feed(frame(true, true), 0, ev);
  s.feed(frame(false, false), 10, ev);  // lifted out of range without tip up
  ASSERT_EQ(type_of(ev[ev.size() - 2]), T::stroke_end);
  EXPECT_EQ(end_reason(ev[ev.size() - 2]), StrokeEndReason::proximity_out);
  ev.clear();
  s.feed(frame(true, true), 20, ev);
  s.feed(frame(true, true, 100, 500, true), 30, ev);  // flipped to the eraser
  bool tool_end = false;
  for (const auto& e : ev) tool_end = tool_end || (type_of(e) == T::stroke_end && end_reason(e) == StrokeEndReason::tool_change);
  EXPECT_TRUE(tool_end);
  EXPECT_EQ(sample(ev.back()).tool, sketch::Tool::eraser);
  ev.clear();
  s.finish(40, StrokeEndReason::device_lost, ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(type_of(ev[0]), T::stroke_end);
  EXPECT_EQ(end_reason(ev[0]), StrokeEndReason::device_lost);
  EXPECT_FALSE(s.stroke_open());
}

TEST(Strokes, PressureThresholdWithoutTipBit) {
  StrokeSegmenter s(1, ranges(), 0.02);
  std::vector<sketch::TabletEvent> ev;
  PenFrame f = frame(true, false, 100, 10);
  f.has_tip_bit = false;
  s.feed(f, 0, ev);  // 1 %: resting noise, not a tip down
  EXPECT_FALSE(s.stroke_open());
  f.pressure = 30;
  s.feed(f, 10, ev);
  EXPECT_TRUE(s.stroke_open());
}

TEST(Strokes, ClampsAndMakesTimeMonotonic) {
  StrokeSegmenter s(1, ranges());
  std::vector<sketch::TabletEvent> ev;
  s.feed(frame(true, true, 1200, 5000), 1000, ev);  // firmware beyond its range
  s.feed(frame(true, true), 10, ev);                 // the clock restarted
  EXPECT_DOUBLE_EQ(sample(ev[2]).x, 1.0);
  EXPECT_DOUBLE_EQ(sample(ev[2]).pressure, 1.0);
  EXPECT_GT(sketch::time_of(ev.back()), 1000);
  EXPECT_EQ(s.stats().timestamp_restarts, 1u);
  EXPECT_GE(s.stats().clamped, 2u);
}
