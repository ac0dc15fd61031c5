// Every model of the device table decodes its reports: for each entry, a report built from
// its protocol family's layout (written here again, from the same sources the parsers
// cite) with the pen at three quarters of X, a third of Y and half pressure, decoded by
// the parser the table chooses with the ranges it resolves, gives back those fractions.
// The maxima the pen is placed against come from the entry's own source file, read here
// as plain JSON: the OpenTabletDriver configuration it was imported from, or the
// hand-written overlay (with its measured quirks) — not from the code under test.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "hid/decode.hpp"

using namespace sketch;
using namespace sketch::hid;

namespace {

using Report = std::vector<std::uint8_t>;

void put16(Report& r, std::size_t at, std::uint32_t v) {
  if (r.size() < at + 2) r.resize(at + 2);
  r[at] = v & 0xff, r[at + 1] = (v >> 8) & 0xff;
}

struct Pen {
  std::uint32_t x, y, pressure, pressure_max;
};

// The reports that put the pen down at (x, y) with this pressure, in each family's layout.
const std::map<std::string, std::function<std::vector<Report>(const Pen&)>>& encoders() {
  static const std::map<std::string, std::function<std::vector<Report>(const Pen&)>> all = {
      {"wacom-bpt", [](const Pen& p) {
         Report r = {0x02, 0x61};  // proximity, ready, tip
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure), r.resize(10);
         return std::vector<Report>{r};
       }},
      {"wacom-intuos", [](const Pen& p) {
         // Enter (tool id 0x802, a pen), then a pen packet: X, Y in 17 bits (16 @2/@4
         // big-endian, the 17th in byte 9), pressure in 11 bits (10 without the low one
         // below 2047 levels), tilt 0 (64 in the packed fields).
         Report enter = {0x02, 0xc2, 0x80, 0x21, 0x23, 0x45, 0x67, 0x80, 0x00, 0x00};
         const std::uint32_t p11 = p.pressure_max < 2047 ? p.pressure << 1 : p.pressure;
         Report r(10, 0);
         r[0] = 0x02, r[1] = static_cast<std::uint8_t>(0xe0 | (p11 & 1));
         r[2] = (p.x >> 9) & 0xff, r[3] = (p.x >> 1) & 0xff, r[4] = (p.y >> 9) & 0xff, r[5] = (p.y >> 1) & 0xff;
         r[6] = (p11 >> 3) & 0xff;
         r[7] = static_cast<std::uint8_t>(((p11 >> 1) & 3) << 6 | 32);
         r[8] = 64;
         r[9] = static_cast<std::uint8_t>(((p.x & 1) << 1) | (p.y & 1));
         return std::vector<Report>{enter, r};
       }},
      {"wacom-intuos-v2", [](const Pen& p) {
         Report r(12, 0);
         r[0] = 0x10, r[1] = 0x21;
         r[2] = p.x & 0xff, r[3] = (p.x >> 8) & 0xff, r[4] = (p.x >> 16) & 0xff;
         r[5] = p.y & 0xff, r[6] = (p.y >> 8) & 0xff, r[7] = (p.y >> 16) & 0xff;
         put16(r, 8, p.pressure);
         return std::vector<Report>{r};
       }},
      {"wacom-intuos-v3", [](const Pen& p) {
         Report r(12, 0);
         r[0] = 0x1f, r[2] = 0x01;
         put16(r, 3, p.x), put16(r, 5, p.y), put16(r, 7, p.pressure);
         return std::vector<Report>{r};
       }},
      {"wacom-graphire", [](const Pen& p) {
         Report r = {0x02, 0x81};
         put16(r, 2, p.x), put16(r, 4, p.y);
         r.resize(8);
         r[6] = p.pressure & 0xff, r[7] = (p.pressure >> 8) & 3;
         return std::vector<Report>{r};
       }},
      {"wacom-penpartner", [](const Pen& p) {
         Report r = {0x01};
         put16(r, 1, p.x), put16(r, 3, p.y);
         r.resize(7);
         r[5] = 0x80, r[6] = static_cast<std::uint8_t>(static_cast<int>(p.pressure) - 127);
         return std::vector<Report>{r};
       }},
      {"wacom-pl", [](const Pen& p) {
         Report r(8, 0);
         r[1] = static_cast<std::uint8_t>(0x40 | ((p.x >> 14) & 3)), r[2] = (p.x >> 7) & 0x7f, r[3] = p.x & 0x7f;
         r[4] = static_cast<std::uint8_t>(((p.y >> 14) & 3) | 0x08 | ((p.pressure >> 1) & 1) << 6 | (p.pressure & 1) << 2);
         r[5] = (p.y >> 7) & 0x7f, r[6] = p.y & 0x7f;
         r[7] = static_cast<std::uint8_t>(((p.pressure >> 2) ^ 0x40) & 0x7f);
         return std::vector<Report>{r};
       }},
      {"wacom-ptu", [](const Pen& p) {
         Report r = {0x02, 0x21};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         return std::vector<Report>{r};
       }},
      {"wacom-bamboo-pad", [](const Pen& p) {
         Report r = {0x10, 0x01, 0x01};
         put16(r, 3, p.x), put16(r, 5, p.y), put16(r, 7, p.pressure);
         return std::vector<Report>{r};
       }},
      {"huion-v1", [](const Pen& p) {
         Report r = {0x07, 0x01};  // tip; bit 6 clear: in range in the proprietary mode
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         return std::vector<Report>{r};
       }},
      {"huion-v2", [](const Pen& p) {
         Report r = {0x08, 0x81};
         put16(r, 2, p.x & 0xffff), put16(r, 4, p.y & 0xffff), put16(r, 6, p.pressure);
         r.resize(12);
         r[8] = (p.x >> 16) & 0xff, r[9] = (p.y >> 16) & 0xff;
         return std::vector<Report>{r};
       }},
      {"tablet", [](const Pen& p) {
         Report r = {0x07, 0x00};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         return std::vector<Report>{r};
       }},
      {"tablet-skip1", [](const Pen& p) {
         Report r = {0x00, 0x07, 0x00};
         put16(r, 3, p.x), put16(r, 5, p.y), put16(r, 7, p.pressure);
         return std::vector<Report>{r};
       }},
      {"xppen", [](const Pen& p) {
         Report r = {0x02, 0x21};
         put16(r, 2, p.x & 0xffff), put16(r, 4, p.y & 0xffff), put16(r, 6, p.pressure);
         r.resize(12);
         r[10] = (p.x >> 16) & 0xff, r[11] = (p.y >> 16) & 0xff;
         return std::vector<Report>{r};
       }},
      {"xppen-gen2", [](const Pen& p) {
         Report r = {0x02, 0xa1};
         put16(r, 2, p.x & 0xffff), put16(r, 4, p.y & 0xffff), put16(r, 6, (p.pressure & 0x1fff) + 16384);
         r.resize(14);
         r[10] = (p.x >> 16) & 0xff, r[11] = (p.y >> 16) & 0xff, r[13] = (p.pressure >> 13) & 1;
         return std::vector<Report>{r};
       }},
      {"xppen-offset-pressure", [](const Pen& p) {
         Report r = {0x02, 0x21};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, 8192 - p.pressure);
         r.resize(12);
         return std::vector<Report>{r};
       }},
      {"xppen-offset-aux", [](const Pen& p) {
         Report r = {0x02, 0x01};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         r.resize(10);
         return std::vector<Report>{r};
       }},
      {"xencelabs", [](const Pen& p) {
         Report r = {0x02, 0x21};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         r.resize(10);
         return std::vector<Report>{r};
       }},
      {"kye", [](const Pen& p) {
         Report r = {0x10, 0x81};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         return std::vector<Report>{r};
       }},
      {"genius-v2", [](const Pen& p) {
         Report r = {0x02};
         put16(r, 1, p.x), put16(r, 3, p.y);
         r.resize(6);
         r[5] = 0x04;
         put16(r, 6, p.pressure);
         return std::vector<Report>{r};
       }},
      {"waltop", [](const Pen& p) {
         Report r = {0x10, 0x11};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         return std::vector<Report>{r};
       }},
      {"veikk", [](const Pen& p) {
         Report r = {0x00, 0x41, 0x21};
         put16(r, 3, p.x & 0xffff);
         r.resize(6);
         r[5] = (p.x >> 16) & 0xff;
         put16(r, 6, p.y & 0xffff);
         r.resize(9);
         r[8] = (p.y >> 16) & 0xff;
         put16(r, 9, p.pressure);
         return std::vector<Report>{r};
       }},
      {"veikk-tilt", [](const Pen& p) {
         Report r = encoders().at("veikk")(p)[0];
         r.resize(13);
         return std::vector<Report>{r};
       }},
      {"veikk-v1", [](const Pen& p) {
         Report r = {0x00, 0x41, 0x21};
         put16(r, 3, p.x), put16(r, 5, p.y), put16(r, 7, p.pressure);
         return std::vector<Report>{r};
       }},
      {"acepen", [](const Pen& p) {
         Report r = encoders().at("veikk-v1")(p)[0];
         r.resize(11);
         return std::vector<Report>{r};
       }},
      {"xenx", [](const Pen& p) {
         Report r = {0x01, 0x01};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         return std::vector<Report>{r};
       }},
      {"floogoo", [](const Pen& p) {
         Report r = {0x01, 0x21};
         put16(r, 2, p.x), put16(r, 4, p.y), put16(r, 6, p.pressure);
         r.resize(12);
         return std::vector<Report>{r};
       }},
      {"robotpen", [](const Pen& p) {
         Report r = {0x00, 0x42};
         put16(r, 6, p.x), put16(r, 8, p.y), put16(r, 10, p.pressure);
         return std::vector<Report>{r};
       }},
      {"lifetec", [](const Pen& p) {
         Report r = {0x02};
         put16(r, 1, p.x), put16(r, 3, p.y);
         r.resize(6);
         put16(r, 6, p.pressure);
         return std::vector<Report>{r};
       }},
      {"viewsonic", [](const Pen& p) {
         Report r(14, 0);
         put16(r, 1, p.x), put16(r, 5, p.y);
         r[9] = 0x07;
         put16(r, 10, p.pressure);
         return std::vector<Report>{r};
       }},
  };
  return all;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

