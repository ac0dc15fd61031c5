// The real recordings (../shared/traces, or the bundled copies): facts of each device,
// the independent hid-tools decode where it exists, and behaviour tests that run over
// every recording (the libinput way).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "hid/decode.hpp"
#include "sketch/session.hpp"
#include "support/traces.hpp"

using namespace sketch;
using namespace sketch::hid;

namespace {

struct RawExtent {
  std::int64_t x_min = INT64_MAX, x_max = INT64_MIN, y_max = INT64_MIN, p_max = 0;
  std::size_t in_range = 0, tip = 0, frames = 0;
};

RawExtent raw_extent(const TraceDevice& d, const std::string& protocol = "", std::uint16_t vid = 0,
                     std::uint16_t pid = 0) {
  std::string why;
  const DeviceEntry* e = match_device(vid ? vid : static_cast<std::uint16_t>(d.vendor_id.value_or(0)),
                                      pid ? pid : static_cast<std::uint16_t>(d.product_id.value_or(0)), d)
                             .entry;
  auto p = make_pen_parser(e, d.descriptor, d.has_descriptor, protocol, why);
  EXPECT_TRUE(p) << why;
  RawExtent r;
  if (!p) return r;
  for (const auto& ev : d.events) {
    PenFrame f;
    if (p->parse(d.data(ev), f).kind != ReportKind::pen) continue;
    ++r.frames;
    if (!f.in_range) continue;
    ++r.in_range;
    r.tip += f.tip;
    r.x_min = std::min(r.x_min, f.x), r.x_max = std::max(r.x_max, f.x);
    r.y_max = std::max(r.y_max, f.y), r.p_max = std::max(r.p_max, f.pressure);
  }
  return r;
}

// As `sketch decode` reads them: captures without a descriptor are decoded from their
// ids and the device table.
Decoded decode_file(const std::filesystem::path& p, DecodeOptions o = {}) {
  auto t = test::load_trace(p, true);
  return decode_trace(t, o);
}

struct Decoded1 {
  Decoded d;
  double x_min = 2, x_max = -1, y_min = 2, y_max = -1, p_max = 0;
  std::size_t samples = 0, strokes = 0;
  const DeviceSummary& dev() const { return d.devices.at(0); }
};

// A recording decoded the way `sketch decode` does it, and the extent of its samples.
Decoded1 decode1(const std::filesystem::path& p) {
  Decoded1 r{decode_file(p)};
  for (const auto& ev : r.d.events) {
    if (std::holds_alternative<StrokeBegin>(ev)) ++r.strokes;
    const auto* s = std::get_if<Sample>(&ev);
    if (!s) continue;
    ++r.samples;
    r.x_min = std::min(r.x_min, s->x), r.x_max = std::max(r.x_max, s->x);
    r.y_min = std::min(r.y_min, s->y), r.y_max = std::max(r.y_max, s->y);
    r.p_max = std::max(r.p_max, s->pressure);
  }
  return r;
}

}  // namespace

// ---- the families the project had not read before (one recording each, ../shared/traces
// README): exact values from the raw bytes and the table's ranges.

// KYE/Genius: the firmware descriptor has no pen; hid-kye's layout (report 9 before the
// DataFormat 2 switch) reaches exactly the kernel's maxima 15360 x 10240.
TEST(Recordings, KyeEasyPenM406ByTheKernelsLayout) {
  SKETCH_REQUIRE_TRACE(path, "KYE_EasyPen_M406__dumps_pen_coords.hid.txt");
  RawExtent raw = raw_extent(test::load_trace(path).devices[0]);
  EXPECT_EQ(raw.x_min, 0);
  EXPECT_EQ(raw.x_max, 15360);
  EXPECT_EQ(raw.y_max, 10240);
  const Decoded1 r = decode1(path);
  EXPECT_EQ(r.dev().protocol, "kye");
  EXPECT_EQ(r.dev().family, "KYE/Genius");
  EXPECT_EQ(r.dev().ranges_source, "device table");
  EXPECT_EQ(r.x_max, 1.0);  // 15360 / 15360
  EXPECT_EQ(r.y_max, 1.0);  // 10240 / 10240
  EXPECT_EQ(r.dev().stats.clamped, 0u);
  EXPECT_EQ(r.samples, 401u);  // 407 reports, 6 with the pen out of range (bit 7 clear)
  EXPECT_EQ(r.strokes, 6u);
  EXPECT_DOUBLE_EQ(*r.dev().info.width_mm, 6 * 25.4);  // the kernel's 6 x 4 inches
}

