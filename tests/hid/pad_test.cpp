// Pad reports (express keys, rings, strips, dials) of every family that sends them, on
// reports built from the layout its source documents (named in hid/src/parsers/<family>.cpp
// and hid/src/descriptor.cpp), and through the decoder into PadEvents. The Kamvas 13 Gen 3's
// captioned recording is tested in recordings_test.cpp.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <sstream>

#include "hid/decode.hpp"
#include "hid/descriptor.hpp"
#include "hid/parser.hpp"
#include "hid/strokes.hpp"
#include "support/parsers.hpp"
#include "support/traces.hpp"

using namespace sketch;
using namespace sketch::hid;

namespace {

using test::parser_for;

// The pad frame of `report`, which must be a pad report.
PadFrame pad(PenParser& p, std::vector<std::uint8_t> report) {
  PenFrame f;
  const ReportResult r = p.parse(report, f);
  EXPECT_EQ(r.kind, ReportKind::pad) << r.reason;
  return p.pad_frame();
}

std::vector<std::uint8_t> pth660_descriptor() {
  const auto t = test::load_trace(test::bundled_traces() / "descriptors" / "wacom_pth660_v145_056a_0357.hid.txt");
  return t.devices.empty() ? std::vector<std::uint8_t>{} : t.devices.front().descriptor;
}

std::vector<PadEvent> pad_events(const std::vector<TabletEvent>& events) {
  std::vector<PadEvent> out;
  for (const auto& e : events)
    if (const auto* p = std::get_if<PadEvent>(&e)) out.push_back(*p);
  return out;
}

}  // namespace

TEST(PadDescriptor, Pth660KeysCentreAndRing) {
  const auto bytes = pth660_descriptor();
  auto desc = parse_descriptor(bytes);
  ASSERT_TRUE(desc) << desc.error().reason;
  const auto pads = find_pad_reports(*desc);
  ASSERT_EQ(pads.size(), 1u);
  const PadFields& p = pads.front();
  EXPECT_EQ(p.report_id, 0x11);
  // ExpressKey 0-7 (0xFF0D0910..0917) and Button Center (0xFF0D0995); the eight capacitive
  // sensors (0xFF0D0940..) are not buttons.
  ASSERT_EQ(p.buttons.size(), 9u);
  EXPECT_EQ(p.buttons[0]->usage, 0xff0d0910u);
  EXPECT_EQ(p.buttons[8]->usage, 0xff0d0995u);
  ASSERT_TRUE(p.ring);
  EXPECT_EQ(p.ring->logical_max, 71);
  EXPECT_EQ(p.ring->bit_offset, 24u);  // byte 4 after the ID: 8 keys, 8 sensors, centre + 7 padding
  ASSERT_TRUE(p.ring_status);
  EXPECT_EQ(p.ring_status->bit_offset, 31u);
  EXPECT_FALSE(p.strip);
  // The pen report is not a pad report.
  for (const auto& pen : find_pen_reports(*desc)) EXPECT_NE(pen.report_id, p.report_id);
}

TEST(PadDescriptor, PenOnlyDescriptorsHaveNoPad) {
  for (const char* name : {"Huion_Kamvas_Pro_19_256c_006b.hid.txt", "XPPen_Artist24_28bd_093a.hid.txt"}) {
    SCOPED_TRACE(name);
    const auto t = test::load_trace(test::bundled_traces() / "descriptors" / name);
    ASSERT_FALSE(t.devices.empty());
    auto desc = parse_descriptor(t.devices.front().descriptor);
    ASSERT_TRUE(desc);
    EXPECT_TRUE(find_pad_reports(*desc).empty());
  }
}