const std::filesystem::path kData = std::filesystem::path(SKETCH_SOURCE_DIR) / "hid" / "data";

struct Maxima {
  std::int64_t x = 0, y = 0, pressure = 0;
};

int hex_id(const nlohmann::json& v) { return std::stoi(v.get<std::string>(), nullptr, 16); }

bool same_ids(const nlohmann::json& j, const DeviceEntry& e) {
  return j.contains("vendor_id") && j.contains("product_id") && hex_id(j["vendor_id"]) == e.vendor_id &&
         hex_id(j["product_id"]) == e.product_id;
}

void take(Maxima& m, const nlohmann::json& j) {
  if (j.contains("x_max")) m.x = j["x_max"].get<std::int64_t>();
  if (j.contains("y_max")) m.y = j["y_max"].get<std::int64_t>();
  if (j.contains("pressure_max")) m.pressure = j["pressure_max"].get<std::int64_t>();
}

// What the entry's source says its ranges are: the OpenTabletDriver configuration named in
// "source" ("opentabletdriver Vendor/Model.json (Parser)"), or the overlay entry of the
// same ids and name; then the overlay's measured quirks for those ids (patches and the
// entry's own), which win; then a parameter string's (the tablet says its own ranges).
Maxima expected_maxima(const DeviceEntry& e, const Maxima& param_string) {
  static const nlohmann::json overlay = read_json(kData / "overlay.json");
  Maxima m;
  const std::string otd = "opentabletdriver ";
  if (e.source.rfind(otd, 0) == 0) {
    const std::string file = e.source.substr(otd.size(), e.source.rfind(" (") - otd.size());
    const nlohmann::json c = read_json(kData / "opentabletdriver" / file);
    const auto& spec = c["Specifications"];
    m.x = spec["Digitizer"]["MaxX"].get<std::int64_t>();
    m.y = spec["Digitizer"]["MaxY"].get<std::int64_t>();
    m.pressure = spec["Pen"]["MaxPressure"].get<std::int64_t>();
  } else {
    for (const auto& j : overlay["entries"])
      if (same_ids(j, e) && j["name"].get<std::string>() == e.name) take(m, j);
  }
  if (e.param_string != ParamString::none) m = param_string;
  for (const auto& p : overlay["patches"])
    if (same_ids(p["match"], e) && p["set"].contains("quirks")) take(m, p["set"]["quirks"]);
  for (const auto& j : overlay["entries"])
    if (same_ids(j, e) && j["name"].get<std::string>() == e.name && j.contains("quirks")) take(m, j["quirks"]);
  return m;
}

}  // namespace