// KYE MousePen: its descriptor does describe report 0x10, with maxima of 32767 that the
// tablet exceeds (hid-kye's comment); the family's layout with 40960 x 30720 does not.
TEST(Recordings, KyeMousePenBeyondItsDescriptorsMaxima) {
  SKETCH_REQUIRE_TRACE(path, "KYE_MousePen_i608X_v2__dumps2_pen_coords.hid.txt");
  RawExtent raw = raw_extent(test::load_trace(path).devices[0]);
  EXPECT_EQ(raw.x_max, 40950);  // in range; the 4 out-of-range reports park at 40951
  EXPECT_EQ(raw.y_max, 30720);
  EXPECT_EQ(raw.p_max, 494);
  const Decoded1 r = decode1(path);
  EXPECT_EQ(r.dev().protocol, "kye");
  EXPECT_EQ(r.dev().stats.clamped, 0u);
  EXPECT_DOUBLE_EQ(r.x_max, 40950.0 / 40960.0);
  EXPECT_EQ(r.y_max, 1.0);
  EXPECT_DOUBLE_EQ(r.p_max, 494.0 / 2047.0);
  EXPECT_EQ(r.strokes, 7u);
  EXPECT_EQ(r.dev().not_parsed.at("not a pen report"), 1u);  // the report 7 at the start
}

// UC-Logic TWHA60 (Monoprice MP1060-HA60): no descriptor, only its ids; the firmware's
// report 9 in the v1 layout, bit 7 in range, 39999 x 24999 as OpenTabletDriver has it.
TEST(Recordings, UcLogicTwha60FromItsIdsAlone) {
  SKETCH_REQUIRE_TRACE(path, "UC-Logic_TWHA60_v2__dumps1_pen_coords.hid.txt");
  EXPECT_FALSE(test::load_trace(path, true).devices.at(0).has_descriptor);
  RawExtent raw = raw_extent(test::load_trace(path, true).devices[0]);
  EXPECT_EQ(raw.x_max, 39999);
  EXPECT_EQ(raw.y_max, 24999);
  EXPECT_EQ(raw.p_max, 605);
  const Decoded1 r = decode1(path);
  EXPECT_EQ(r.dev().protocol, "huion-v1");
  EXPECT_EQ(r.dev().info.name, "Monoprice MP1060-HA60");
  EXPECT_EQ(r.x_max, 1.0);
  EXPECT_EQ(r.y_max, 1.0);
  EXPECT_DOUBLE_EQ(r.p_max, 605.0 / 1023.0);
  EXPECT_EQ(r.samples, 1796u);  // 1800 reports, 4 out of range between strokes
  EXPECT_EQ(r.strokes, 8u);
}

// UC-Logic DrawImage G3: no descriptor; its report 9 has no in-range bit and carries X/Y
// in a scale of 2047 (the table's report scale), not its 45720 x 30480 device units.
TEST(Recordings, UcLogicDrawImageG3ReportNineScale) {
  SKETCH_REQUIRE_TRACE(path, "UC-Logic_DrawImage_G3__dumps_pen_coords.hid.txt");
  RawExtent raw = raw_extent(test::load_trace(path, true).devices[0]);
  EXPECT_EQ(raw.x_max, 2047);
  EXPECT_EQ(raw.y_max, 2047);
  EXPECT_EQ(raw.in_range, 983u);  // every report: the firmware has no in-range bit
  const Decoded1 r = decode1(path);
  EXPECT_EQ(r.dev().protocol, "huion-v1");
  EXPECT_EQ(r.x_max, 1.0);  // 2047 / 2047
  EXPECT_EQ(r.y_max, 1.0);
  EXPECT_DOUBLE_EQ(r.p_max, 573.0 / 2047.0);
  EXPECT_EQ(r.strokes, 5u);
}

// XP-Pen Artist 15.6 Pro: no descriptor; report 7 in the XP-Pen layout, hovering only
// (no tip in the capture). The digitizer reaches past the screen's 34416 x 19359: those
// values are clamped to the screen, and counted.
TEST(Recordings, XpPenArtist156ProHoversPastItsScreen) {
  SKETCH_REQUIRE_TRACE(path, "XP-Pen_Artist_15.6_Pro__dumps_pen_coords.hid.txt");
  RawExtent raw = raw_extent(test::load_trace(path, true).devices[0]);
  EXPECT_EQ(raw.x_max, 35689);
  EXPECT_EQ(raw.y_max, 20598);
  EXPECT_EQ(raw.tip, 0u);
  const Decoded1 r = decode1(path);
  EXPECT_EQ(r.dev().protocol, "xppen");
  EXPECT_EQ(r.samples, 752u);  // 756 reports, 4 with 0xc0: the pen left
  EXPECT_EQ(r.strokes, 0u);
  EXPECT_EQ(r.dev().stats.clamped, 13u);
  EXPECT_EQ(r.x_max, 1.0);
  EXPECT_DOUBLE_EQ(r.y_min, 78.0 / 19359.0);
}

