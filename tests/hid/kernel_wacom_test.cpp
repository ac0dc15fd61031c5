// Wacom tablets as hid-wacom reads them: the sequences of the kernel's own Wacom tests
// (tools/testing/selftests/hid/tests/test_wacom_generic.py) and the pad of every Wacom
// descriptor we have, each report built from the descriptor's field layout by
// tests/support/hid_encoder.hpp (a descriptor walk of its own, not the decoder's).
//
// What hid-wacom does with a pad (drivers/hid/wacom_wac.c, wacom_wac_pad_usage_mapping
// and wacom_wac_pad_event), written out here as the test's expectations:
// - ExpressKeys (usages ff0d0910-091f) and the Home/Up/Down/Left/Right/Center buttons
//   (ff0d0990-0995) are numbered buttons in the descriptor's order: BTN_0, BTN_1, ...
//   The touch on/off, control-panel, on-screen-keyboard and button-config keys
//   (ff0d0981-0983, 0986) get key codes of their own; ours number them after the
//   numbered ones, in the descriptor's order.
// - The TouchRing (ff0d0138) is reversed (logical max − value) on the Intuos Pro 2
//   (056a:0357, 0358, 0392) and the MobileStudio Pro (034d, 034e, 0398, 0399, 03aa);
//   its origin is then turned by 3/16 of its range on the Intuos Pro 2, 1/2 on the
//   MobileStudio Pro and 1/4 on every other tablet, wrapping within the range
//   (wacom_offset_rotation: range = max − min + 1, value += num·range/denom in integer
//   arithmetic). TouchRingStatus 0 is the finger off the ring (our −1).
#include <gtest/gtest.h>

#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hid/decode.hpp"
#include "hid/trace.hpp"
#include "support/hid_encoder.hpp"
#include "support/report_feeder.hpp"

using namespace sketch;
namespace enc = sketch::test::hidenc;