TEST(EveryModel, DecodesAReportInItsFamilysLayout) {
  std::size_t checked = 0, descriptor_driven = 0;
  for (const DeviceEntry& e : device_table()) {
    if (e.aux) continue;
    const std::string protocol = e.protocol == "generic" ? e.vendor_protocol : e.protocol;
    if (protocol.empty()) {
      ++descriptor_driven;  // read through the tablet's own descriptor (tests/hid/descriptor_test)
      continue;
    }
    SCOPED_TRACE(e.name + " (" + e.source + "), " + protocol);
    const Protocol* p = find_protocol(protocol);
    ASSERT_NE(p, nullptr);
    auto enc = encoders().find(std::string(p->name));
    ASSERT_NE(enc, encoders().end()) << "no encoder for " << p->name;
    std::string why;
    auto parser = make_pen_parser(&e, {}, false, protocol, why);
    ASSERT_TRUE(parser) << why;
    // Tablets whose ranges only their parameter string gives (the entries that stand for
    // every model of a shared id) get one: 40000 x 25000, 8191 levels, 5080 lpi.
    static const std::vector<std::uint8_t> v2 = {18, 0x03, 0x40, 0x9c, 0x00, 0xa8, 0x61, 0x00, 0xff,
                                                  0x1f, 0xd8, 0x13, 0,    0,    0,    0,    0,    0};
    static const std::vector<std::uint8_t> v1 = {12, 0x03, 0x40, 0x9c, 0xa8, 0x61, 0x00, 0x00, 0xff, 0x1f, 0xd8, 0x13};
    std::optional<PenRanges> params;
    if (e.param_string == ParamString::uclogic_v2) params = parse_param_string(e.param_string, v2);
    if (e.param_string == ParamString::uclogic_v1) params = parse_param_string(e.param_string, v1);
    const PenRanges ranges = resolve_ranges(parser->native_ranges(), &e, params, parser->protocol());
    ASSERT_TRUE(ranges.known()) << "no ranges for a vendor protocol";
    // The parameter strings above say 40000 x 25000 and 8191 levels.
    const Maxima want = expected_maxima(e, Maxima{40000, 25000, 8191});
    ASSERT_GT(want.x, 0) << "the entry's source gives no ranges";
    EXPECT_EQ(ranges.x_max, want.x);
    EXPECT_EQ(ranges.y_max, want.y);
    EXPECT_EQ(ranges.pressure_max, want.pressure);
    const Pen pen{static_cast<std::uint32_t>(want.x * 3 / 4), static_cast<std::uint32_t>(want.y / 3),
                  static_cast<std::uint32_t>(want.pressure / 2), static_cast<std::uint32_t>(want.pressure)};
    StrokeSegmenter seg(1, ranges);
    std::vector<TabletEvent> events;
    for (const Report& r : enc->second(pen)) {
      PenFrame f;
      const ReportResult res = parser->parse(r, f);
      ASSERT_EQ(res.kind, ReportKind::pen) << res.reason;
      seg.feed(f, 0, events);
    }
    ASSERT_TRUE(seg.stroke_open()) << "the pen did not go down";
    const Sample* s = nullptr;
    for (const auto& ev : events)
      if (const auto* smp = std::get_if<Sample>(&ev)) s = smp;
    ASSERT_NE(s, nullptr);
    // Integer device units over their maxima: exact up to the division's rounding.
    EXPECT_NEAR(s->x, double(pen.x) / double(want.x), 1e-12);
    EXPECT_NEAR(s->y, double(pen.y) / double(want.y), 1e-12);
    // Pressure: the family's own resolution (Intuos below 2047 levels loses its low bit).
    EXPECT_NEAR(s->pressure, double(pen.pressure) / double(want.pressure), 1.0 / double(want.pressure));
    ++checked;
  }
  EXPECT_GT(checked, 450u);
  RecordProperty("models_checked", static_cast<int>(checked));
  RecordProperty("descriptor_driven", static_cast<int>(descriptor_driven));
}