TEST(PadDescriptor, GenericParserReadsThePth660Pad) {
  auto p = parser_for("", 0x056a, 0x0357, pth660_descriptor());
  ASSERT_TRUE(p);
  EXPECT_STREQ(p->protocol(), "generic");
  // Keys 1 and 8 down, their sensors touched, the ring untouched (status 0).
  PadFrame a = pad(*p, {0x11, 0x81, 0x81, 0x00, 0x05, 0, 0, 0, 0});
  EXPECT_TRUE(a.has_buttons);
  EXPECT_EQ(a.buttons, 0x81u);
  EXPECT_EQ(a.strip_kind, PadControl::ring);
  EXPECT_EQ(a.strip_value, -1);
  // The centre button (button 8) and a finger on the ring at 70, which hid-wacom turns on
  // the Intuos Pro 2: reversed, then 3/16 of its 72 positions on (13): (71 − 70 + 13) = 14.
  PadFrame b = pad(*p, {0x11, 0x00, 0x00, 0x01, 0x80 | 70, 0, 0, 0, 0});
  EXPECT_EQ(b.buttons, 0x100u);
  EXPECT_EQ(b.strip_value, 14);
  EXPECT_EQ(b.strip_max, 71);
  PenFrame f;
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x11, 0x00}, f).kind, ReportKind::malformed);
}

TEST(PadDescriptor, Pth660TraceDecodesToPadEvents) {
  // A hid-recorder trace with the PTH-660's real descriptor and pad reports as its
  // descriptor lays them out: key 3 pressed and released, the finger on the ring at 10,
  // moved to 12, lifted, the centre button. The ring as hid-wacom turns the Intuos Pro 2's
  // (reversed, 13 of 72 on, wrapping): 10 -> 71 - 10 + 13 - 72 = 2, 12 -> 0.
  const auto desc = pth660_descriptor();
  ASSERT_FALSE(desc.empty());
  std::ostringstream trace;
  trace << "N: Wacom Intuos Pro M\nR: " << desc.size();
  for (auto b : desc) trace << ' ' << std::hex << std::setw(2) << std::setfill('0') << int(b);
  trace << std::dec << "\nI: 3 056a 0357\n";
  const char* reports[] = {"11 04 04 00 00 00 00 00 00", "11 00 00 00 00 00 00 00 00", "11 00 00 00 8a 00 00 00 00",
                           "11 00 00 00 8c 00 00 00 00", "11 00 00 00 0c 00 00 00 00", "11 00 00 01 00 00 00 00 00",
                           "11 00 00 00 00 00 00 00 00"};
  int t = 0;
  for (const char* r : reports) trace << "E: 0.0" << (10000 + 1000 * t++) << " 9 " << r << "\n";
  std::istringstream in(trace.str());
  auto parsed = read_trace(in);
  ASSERT_TRUE(parsed) << parsed.error().reason;
  const Decoded d = decode_trace(*parsed);
  const auto ev = pad_events(d.events);
  struct Want {
    PadControl control;
    int index, value;
  };
  const std::vector<Want> want = {{PadControl::button, 2, 1}, {PadControl::button, 2, 0}, {PadControl::ring, 0, 2},
                                  {PadControl::ring, 0, 0},  {PadControl::ring, 0, -1},  {PadControl::button, 8, 1},
                                  {PadControl::button, 8, 0}};
  ASSERT_EQ(ev.size(), want.size());
  for (std::size_t k = 0; k < ev.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(ev[k].control, want[k].control);
    EXPECT_EQ(ev[k].index, want[k].index);
    EXPECT_EQ(ev[k].value, want[k].value);
    if (ev[k].control == PadControl::ring) {
      EXPECT_EQ(ev[k].max, 71);
    }
  }
  ASSERT_EQ(d.devices.size(), 1u);
}