// XP-Pen Deco 01 V2: its firmware report 7 is normalized to 32767 (the report scale),
// the parameter string 100 in the capture gives the vendor mode's 25400 x 15875.
TEST(Recordings, XpPenDeco01V2FirmwareReportSeven) {
  SKETCH_REQUIRE_TRACE(path, "XP-Pen_Deco_01_v2_revb__dumps_pen_coords.hid.txt");
  RawExtent raw = raw_extent(test::load_trace(path).devices[0]);
  EXPECT_EQ(raw.x_max, 32767);
  EXPECT_EQ(raw.y_max, 32767);
  EXPECT_EQ(raw.p_max, 8191);
  const Decoded1 r = decode1(path);
  EXPECT_EQ(r.dev().protocol, "xppen");
  EXPECT_EQ(r.dev().ranges_source, "parameter string 100");
  EXPECT_EQ(r.dev().info.x_max, 25400);
  EXPECT_EQ(r.x_max, 1.0);  // 32767 / 32767
  EXPECT_EQ(r.y_max, 1.0);
  EXPECT_EQ(r.p_max, 1.0);  // 8191 / 8191
  EXPECT_EQ(r.dev().stats.clamped, 0u);
  EXPECT_EQ(r.strokes, 4u);
}

// Huion K26 on 256c:006e: report 7 in firmware mode, where the in-range bit means what
// it says (the Huion 580 in proprietary mode has it inverted): learned at the first tip.
TEST(Recordings, HuionK26InRangeAsDeclared) {
  SKETCH_REQUIRE_TRACE(path, "Huion_K26__dumps_pen_coords_1.hid.txt");
  const Decoded1 r = decode1(path);
  EXPECT_EQ(r.dev().protocol, "generic");
  EXPECT_EQ(r.dev().ranges_source, "report descriptor");
  EXPECT_EQ(r.dev().info.x_max, 32000);
  EXPECT_EQ(r.dev().info.y_max, 24000);
  EXPECT_EQ(r.x_max, 1.0);
  EXPECT_EQ(r.y_max, 1.0);
  EXPECT_EQ(r.strokes, 6u);
  // 4511 reports: 3367 with the tip (0xc1), 1138 hovering (0xc0), 6 out (0x80); the hover
  // reports before the first tip are read with the inverted polarity, as out of range.
  EXPECT_EQ(r.samples, 4199u);
}

TEST(Recordings, XpPenDeco01ReachesFullScaleExactly) {
  SKETCH_REQUIRE_TRACE(coords, "XP-Pen_Deco_01__dumps_pen_coords.hid.txt");
  SKETCH_REQUIRE_TRACE(pressure, "XP-Pen_Deco_01__dumps_pen_pressure.hid.txt");
  auto t = test::load_trace(coords);
  RawExtent e = raw_extent(t.devices[0]);
  EXPECT_EQ(e.x_min, 0);
  EXPECT_EQ(e.x_max, 25400);
  EXPECT_EQ(e.y_max, 15875);
  double x_top = 0, p_top = 0;
  for (const auto& ev : decode_file(coords).events)
    if (const auto* smp = std::get_if<Sample>(&ev)) x_top = std::max(x_top, smp->x);
  for (const auto& ev : decode_file(pressure).events)
    if (const auto* smp = std::get_if<Sample>(&ev)) p_top = std::max(p_top, smp->pressure);
  EXPECT_EQ(x_top, 1.0);  // 25400 / 25400
  EXPECT_EQ(p_top, 1.0);  // 8191 / 8191
  EXPECT_EQ(raw_extent(test::load_trace(pressure).devices[0]).p_max, 8191);
}