namespace {

std::filesystem::path source_dir() { return std::filesystem::path(SKETCH_SOURCE_DIR) / "tests/data"; }

hid::TraceDevice load(const std::filesystem::path& p) {
  const auto t = hid::read_trace_file(p.string());
  if (!t || t->devices.empty()) throw std::runtime_error(p.string() + ": does not read");
  return t->devices.front();
}

// hid-wacom's equivalent usage (wacom_equivalent_usage): Wacom's page ff0d maps its
// sub-pages onto the standard ones — ff0d0130 is Generic Desktop X, ff0d0042 Tip Switch —
// except its pad, button, digitizer and digitizer-info sub-pages (ff0d04xx, 09xx, 0dxx,
// 10xx) and Sense.
std::uint32_t equivalent(std::uint32_t u) {
  if ((u >> 16) != 0xff0d) return u;
  const std::uint32_t sub = (u >> 8) & 0xff, id = u & 0xff;
  if (sub == 0x04 || sub == 0x09 || sub == 0x0d || sub == 0x10 || u == 0xff0d0036) return u;
  return ((sub == 0 ? 0x0du : sub) << 16) | id;
}

using Decoder = test::ReportFeeder;

std::vector<PadEvent> pads(const std::vector<TabletEvent>& ev) {
  std::vector<PadEvent> out;
  for (const auto& e : ev)
    if (const auto* p = std::get_if<PadEvent>(&e)) out.push_back(*p);
  return out;
}

// ---------------------------------------------------------------------------------------
// The pad of every Wacom descriptor: each button alone, the ring over its whole range.

struct PadLayout {
  const enc::Report* report = nullptr;
  std::vector<const enc::Field*> buttons;  // in hid-wacom's numbering (see the top)
  const enc::Field *ring = nullptr, *ring_status = nullptr;
};

PadLayout pad_layout(const std::vector<enc::Report>& reports) {
  PadLayout out;
  for (const auto& r : reports) {
    PadLayout l;
    l.report = &r;
    std::vector<const enc::Field*> named;
    for (const auto& f : r.fields) {
      if (f.constant || !f.variable) continue;
      const std::uint32_t u = f.usage;
      if ((u >= 0xff0d0910 && u <= 0xff0d091f) || (u >= 0xff0d0990 && u <= 0xff0d0995)) l.buttons.push_back(&f);
      if ((u >= 0xff0d0981 && u <= 0xff0d0983) || u == 0xff0d0986) named.push_back(&f);
      if (u == 0xff0d0138) l.ring = &f;
      if (u == 0xff0d0139) l.ring_status = &f;
    }
    l.buttons.insert(l.buttons.end(), named.begin(), named.end());
    if (!l.buttons.empty() || l.ring) return l;
  }
  return out;
}

// wacom_offset_rotation after the reversal, for this tablet.
int kernel_ring(std::uint32_t pid, int value, int lmin, int lmax) {
  const std::set<std::uint32_t> pro2 = {0x357, 0x358, 0x392}, mobile = {0x34d, 0x34e, 0x398, 0x399, 0x3aa};
  int num = 1, denom = 4;
  if (pro2.count(pid) || mobile.count(pid)) {
    value = lmax - value;
    num = pro2.count(pid) ? 3 : 1, denom = pro2.count(pid) ? 16 : 2;
  }
  const int range = lmax - lmin + 1;
  value += num * range / denom;
  if (value > lmax) value -= range;
  else if (value < lmin) value += range;
  return value;
}

std::vector<std::filesystem::path> wacom_descriptors() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "traces/descriptors")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("Wacom_", 0) == 0 || n.rfind("wacom_", 0) == 0) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// Every Wacom descriptor's pad: each button pressed alone is the button hid-wacom numbers
// it, released when the report clears; the ring reports each of its positions as
// hid-wacom turns it, and the finger leaving is −1. Descriptors of the vendor protocol
// (Intuos3, Intuos5: opaque) and pen-only tablets (Wacom One) have no pad fields.
TEST(KernelWacomPad, EveryDescriptorsPadAsHidWacomNumbersAndTurnsIt) {
  int buttons_tested = 0, rings_tested = 0;
  std::set<std::string> with_pad;
  for (const auto& path : wacom_descriptors()) {
    SCOPED_TRACE(path.filename().string());
    const auto dev = load(path);
    const auto reports = enc::input_reports(dev.descriptor);
    const PadLayout pad = pad_layout(reports);
    if (!pad.report) continue;
    with_pad.insert(path.filename().string());
    Decoder dec(dev);
    auto report = [&](const std::function<std::int64_t(const enc::Field&)>& v) {
      return enc::encode(*pad.report, [&](std::uint32_t u) -> std::int64_t {
        for (const auto& f : pad.report->fields)
          if (f.usage == u) return v(f);
        return 0;
      });
    };
    (void)dec.feed(report([](const enc::Field&) { return 0; }));
    for (std::size_t k = 0; k < pad.buttons.size(); ++k) {
      const enc::Field* b = pad.buttons[k];
      const auto down = pads(dec.feed(report([&](const enc::Field& f) { return &f == b ? 1 : 0; })));
      ASSERT_EQ(down.size(), 1u) << "button " << k << " (usage " << fmt::format("{:08x}", b->usage) << ")";
      EXPECT_EQ(down[0].control, PadControl::button);
      EXPECT_EQ(down[0].index, static_cast<int>(k));
      EXPECT_EQ(down[0].value, 1);
      const auto up = pads(dec.feed(report([](const enc::Field&) { return 0; })));
      ASSERT_EQ(up.size(), 1u);
      EXPECT_EQ(up[0].index, static_cast<int>(k));
      EXPECT_EQ(up[0].value, 0);
      ++buttons_tested;
    }
    if (pad.ring) {
      const int lmin = static_cast<int>(pad.ring->logical_min), lmax = static_cast<int>(pad.ring->logical_max);
      for (int v = lmin; v <= lmax; ++v) {
        const auto ev = pads(dec.feed(report([&](const enc::Field& f) -> std::int64_t {
          if (&f == pad.ring) return v;
          return &f == pad.ring_status ? 1 : 0;
        })));
        ASSERT_EQ(ev.size(), 1u) << "ring at " << v;
        EXPECT_EQ(ev[0].control, PadControl::ring);
        EXPECT_EQ(ev[0].value, kernel_ring(*dev.product_id, v, lmin, lmax) - lmin) << "ring at " << v;
        EXPECT_EQ(ev[0].max, lmax - lmin);
        ++rings_tested;
      }
      const auto off = pads(dec.feed(report([&](const enc::Field& f) -> std::int64_t {
        return &f == pad.ring ? lmax : 0;  // status 0: the finger left
      })));
      ASSERT_EQ(off.size(), 1u);
      EXPECT_EQ(off[0].value, -1);
    }
  }
  // The PTH-660 (8 ExpressKeys, the ring's centre, the ring of 72), the Intuos S (4 keys)
  // and the Cintiq Pro 16 (its 4 named keys).
  EXPECT_EQ(with_pad.size(), 3u);
  EXPECT_EQ(buttons_tested, 9 + 4 + 4);
  EXPECT_EQ(rings_tested, 72);
}