TEST(PadWacom, Intuos4AndIntuosProLayouts) {
  // Intuos4 M (PTK-640, 2048 levels): report 12, ring byte 1, ring button byte 2 bit 0,
  // keys byte 3 (wacom_intuos_pad: buttons = data[3] << 1 | data[2] & 1).
  auto i4 = parser_for("wacom-intuos", 0x056a, 0x00b9);
  ASSERT_GE(i4->native_ranges().pressure_max, 2047);
  PadFrame a = pad(*i4, {0x0c, 0x80 | 35, 0x01, 0x05, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(a.buttons, (0x05u << 1) | 1u);
  EXPECT_EQ(a.strip_kind, PadControl::ring);
  EXPECT_EQ(a.strip_value, 35);
  EXPECT_EQ(a.strip_max, 71);
  EXPECT_EQ(pad(*i4, {0x0c, 0x23, 0, 0, 0, 0, 0, 0, 0, 0}).strip_value, -1);  // bit 7 clear: no finger
  // Intuos Pro M (PTH-651): report 3, ring byte 2, ring button byte 3 bit 0, keys byte 4.
  auto pro = parser_for("wacom-intuos", 0x056a, 0x0315);
  PadFrame b = pad(*pro, {0x03, 0x00, 0x80 | 71, 0x00, 0x80, 0, 0, 0, 0, 0});
  EXPECT_EQ(b.buttons, 0x100u);
  EXPECT_EQ(b.strip_value, 71);
  PenFrame f;
  EXPECT_EQ(pro->parse(std::vector<std::uint8_t>{0x03, 0x00, 0x80}, f).kind, ReportKind::malformed);
}

TEST(PadWacom, Intuos3TwoStrips) {
  // Intuos3 6x8 (1024 levels): report 12, strips of 13 bits @1 and @3, keys in bytes 5
  // and 6 (wacom_intuos_pad's last branch).
  auto i3 = parser_for("wacom-intuos", 0x056a, 0x00b1);
  ASSERT_LT(i3->native_ranges().pressure_max, 2047);
  PadFrame a = pad(*i3, {0x0c, 0x00, 0x40, 0x10, 0x00, 0x01, 0x12, 0, 0, 0});
  EXPECT_EQ(a.strip_kind, PadControl::strip);
  EXPECT_EQ(a.strip, 0);
  EXPECT_EQ(a.strip_value, 0x40);
  EXPECT_EQ(a.strip2, 1);
  EXPECT_EQ(a.strip2_value, 0x1000);
  EXPECT_EQ(a.strip_max, 0x1fff);
  // buttons = (d6 & 0x10) << 5 | (d5 & 0x10) << 4 | (d6 & 0x0f) << 4 | d5 & 0x0f
  EXPECT_EQ(a.buttons, (0x10u << 5) | (0x02u << 4) | 0x01u);
  // Both strips into events: the second strip is strip 1.
  PadTracker t(1);
  std::vector<TabletEvent> out;
  t.feed(a, 0, out);
  const auto ev = pad_events(out);
  int strips = 0;
  for (const auto& e : ev)
    if (e.control == PadControl::strip) {
      ++strips;
      EXPECT_EQ(e.max, 0x1fff);
    }
  EXPECT_EQ(strips, 2);
  out.clear();
  t.feed(pad(*i3, {0x0c, 0x00, 0x40, 0x00, 0x00, 0x01, 0x12, 0, 0, 0}), 1, out);
  const auto lifted = pad_events(out);
  ASSERT_EQ(lifted.size(), 1u);
  EXPECT_EQ(lifted[0].index, 1);
  EXPECT_EQ(lifted[0].value, -1);
}

TEST(PadWacom, IntuosV2WithoutDescriptor) {
  // Report 0x11 as the PTH-660's descriptor lays it out, for captures without it.
  auto p = parser_for("wacom-intuos-v2", 0x056a, 0x0357);
  PadFrame a = pad(*p, {0x11, 0x10, 0xff, 0x01, 0x80 | 5, 0, 0, 0, 0});
  EXPECT_EQ(a.buttons, 0x110u);  // key 4 and the centre; the sensors of byte 2 are not presses
  EXPECT_EQ(a.strip_value, 71 - 5 + 13 - 72);  // turned as hid-wacom turns it (reversed, 3/16 on)
  EXPECT_EQ(pad(*p, {0x11, 0, 0, 0, 0x05, 0, 0, 0, 0}).strip_value, -1);
}

TEST(PadXpPen, FrameButtonsAndDials) {
  auto p = parser_for("xppen", 0x28bd, 0x0905);
  // Byte 1 0xf0: the frame; keys from byte 2 (LSB = key 1), up to 20.
  PadFrame a = pad(*p, {0x02, 0xf0, 0x01, 0x80, 0x0f, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(a.buttons, 0xf8001u);
  EXPECT_EQ(a.dial, -1);
  // Byte 7: 1 and 2 turn the first dial, 0x10 and 0x20 the second.
  PadFrame cw = pad(*p, {0x02, 0xf0, 0, 0, 0, 0, 0, 0x01, 0, 0, 0, 0});
  EXPECT_EQ(cw.dial, 0);
  EXPECT_EQ(cw.dial_steps, 1);
  EXPECT_EQ(pad(*p, {0x02, 0xf0, 0, 0, 0, 0, 0, 0x02, 0, 0, 0, 0}).dial_steps, -1);
  PadFrame second = pad(*p, {0x02, 0xf0, 0, 0, 0, 0, 0, 0x20, 0, 0, 0, 0});
  EXPECT_EQ(second.dial, 1);
  EXPECT_EQ(second.dial_steps, -1);
  PenFrame f;
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xf0, 0x01}, f).kind, ReportKind::malformed);
  // The pen is still the pen.
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xa1, 0, 0, 0, 0, 0, 0, 0, 0}, f).kind, ReportKind::pen);
  // The variant whose auxiliary report is marked by bit 5.
  auto aux = parser_for("xppen-offset-aux", 0x28bd, 0x0905);
  EXPECT_EQ(pad(*aux, {0x02, 0x20, 0x04, 0, 0, 0, 0, 0, 0, 0}).buttons, 0x04u);
}