TEST(Recordings, HuionHs610VendorModeReachesItsParameterStringRange) {
  SKETCH_REQUIRE_TRACE(path, "Huion_HS610__dumps_enabled_pen_coords.hid.txt");
  auto t = test::load_trace(path);
  RawExtent e = raw_extent(t.devices[0]);
  EXPECT_EQ(e.x_max, 50800);
  EXPECT_EQ(e.y_max, 31750);
  Decoded d = decode_file(path);
  EXPECT_EQ(d.devices[0].protocol, "huion-v2");
  EXPECT_EQ(d.devices[0].ranges_source, "parameter string 200");
  // One report in the set is garbage (report ID 0x78): survived and reported.
  EXPECT_EQ(d.devices[0].malformed_reports, 1u);
}

TEST(Recordings, HuionHs610FirmwareModeUsesTheDescriptor) {
  SKETCH_REQUIRE_TRACE(path, "Huion_HS610__dumps_default_pen_tilt.hid.txt");
  Decoded d = decode_file(path);
  EXPECT_EQ(d.devices[0].protocol, "generic");
  EXPECT_EQ(d.devices[0].stats.clamped, 0u);
  double tilt = 0;
  for (const auto& ev : d.events)
    if (const auto* smp = std::get_if<Sample>(&ev)) tilt = std::max(tilt, std::abs(smp->tilt_x));
  EXPECT_GT(tilt, 30.0);   // a tilt recording
  EXPECT_LE(tilt, 60.0);   // Huion sends degrees, ±60, whatever it declares
}

TEST(Recordings, KamvasGt191GoesBeyond16Bits) {
  SKETCH_REQUIRE_TRACE(path, "Huion_Kamvas_GT191__dumps_pen_coords.hid.txt");
  RawExtent e = raw_extent(test::load_trace(path).devices[0]);
  EXPECT_GT(e.x_max, 65535);
}

TEST(Recordings, Huion580ProprietaryReportIsInRangeWhileThePenIsDown) {
  SKETCH_REQUIRE_TRACE(path, "Huion_580__dumps_proprietary_pen_pressure.hid.txt");
  auto t = test::load_trace(path);
  RawExtent e = raw_extent(t.devices[0]);
  // The hid-tools decode says In Range 0 for 510 of 511 reports; the bit is inverted.
  EXPECT_EQ(e.in_range, 510u);
  EXPECT_GT(e.tip, 100u);
  EXPECT_GT(e.p_max, 1000);
}

TEST(Recordings, PenPartnerGraphireProtocol) {
  SKETCH_REQUIRE_TRACE(path, "Wacom_PenPartner__hidrecord.hid.txt");
  RawExtent e = raw_extent(test::load_trace(path).devices[0]);
  // hid-protocols.md §3.2.2: 746 in-proximity reports, X 1077..1912, pressure ≤ 194, 38 tips.
  EXPECT_EQ(e.in_range, 746u);
  EXPECT_EQ(e.x_min, 1077);
  EXPECT_EQ(e.x_max, 1912);
  EXPECT_EQ(e.y_max, 1465);
  EXPECT_EQ(e.p_max, 194);
  EXPECT_EQ(e.tip, 38u);
}

TEST(Recordings, WacomBptHandwritingWithoutDescriptor) {
  SKETCH_REQUIRE_TRACE(path, "RootMe2022_wack_wacom_bpt_pen_report02_no_descriptor.hid.txt");
  auto t = test::load_trace(path, true);
  RawExtent e = raw_extent(t.devices[0], "wacom-bpt", 0x056a, 0x037a);
  EXPECT_EQ(e.x_min, 335);
  EXPECT_EQ(e.x_max, 13708);
  EXPECT_EQ(e.y_max, 5010);
  EXPECT_EQ(e.p_max, 775);
  DecodeOptions o;
  o.protocol = "wacom-bpt";
  o.vendor_id = 0x056a, o.product_id = 0x037a;
  Decoded d = decode_trace(t, o);
  EXPECT_GE(d.devices[0].stats.strokes, 20u);  // handwriting: many strokes
  // Without the forced protocol the file is refused clearly, not misread.
  auto strict = read_trace_file(path.string());
  EXPECT_FALSE(strict);
}

// The captioned examples' reports, each with the caption above it ("VENDOR MODE / HIDRAW
// 0 :: Button 1, press, hold, then release"), in file order.
static std::vector<std::pair<std::string, std::vector<std::uint8_t>>> captioned_reports(const std::string& path) {
  std::ifstream in(path);
  std::string line, caption;
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> out;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) == 0 && line.find(" :: ") != std::string::npos) caption = line.substr(2);
    if (line.rfind("E: ", 0) != 0) continue;
    std::istringstream ls(line.substr(3));
    std::string ts;
    int len = 0;
    ls >> ts >> len;
    std::vector<std::uint8_t> bytes;
    unsigned v;
    while (ls >> std::hex >> v) bytes.push_back(static_cast<std::uint8_t>(v));
    out.emplace_back(caption, std::move(bytes));
  }
  return out;
}