// ---------------------------------------------------------------------------------------
// test_wacom_generic.py's sequences.

namespace {

// BaseTablet.create_report's values by (equivalent) usage.
struct PenReport {
  std::int64_t x = 0, y = 0, pressure = 0;
  bool barrel = false, barrel2 = false;
  bool in_range = false, sense = false;  // ProximityState.fill: IN_RANGE sets both
  std::int64_t serial = 0, tooltype = 0;
  std::int64_t value(std::uint32_t usage) const {
    switch (equivalent(usage)) {
      case 0x010030: return x;
      case 0x010031: return y;
      case 0x0d0030: return pressure;
      case 0x0d0042: return pressure > 0;  // tipswitch = pressure > 0
      case 0x0d0044: return barrel;
      case 0x0d005a: return barrel2;
      case 0x0d0032: return in_range;
      case 0xff0d0036: return sense;
      case 0x0d005b: return serial & 0xffffffff;
      case 0x0d005c: return (serial >> 32) & 0xffffffff;
      case 0x0d0077: return tooltype;
      default: return 0;
    }
  }
};

struct Tablet {
  hid::TraceDevice dev;
  std::vector<enc::Report> reports;
  const enc::Report* pen = nullptr;
  explicit Tablet(const std::filesystem::path& p) : dev(load(p)), reports(enc::input_reports(dev.descriptor)) {
    for (const auto& r : reports)
      for (const auto& f : r.fields)
        if (equivalent(f.usage) == 0x0d0042 && !pen) pen = &r;  // the stylus report (not the mouse's)
    if (!pen) throw std::runtime_error(p.string() + ": no pen report");
  }
  std::vector<std::uint8_t> report(const PenReport& p) const {
    return enc::encode(*pen, [&](std::uint32_t u) { return p.value(u); });
  }
  const enc::Field& field(std::uint32_t equivalent_usage) const {
    for (const auto& f : pen->fields)
      if (equivalent(f.usage) == equivalent_usage) return f;
    throw std::runtime_error("no such field");
  }
};

struct Seen {
  bool proximity_in = false, proximity_out = false, stroke_begin = false, stroke_end = false;
  std::optional<Sample> sample;
};

Seen seen(const std::vector<TabletEvent>& ev) {
  Seen s;
  for (const auto& e : ev) {
    if (const auto* p = std::get_if<Proximity>(&e)) (p->in ? s.proximity_in : s.proximity_out) = true;
    if (std::holds_alternative<StrokeBegin>(e)) s.stroke_begin = true;
    if (std::holds_alternative<StrokeEnd>(e)) s.stroke_end = true;
    if (const auto* x = std::get_if<Sample>(&e)) s.sample = *x;
  }
  return s;
}

std::vector<std::filesystem::path> sanity_tablets() {
  return {source_dir() / "kernel-tablets/wacom_opaque_056a_9999.hid.txt",
          source_dir() / "kernel-tablets/wacom_opaque_ctl_056a_9999.hid.txt",
          source_dir() / "traces/descriptors/wacom_pth660_v145_056a_0357.hid.txt"};
}

}  // namespace

// test_sanity (TestOpaqueTablet and its subclasses): the pen comes in touching at
// (100, 200) — BTN_TOOL_PEN, X, Y, BTN_TOUCH; lifts at (110, 220) — BTN_TOUCH 0; leaves —
// BTN_TOOL_PEN 0; and a report while out of range gives no event at all.
TEST(KernelWacomGeneric, Sanity) {
  for (const auto& path : sanity_tablets()) {
    SCOPED_TRACE(path.filename().string());
    Tablet t(path);
    Decoder dec(t.dev);
    const auto& fx = t.field(0x010030);
    const auto& fy = t.field(0x010031);
    auto at = [&](const Sample& s, std::int64_t x, std::int64_t y) {
      EXPECT_NEAR(s.x, double(x - fx.logical_min) / double(fx.logical_max - fx.logical_min), 1e-12);
      EXPECT_NEAR(s.y, double(y - fy.logical_min) / double(fy.logical_max - fy.logical_min), 1e-12);
    };
    PenReport p{100, 200, 300, false, false, true, true, 1, 1};
    auto s = seen(dec.feed(t.report(p)));
    EXPECT_TRUE(s.proximity_in);
    EXPECT_TRUE(s.stroke_begin);
    ASSERT_TRUE(s.sample);
    EXPECT_EQ(s.sample->tool, Tool::pen);
    at(*s.sample, 100, 200);
    p.x = 110, p.y = 220, p.pressure = 0;
    s = seen(dec.feed(t.report(p)));
    EXPECT_TRUE(s.stroke_end);
    ASSERT_TRUE(s.sample);
    EXPECT_FALSE(s.sample->stroke);
    at(*s.sample, 110, 220);
    p.x = 120, p.y = 230, p.in_range = p.sense = false, p.serial = p.tooltype = 0;
    s = seen(dec.feed(t.report(p)));
    EXPECT_TRUE(s.proximity_out);
    EXPECT_FALSE(s.sample);
    p.x = 130, p.y = 240;
    EXPECT_TRUE(dec.feed(t.report(p)).empty()) << "a report out of range gives no event";
  }
}