TEST(PadKye, ControlReport0x12) {
  auto p = parser_for("kye", 0x0458, 0x5005);
  PadFrame a = pad(*p, {0x12, 0x09, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(a.buttons, 0x09u);
  EXPECT_EQ(a.dial, -1);
  // MousePen M508X: AC Scroll, a signed step count in byte 4.
  PadFrame s = pad(*p, {0x12, 0x00, 0, 0, 0xfe, 0, 0, 0});
  EXPECT_EQ(s.dial, 0);
  EXPECT_EQ(s.dial_steps, -2);
  PenFrame f;
  EXPECT_EQ(p->parse(std::vector<std::uint8_t>{0x12}, f).kind, ReportKind::malformed);
}

// Tool identity and hover distance, where the tablet reports them.
TEST(ToolIdentity, WacomBptDistance) {
  // One by Wacom S (2048 levels): distance_max 63, distance = 63 − byte 8 (wacom_bpt_pen).
  auto p = parser_for("wacom-bpt", 0x056a, 0x037a);
  PenFrame f;
  ASSERT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xe0, 0x4f, 0x01, 0x79, 0x02, 0x00, 0x00, 0x10, 0x00}, f).kind,
            ReportKind::pen);
  EXPECT_EQ(f.distance_max, 63);
  EXPECT_EQ(f.distance, 63 - 0x10);
  // Byte 8 beyond the maximum once the pen presses: distance 0, never negative.
  ASSERT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xe1, 0, 0, 0, 0, 0x07, 0x03, 0x50, 0x00}, f).kind,
            ReportKind::pen);
  EXPECT_EQ(f.distance, 0);
}