// The captioned Kamvas 13 Gen 3 examples decode to their captions, in vendor mode (report 8,
// huion-v2) and firmware mode (report 0x0a, laid out like the Kamvas Pro 19 descriptor).
TEST(Recordings, Kamvas13Gen3CaptionsDecode) {
  SKETCH_REQUIRE_TRACE(path, "0010-Huion__Kamvas13Gen3__examples.txt");
  SKETCH_REQUIRE_TRACE(pro19, "Huion_Kamvas_Pro_19_256c_006b.hid.txt");
  const auto firmware_desc = test::load_trace(pro19).devices.at(0).descriptor;
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> by_caption;
  for (auto& [caption, bytes] : captioned_reports(path)) by_caption[caption].push_back(std::move(bytes));
  std::string why;
  const DeviceEntry* entry = find_device(0x256c, 0x2008);  // ours (the overlay comes first)
  ASSERT_NE(entry, nullptr);
  auto vendor = make_pen_parser(entry, {}, false, "huion-v2", why);
  auto firmware = make_pen_parser(entry, firmware_desc, true, "", why);
  ASSERT_TRUE(vendor && firmware) << why;
  auto first = [&](PenParser& p, const std::string& cap, std::size_t i = 0) {
    PenFrame f;
    auto it = by_caption.find(cap);
    EXPECT_NE(it, by_caption.end()) << cap;
    if (it == by_caption.end() || i >= it->second.size()) return f;
    EXPECT_EQ(p.parse(it->second[i], f).kind, ReportKind::pen) << cap;
    return f;
  };
  const std::string V = "VENDOR MODE / HIDRAW 0 :: Pen: ", F = "FIRMWARE MODE / HIDRAW 1 :: Pen: ";
  // Corners, then out of range.
  PenFrame tl = first(*vendor, V + "Top-left, then out of range");
  EXPECT_TRUE(tl.in_range);
  EXPECT_EQ(tl.x, 0);
  EXPECT_FALSE(first(*vendor, V + "Top-left, then out of range", 1).in_range);
  PenFrame br = first(*vendor, V + "Bottom-right, then out of range");
  EXPECT_EQ(br.x, 58760);
  EXPECT_EQ(br.y, 33040);
  PenFrame fbr = first(*firmware, F + "Bottom-right, then out of range");
  EXPECT_EQ(fbr.x, 32767);
  EXPECT_EQ(fbr.y, 32767);
  EXPECT_FALSE(first(*firmware, F + "Bottom-right, then out of range", 1).in_range);
  // Tilt extremes agree in sign across the two modes ("tip of pen points up" = +60 Y in
  // firmware mode; vendor mode sends it negated).
  EXPECT_DOUBLE_EQ(first(*firmware, F + "Max Y Tilt (tip of pen points up)").tilt_y_deg, 60);
  EXPECT_DOUBLE_EQ(first(*vendor, V + "Min Y Tilt (tip of pen points up)").tilt_y_deg, 60);
  EXPECT_DOUBLE_EQ(first(*vendor, V + "Max Y tilt (tip of pen points down)").tilt_y_deg, -60);
  EXPECT_DOUBLE_EQ(first(*firmware, F + "Max X tilt (tip of pen points left)").tilt_x_deg, 60);
  EXPECT_DOUBLE_EQ(first(*vendor, V + "Max X tilt (tip of pen points left)").tilt_x_deg, 60);
  EXPECT_DOUBLE_EQ(first(*vendor, V + "Min X Tilt (tip of pen points right)").tilt_x_deg, -60);
  // Tip at maximum pressure: 16383 in both modes.
  PenFrame tipv = first(*vendor, V + "Tip switch, max pressure, then low pressure");
  EXPECT_TRUE(tipv.tip);
  EXPECT_EQ(tipv.pressure, 16383);
  EXPECT_EQ(first(*firmware, F + "Tip switch, max pressure, then low pressure").pressure, 16383);
  // Buttons: barrel, secondary barrel (button 2), third switch (button 3) — the firmware
  // mode sends them as Barrel, Secondary Tip Switch and Invert (device-table quirks).
  for (auto* p : {vendor.get(), firmware.get()}) {
    const std::string& M = p == vendor.get() ? V : F;
    PenFrame b1 = first(*p, M + "Barrel switch"), b2 = first(*p, M + "Secondary barrel switch"),
             b3 = first(*p, M + "Third switch");
    EXPECT_TRUE(b1.barrel && !b1.barrel2 && !b1.barrel3 && !b1.eraser) << M;
    EXPECT_TRUE(!b2.barrel && b2.barrel2 && !b2.barrel3 && !b2.eraser) << M;
    EXPECT_TRUE(!b3.barrel && !b3.barrel2 && b3.barrel3 && !b3.eraser) << M;
  }
}