// test_buttons (TestOpaqueCTLTablet, TestPTHX60_Pen): hovering, the primary then the
// secondary barrel button pressed and released — BTN_STYLUS, BTN_STYLUS2 — with the
// pen's serial (MSC_SERIAL 1) on every frame.
TEST(KernelWacomGeneric, Buttons) {
  for (const auto& path : {sanity_tablets()[1], sanity_tablets()[2]}) {
    SCOPED_TRACE(path.filename().string());
    Tablet t(path);
    Decoder dec(t.dev);
    PenReport p{100, 200, 0, false, false, true, true, 1, 1};
    auto s = seen(dec.feed(t.report(p)));
    ASSERT_TRUE(s.proximity_in && s.sample);
    EXPECT_EQ(s.sample->buttons, 0u);
    EXPECT_EQ(s.sample->tool_serial, 1u);
    for (const auto& [primary, secondary, want] :
         std::vector<std::tuple<bool, bool, std::uint32_t>>{{true, false, 1}, {false, false, 0}, {false, true, 2}, {false, false, 0}}) {
      p.barrel = primary, p.barrel2 = secondary;
      s = seen(dec.feed(t.report(p)));
      ASSERT_TRUE(s.sample);
      EXPECT_EQ(s.sample->buttons, want);
      EXPECT_EQ(s.sample->tool_serial, 1u);
      EXPECT_FALSE(s.stroke_begin) << "a barrel button is not contact";
    }
  }
}

// test_heartbeat_spurious (TestPTHX60_Pen): the battery heartbeat (report 19,
// WacomBatteryCharging 1) between two pen reports gives exactly no event.
TEST(KernelWacomGeneric, HeartbeatIsNoEvent) {
  Tablet t(sanity_tablets()[2]);
  Decoder dec(t.dev);
  PenReport p{100, 200, 300, false, false, true, true, 1, 0x822};
  auto s = seen(dec.feed(t.report(p)));
  EXPECT_TRUE(s.proximity_in && s.stroke_begin);
  const enc::Report* heartbeat = nullptr;
  for (const auto& r : t.reports)
    if (r.id == 19) heartbeat = &r;
  ASSERT_NE(heartbeat, nullptr);
  const auto beat = enc::encode(*heartbeat, [](std::uint32_t u) -> std::int64_t { return u == 0xff0d0404 ? 1 : 0; });
  EXPECT_TRUE(dec.feed(beat).empty());
  p.x = 110;
  s = seen(dec.feed(t.report(p)));
  ASSERT_TRUE(s.sample);
  EXPECT_TRUE(s.sample->stroke);
}

// test_empty_pad_sync (TestPTHX60_Pen): pad report 17 with ring 0 and ExpressKey 0 down,
// ring 1, ring 2 with the key up — BTN_0 1 and ABS_WHEEL offset_rotation(0) (3/16,
// reversed: 12 of 0-71), then 11, then 10 and BTN_0 0.
TEST(KernelWacomGeneric, EmptyPadSync) {
  Tablet t(sanity_tablets()[2]);
  Decoder dec(t.dev);
  const enc::Report* pad = nullptr;
  for (const auto& r : t.reports)
    if (r.id == 17) pad = &r;
  ASSERT_NE(pad, nullptr);
  auto report = [&](int ring, int ek0) {
    return enc::encode(*pad, [&](std::uint32_t u) -> std::int64_t {
      if (u == 0xff0d0138) return ring >= 0 ? ring : 0x7f;
      if (u == 0xff0d0139) return ring >= 0;
      return u == 0xff0d0910 ? ek0 : 0;
    });
  };
  auto e = pads(dec.feed(report(0, 1)));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].control, PadControl::button);
  EXPECT_EQ(e[0].index, 0);
  EXPECT_EQ(e[0].value, 1);
  EXPECT_EQ(e[1].control, PadControl::ring);
  EXPECT_EQ(e[1].value, 12);
  EXPECT_EQ(e[1].max, 71);
  e = pads(dec.feed(report(1, 1)));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].value, 11);
  e = pads(dec.feed(report(2, 0)));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].control, PadControl::button);
  EXPECT_EQ(e[0].value, 0);
  EXPECT_EQ(e[1].value, 10);
}