TEST(ToolIdentity, WacomIntuosSerialToolIdAndDistance) {
  auto p = parser_for("wacom-intuos", 0x056a, 0x00b1);
  PenFrame f;
  // Enter: tool id (d2 << 4 | d3 >> 4 | (d7 & 0x0f) << 16 | (d8 & 0xf0) << 8) = 0x802, serial
  // ((d3 & 0x0f) << 28 | d4 << 20 | d5 << 12 | d6 << 4 | d7 >> 4) = 0x12345678.
  ASSERT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xc2, 0x80, 0x21, 0x23, 0x45, 0x67, 0x80, 0x00, 0x00}, f).kind,
            ReportKind::pen);
  EXPECT_EQ(f.tool_type, 0x802u);
  EXPECT_EQ(f.serial, 0x12345678u);
  // A pen packet: distance in the top 6 bits of byte 9.
  ASSERT_EQ(p->parse(std::vector<std::uint8_t>{0x02, 0xa0, 0x10, 0x00, 0x10, 0x00, 0x00, 0x00, 0x40, 40 << 2}, f).kind,
            ReportKind::pen);
  EXPECT_EQ(f.distance, 40);
  EXPECT_EQ(f.distance_max, 63);
  EXPECT_EQ(f.tool_type, 0x802u);
  EXPECT_EQ(f.serial, 0x12345678u);
}

TEST(ToolIdentity, Pth660DescriptorAndFixedLayoutAgree) {
  // Report 0x10 of the PTH-660 (27 bytes): in range + sense, distance @16 (Z, counting up
  // to the surface: distance = 63 − 20), serial @17, serial hi @21, tool type @25.
  std::vector<std::uint8_t> r(27, 0);
  r[0] = 0x10, r[1] = 0x60;
  r[2] = 0x00, r[3] = 0x10;               // X 4096
  r[5] = 0x00, r[6] = 0x08;               // Y 2048
  r[16] = 20;
  r[17] = 0x78, r[18] = 0x56, r[19] = 0x34, r[20] = 0x12;
  r[21] = 0x01;
  r[25] = 0x02, r[26] = 0x08;             // 0x802
  auto generic = parser_for("", 0x056a, 0x0357, pth660_descriptor());
  auto fixed = parser_for("wacom-intuos-v2", 0x056a, 0x0357);
  for (PenParser* p : {generic.get(), fixed.get()}) {
    SCOPED_TRACE(p->protocol());
    PenFrame f;
    ASSERT_EQ(p->parse(r, f).kind, ReportKind::pen);
    EXPECT_TRUE(f.in_range);
    EXPECT_EQ(f.x, 4096);
    EXPECT_EQ(f.y, 2048);
    EXPECT_EQ(f.distance, 43);
    EXPECT_EQ(f.distance_max, 63);
    EXPECT_EQ(f.serial, 0x112345678ull);
    EXPECT_EQ(f.tool_type, 0x802u);
  }
}

TEST(ToolIdentity, SamplesCarryThemWithTheirFlags) {
  StrokeSegmenter seg(1, PenRanges{0, 1000, 0, 1000, 1023, {}, {}, "test"}, 0.02);
  std::vector<TabletEvent> out;
  PenFrame f;
  f.in_range = true, f.x = 500, f.y = 500, f.distance = 21, f.distance_max = 63, f.serial = 99, f.tool_type = 0x80a;
  seg.feed(f, 0, out);
  PenFrame plain;
  plain.in_range = true, plain.x = 500, plain.y = 500;
  seg.feed(plain, 1000, out);
  std::vector<Sample> samples;
  for (const auto& e : out)
    if (const auto* s = std::get_if<Sample>(&e)) samples.push_back(*s);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_TRUE(samples[0].flags & kDistance);
  EXPECT_DOUBLE_EQ(samples[0].distance, 21.0 / 63.0);
  EXPECT_TRUE(samples[0].flags & kToolId);
  EXPECT_EQ(samples[0].tool_serial, 99u);
  EXPECT_EQ(samples[0].tool_type, 0x80au);
  EXPECT_FALSE(samples[1].flags & (kDistance | kToolId));
}