// Where a recording carries hid-tools' "# ReportID:" decode before each E: line, our
// descriptor-driven decode agrees with it field by field — except where the firmware is
// known to lie (the Huion v1 In Range bit).
// The Kamvas 13 Gen 3's pad in vendor mode, caption by caption: each button press and its
// release is one event each however long the firmware auto-repeats while held (every
// ~225 ms in the recording), the wheel buttons are buttons 5 and 6, and each detent of the
// two wheels is one dial step (+1 clockwise). Reports of the pen between them stay pen.
TEST(Recordings, Kamvas13Gen3PadEventsByCaption) {
  SKETCH_REQUIRE_TRACE(path, "0010-Huion__Kamvas13Gen3__examples.txt");
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> reports;
  for (auto& r : captioned_reports(path))
    if (r.first.rfind("VENDOR MODE", 0) == 0) reports.push_back(std::move(r));
  DeviceDescription dev;
  dev.vendor_id = 0x256c, dev.product_id = 0x2008;
  DecodeOptions o;
  o.protocol = "huion-v2";
  std::string why;
  auto dec = DeviceDecoder::create(dev, 1, o, why);
  ASSERT_TRUE(dec) << why;
  std::map<std::string, std::vector<PadEvent>> got;
  std::int64_t t = 0;
  std::size_t pen = 0;
  for (const auto& [cap, bytes] : reports) {
    std::vector<TabletEvent> events;
    const ReportResult r = dec->feed(bytes, t += 1000, events);
    if (r.kind == ReportKind::pen) ++pen;
    else EXPECT_EQ(r.kind, ReportKind::pad) << cap << ": " << r.reason;
    for (const auto& e : events)
      if (const auto* p = std::get_if<PadEvent>(&e)) got[cap].push_back(*p);
  }
  const std::string V = "VENDOR MODE / HIDRAW 0 :: ";
  auto expect = [&](const std::string& cap, PadControl control, int index, std::vector<int> values) {
    SCOPED_TRACE(cap);
    const auto& ev = got[V + cap];
    ASSERT_EQ(ev.size(), values.size());
    for (std::size_t k = 0; k < ev.size(); ++k) {
      EXPECT_EQ(ev[k].control, control);
      EXPECT_EQ(ev[k].index, index);
      EXPECT_EQ(ev[k].value, values[k]);
      EXPECT_EQ(ev[k].device, 1);
    }
  };
  for (int b = 1; b <= 5; ++b)
    expect(fmt::format("Button {}, press, hold, then release", b), PadControl::button, b - 1, {1, 0});
  expect("Top wheel button, press, hold, then release", PadControl::button, 5, {1, 0});
  expect("Bottom wheel button, press, hold, then release", PadControl::button, 6, {1, 0});
  expect("Top wheel rotation, one detent CW", PadControl::dial, 0, {1});
  expect("Top wheel rotation, one detent CCW", PadControl::dial, 0, {-1});
  expect("Bottom wheel rotation, one detent CW", PadControl::dial, 1, {1});
  expect("Bottom wheel rotation, one detent CCW", PadControl::dial, 1, {-1});
  std::size_t pen_captions = 0;
  for (const auto& [cap, ev] : got) pen_captions += cap.find(":: Pen:") != std::string::npos;
  EXPECT_EQ(pen_captions, 0u) << "a pen report became a pad event";
  EXPECT_GT(pen, 0u);
  EXPECT_EQ(dec->pad_events(), 18u);
}