// Two touch strips (TouchStrip ff0d0136 and TouchStrip2 ff0d0137: hid-wacom's ABS_RX and
// ABS_RY, as the Cintiq 24HD's pad lays them out) beside four ExpressKeys, in a pad report
// written out here: report 12, byte 1 the keys (bits 0-3), bytes 2-3 strip 1, 4-5 strip 2
// (0..4095, 0 the finger off). Each strip is its own control, reported as it comes.
TEST(KernelWacomPad, TwoTouchStrips) {
  const std::vector<std::uint8_t> rdesc = {
      // The pen beside it (report 2: Tip Switch, In Range, X and Y of 16 bits).
      0x05, 0x0d, 0x09, 0x02, 0xa1, 0x01, 0x85, 0x02, 0x09, 0x20, 0xa1, 0x00, 0x09, 0x42, 0x09, 0x32, 0x15, 0x00,
      0x25, 0x01, 0x75, 0x01, 0x95, 0x02, 0x81, 0x02, 0x95, 0x06, 0x81, 0x03, 0x05, 0x01, 0x09, 0x30, 0x09, 0x31,
      0x26, 0xff, 0x7f, 0x75, 0x10, 0x95, 0x02, 0x81, 0x02, 0xc0, 0xc0,
      0x06, 0x0d, 0xff, 0x09, 0x01, 0xa1, 0x01,        // Usage Page (Wacom), Usage (Digitizer), Application
      0x85, 0x0c, 0x09, 0x39, 0xa1, 0x00,              //   Report ID 12, Usage (Tablet Function Keys), Physical
      0x0a, 0x10, 0x09, 0x0a, 0x11, 0x09, 0x0a, 0x12, 0x09, 0x0a, 0x13, 0x09,  // ExpressKey00-03
      0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x04, 0x81, 0x02,              //   4 × 1 bit
      0x95, 0x04, 0x81, 0x03,                                                  //   padding
      0x0a, 0x36, 0x01, 0x0a, 0x37, 0x01,              //   TouchStrip, TouchStrip2
      0x26, 0xff, 0x0f, 0x75, 0x10, 0x95, 0x02, 0x81, 0x02,  // 2 × 16 bits, 0..4095
      0xc0, 0xc0};
  hid::TraceDevice d;
  d.vendor_id = 0x056a, d.product_id = 0x00f4, d.descriptor = rdesc, d.has_descriptor = true;
  Decoder dec(d);
  auto report = [](int keys, int s1, int s2) {
    return std::vector<std::uint8_t>{0x0c, std::uint8_t(keys), std::uint8_t(s1), std::uint8_t(s1 >> 8),
                                     std::uint8_t(s2), std::uint8_t(s2 >> 8)};
  };
  auto e = pads(dec.feed(report(0x04, 1000, 0)));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].control, PadControl::button);
  EXPECT_EQ(e[0].index, 2);
  EXPECT_EQ(e[1].control, PadControl::strip);
  EXPECT_EQ(e[1].index, 0);
  EXPECT_EQ(e[1].value, 1000);
  EXPECT_EQ(e[1].max, 4095);
  e = pads(dec.feed(report(0x04, 0, 2500)));  // the finger moves to the second strip
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].index, 0);
  EXPECT_EQ(e[0].value, -1);
  EXPECT_EQ(e[1].control, PadControl::strip);
  EXPECT_EQ(e[1].index, 1);
  EXPECT_EQ(e[1].value, 2500);
  e = pads(dec.feed(report(0, 0, 0)));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].control, PadControl::button);
  EXPECT_EQ(e[0].value, 0);
  EXPECT_EQ(e[1].index, 1);
  EXPECT_EQ(e[1].value, -1);
}