// Pad frames that repeat say nothing; a strip let go is −1; a dial report without a turn
// is no event.
TEST(PadTracker, ChangesOnly) {
  PadTracker pad(3);
  std::vector<TabletEvent> out;
  PadFrame f;
  f.has_buttons = true, f.buttons = 0b101;
  pad.feed(f, 10, out);
  pad.feed(f, 20, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(std::get<PadEvent>(out[0]).index, 0);
  EXPECT_EQ(std::get<PadEvent>(out[1]).index, 2);
  f.buttons = 0b100;
  pad.feed(f, 30, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(std::get<PadEvent>(out[2]).index, 0);
  EXPECT_EQ(std::get<PadEvent>(out[2]).value, 0);
  PadFrame s;
  s.strip = 1, s.strip_value = 4;
  pad.feed(s, 40, out);
  pad.feed(s, 50, out);
  s.strip_value = -1;
  pad.feed(s, 60, out);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(std::get<PadEvent>(out[3]).control, PadControl::strip);
  EXPECT_EQ(std::get<PadEvent>(out[3]).value, 4);
  EXPECT_EQ(std::get<PadEvent>(out[4]).value, -1);
  PadFrame d;
  d.dial = 0, d.dial_steps = 0;
  pad.feed(d, 70, out);
  EXPECT_EQ(out.size(), 5u);
  EXPECT_EQ(pad.events(), 5u);
  EXPECT_EQ(std::get<PadEvent>(out[4]).device, 3);
}

TEST(Recordings, GenericDecodeAgreesWithHidToolsComments) {
  const std::vector<std::filesystem::path> files = test::all_recordings();
  if (files.empty()) SKETCH_SKIP_WITHOUT_SHARED() << "no recordings";
  std::size_t compared = 0;
  const std::regex field(R"(([A-Za-z][A-Za-z ]*?):\s+(-?\d+))");
  for (const auto& path : files) {
    auto t = test::load_trace(path, true);
    if (t.devices.empty() || !t.devices[0].has_descriptor) continue;
    const TraceDevice& dev = t.devices[0];
    std::string why;
    const DeviceEntry* entry = match_device(static_cast<std::uint16_t>(dev.vendor_id.value_or(0)),
                                            static_cast<std::uint16_t>(dev.product_id.value_or(0)), dev)
                                   .entry;
    auto parser = make_pen_parser(entry, dev.descriptor, true, "", why);
    if (!parser || std::string(parser->protocol()) != "generic") continue;
    // Huion v1 report 7 (the 006e tablets): hid-tools reads the in-range bit as declared,
    // but after the switch to proprietary mode (the "proprietary" recordings) it means out
    // of range; in firmware mode (the K26) it means what it says, which the parser learns
    // at the first tip down — reports before that are not compared.
    const bool learned_in_range = entry && !entry->quirks.in_range_polarity_learned_reports.empty();
    const bool proprietary = path.filename().string().find("proprietary") != std::string::npos;
    bool settled = false;
    std::ifstream in(path);
    std::string line, pending;
    std::size_t event = 0;
    while (std::getline(in, line)) {
      if (line.rfind("# ReportID:", 0) == 0) {
        pending = line;
        continue;
      }
      if (line.rfind("E:", 0) != 0) continue;
      const std::size_t k = event++;
      if (pending.empty()) continue;
      std::map<std::string, long> want;
      for (auto it = std::sregex_iterator(pending.begin(), pending.end(), field); it != std::sregex_iterator(); ++it)
        want.emplace((*it)[1].str(), std::stol((*it)[2].str()));
      pending.clear();
      PenFrame f;
      if (parser->parse(dev.data(dev.events[k]), f).kind != ReportKind::pen) continue;
      ++compared;
      const std::string where = path.filename().string() + " event " + std::to_string(k);
      if (want.count("X")) { EXPECT_EQ(f.x, want["X"]) << where; }
      if (want.count("Y")) { EXPECT_EQ(f.y, want["Y"]) << where; }
      if (want.count("Tip Pressure")) { EXPECT_EQ(f.pressure, want["Tip Pressure"]) << where; }
      // Contact as hid-input reads it: Tip Switch, or Eraser (the eraser end touching) —
      // but not an Eraser bit with zero pressure (a second barrel button, see generic.cpp);
      // proximity: any of In Range, Tip Switch, Invert and Eraser.
      auto set = [&](const char* name) { return want.count(name) && want.at(name) != 0; };
      const bool eraser_touch = set("Eraser") && (!want.count("Tip Pressure") || want.at("Tip Pressure") > 0) &&
                                !(entry && entry->quirks.eraser_is_button2);
      if (want.count("Tip Switch")) { EXPECT_EQ(f.tip, set("Tip Switch") || eraser_touch) << where; }
      if (want.count("Button")) { EXPECT_EQ(f.tip, want["Button"] != 0) << where; }
      if (want.count("In Range") && (set("Tip Switch") || set("Invert") || set("Eraser"))) {
        EXPECT_TRUE(f.in_range) << where;
      } else if (want.count("In Range")) {
        const bool report7 = dev.data(dev.events[k])[0] == 7;
        settled = settled || f.tip;
        if (learned_in_range && report7 && proprietary) {
          EXPECT_NE(f.in_range, want["In Range"] != 0) << where;  // the firmware lie
        } else if (!(learned_in_range && report7) || settled) {
          EXPECT_EQ(f.in_range, want["In Range"] != 0) << where;
        }
      }
      if (want.count("X Tilt")) { EXPECT_DOUBLE_EQ(f.tilt_x_deg, want["X Tilt"]) << where; }
      if (want.count("Y Tilt")) { EXPECT_DOUBLE_EQ(f.tilt_y_deg, want["Y Tilt"]) << where; }
    }
  }
  if (compared == 0) SKETCH_SKIP_WITHOUT_SHARED() << "no recording with hid-tools decode comments";
  EXPECT_GT(compared, 5000u);
}

// ---- behaviour tests over every recording

class EveryRecording : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(EveryRecording, DecodesToAValidBalancedSession) {
  const auto& path = GetParam();
  DecodeOptions o;
  const std::string name = path.filename().string();
  if (const auto h = test::recording_hints(path); !h.protocol.empty())
    o.protocol = h.protocol, o.vendor_id = h.vendor_id, o.product_id = h.product_id;
  Decoded d = decode_file(path, o);
  ASSERT_FALSE(d.devices.empty());
  ASSERT_TRUE(d.devices[0].error.empty()) << d.devices[0].error;
  EXPECT_GT(d.devices[0].pen_reports, 0u);

  std::int64_t last_t = INT64_MIN;
  std::uint64_t last_seq = 0;
  std::set<std::pair<int, int>> open;
  std::size_t samples = 0;
  for (const TabletEvent& e : d.events) {
    EXPECT_GE(time_of(e), last_t) << "timestamps go backwards";
    last_t = time_of(e);
    if (const auto* b = std::get_if<StrokeBegin>(&e)) {
      EXPECT_TRUE(open.insert({b->device, b->stroke}).second) << "stroke begins twice";
      EXPECT_EQ(open.size(), 1u) << "nested strokes";
    } else if (const auto* end = std::get_if<StrokeEnd>(&e)) {
      EXPECT_EQ(open.erase({end->device, end->stroke}), 1u) << "stroke_end without begin";
    } else if (const auto* smp = std::get_if<Sample>(&e)) {
      ++samples;
      const Sample& s = *smp;
      EXPECT_GT(s.seq, last_seq);
      last_seq = s.seq;
      EXPECT_TRUE(s.x >= 0 && s.x <= 1 && s.y >= 0 && s.y <= 1 && s.pressure >= 0 && s.pressure <= 1);
      EXPECT_TRUE(std::abs(s.tilt_x) <= 90 && std::abs(s.tilt_y) <= 90);
      if (s.stroke) {
        EXPECT_TRUE(open.count({s.device, *s.stroke})) << "sample outside its stroke";
      }
    }
  }
  EXPECT_TRUE(open.empty()) << "a stroke was left open";
  EXPECT_EQ(samples, d.devices[0].stats.samples);

  // The session file parses back with the same strokes and samples, deterministically.
  std::ostringstream a, b;
  write_session_jsonl(a, d);
  write_session_jsonl(b, decode_file(path, o));
  EXPECT_EQ(a.str(), b.str());
  std::istringstream in(a.str());
  Session s = read_session(in, name);
  std::size_t in_strokes = 0;
  for (const auto& st : s.strokes) in_strokes += st.samples.size();
  EXPECT_EQ(in_strokes + s.hover_samples, samples);
  EXPECT_EQ(s.strokes.size(), d.devices[0].stats.strokes);
}

INSTANTIATE_TEST_SUITE_P(Shared, EveryRecording, ::testing::ValuesIn(test::all_recordings()),
                         test::param_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EveryRecording);

// EveryRecording and the replay test run once per recording found: where the shared
// corpus must be there, its absence fails here rather than shrinking them quietly.
TEST(SharedCorpus, IsThere) {
  const auto dir = test::shared_traces() / "recordings";
  if (!std::filesystem::is_directory(dir)) SKETCH_SKIP_WITHOUT_SHARED() << "no recordings/";
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().extension() == ".txt";
  EXPECT_GE(n, 26u) << dir;
  EXPECT_TRUE(std::filesystem::is_directory(test::shared_traces() / "descriptors"));
  EXPECT_TRUE(std::filesystem::is_directory(test::shared_traces() / "pad"));
}
