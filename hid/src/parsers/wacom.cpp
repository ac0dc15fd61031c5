// Wacom's own report layouts, for tablets whose descriptor does not describe their pen
// report (linuxwacom/input-wacom wacom_wac.c; OpenTabletDriver's Wacom parsers).
#include <algorithm>

#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

// A Wacom touch ring's byte (wacom_intuos_pad; the PTH-660's TouchRing and its status):
// bit 7 a finger on it, bits 0-6 its position of 72. Intuos4/5 report it as it is (the
// kernel's wacom_intuos_pad does); the PTH-x60's report is its HID descriptor's, which
// hid-wacom turns (`turn`, with the entry's quirks).
void wacom_ring(PadFrame& pad, std::uint8_t v, const Quirks* turn = nullptr) {
  pad.strip = 0, pad.strip_kind = PadControl::ring, pad.strip_max = 71;
  const int pos = std::min(v & 0x7f, 71);
  pad.strip_value = !(v & 0x80) ? -1 : turn ? wacom_ring_position(pos, 0, 71, *turn) : pos;
}

// Bamboo / One by Wacom / Intuos CTL-4xx pen, report 2 (wacom_bpt_pen; OpenTabletDriver
// IntuosTabletReport).
class WacomBptParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    PenFrame f;
    const std::uint8_t s = d[1];
    f.in_range = (s & 0x40) != 0;  // proximity: X/Y are valid
    const bool ready = (s & 0x20) != 0;  // pressure and buttons are valid
    if (f.in_range) {
      f.x = le16(d, 2), f.y = le16(d, 4);
      // Hover distance: distance_max − byte 8, which passes the maximum once the pen
      // presses (wacom_bpt_pen); the maximum is 63 on the tablets of 2048 levels and more
      // (One by Wacom, CTL-4xx), 31 on the older ones of 1024 (wacom_features_0x30E, 0xD4).
      if (d.size() >= 9) {
        f.distance_max = r_.pressure_max >= 2047 ? 63 : 31;
        f.distance = d[8] <= f.distance_max ? f.distance_max - d[8] : 0;
      }
      if (ready) {
        f.pressure = le16(d, 6);
        f.tip = s & 0x01;
        f.barrel = s & 0x02;
        f.barrel2 = s & 0x04;
        f.eraser = s & 0x08;
      }
    }
    return done(d, f, out);
  }
};

// Intuos 3/4/5/Pro "protocol 4/5" pen, report 2 (wacom_intuos_inout and
// wacom_intuos_general in input-wacom 4.18/wacom_wac.c).
class WacomIntuosParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (!d.empty() && (d[0] == 0x0c || d[0] == 0x03)) return pad(d);
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    if ((s & 0xfc) == 0xc0) {  // tool enters: serial and tool id
      serial_ = (std::uint64_t(d[3] & 0x0f) << 28) | (std::uint64_t(d[4]) << 20) | (std::uint64_t(d[5]) << 12) |
                (std::uint64_t(d[6]) << 4) | (d[7] >> 4);
      const std::uint32_t id = (std::uint32_t(d[2]) << 4) | (d[3] >> 4) | (std::uint32_t(d[7] & 0x0f) << 16) |
                               (std::uint32_t(d[8] & 0xf0) << 8);
      eraser_ = (id & 0x0008) != 0;
      tool_type_ = id;
      tool_known_ = true;
      out = PenFrame{};
      out.in_range = true;
      out.eraser = eraser_;
      out.serial = serial_;
      out.tool_type = tool_type_;
      out.x = last_x_, out.y = last_y_;
      return kPen;
    }
    if ((s & 0xfe) == 0x80) {  // tool leaves
      tool_known_ = false;
      out = PenFrame{};
      out.in_range = false;
      return kPen;
    }
    if ((s & 0xfe) == 0x20) return other("in-range packet without coordinates");
    if (!tool_known_) return other("pen packet before the tool entered");
    if ((s & 0xb8) != 0xa0) return other("not a pen packet (mouse, airbrush wheel, lens)");
    PenFrame f;
    f.in_range = true;
    f.x = (be16(d, 2) << 1) | ((d[9] >> 1) & 1);
    f.y = (be16(d, 4) << 1) | (d[9] & 1);
    std::int64_t p = (std::int64_t(d[6]) << 3) | ((d[7] & 0xc0) >> 5) | (s & 1);
    if (r_.pressure_max < 2047) p >>= 1;
    f.pressure = p;
    f.tilt_x_deg = static_cast<double>((((d[7] << 1) & 0x7e) | (d[8] >> 7)) - 64);
    f.tilt_y_deg = static_cast<double>((d[8] & 0x7f) - 64);
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.tip = p > 10;
    f.has_tip_bit = true;
    f.eraser = eraser_;
    f.serial = serial_;
    f.tool_type = tool_type_;
    // Distance: the top 6 bits of byte 9 (Intuos3 and later, distance_max 63).
    f.distance = d[9] >> 2, f.distance_max = 63;
    last_x_ = f.x, last_y_ = f.y;
    return done(d, f, out);
  }

 private:
  // The pad, a tool of its own that is always in proximity (wacom_intuos_pad): report 12
  // on Intuos4 (ring in byte 1, bit 7 a finger on it; the ring's button byte 2 bit 0, the
  // keys byte 3) and on Intuos3 and the first Cintiqs (two strips, 13 bits each @1 and @3,
  // keys in bytes 5 and 6), which the pressure tells apart (1024 levels against 2048);
  // report 3 on Intuos5 and Intuos Pro (ring byte 2, its button byte 3 bit 0, keys byte 4).
  // The ring's button is button 0, the keys follow, as the kernel numbers them.
  ReportResult pad(std::span<const std::uint8_t> d) {
    pad_ = {};
    const bool intuos3 = d[0] == 0x0c && r_.pressure_max > 0 && r_.pressure_max < 2047;
    if (d.size() < (intuos3 ? 7u : d[0] == 0x03 ? 5u : 4u)) return malformed("pad report too short");
    pad_.has_buttons = true;
    if (intuos3) {
      pad_.buttons = ((d[6] & 0x10u) << 5) | ((d[5] & 0x10u) << 4) | ((d[6] & 0x0fu) << 4) | (d[5] & 0x0fu);
      const std::int32_t s1 = ((d[1] & 0x1f) << 8) | d[2], s2 = ((d[3] & 0x1f) << 8) | d[4];
      pad_.strip = 0, pad_.strip2 = 1, pad_.strip_kind = PadControl::strip, pad_.strip_max = 0x1fff;
      pad_.strip_value = s1 ? s1 : -1, pad_.strip2_value = s2 ? s2 : -1;
    } else if (d[0] == 0x0c) {
      pad_.buttons = (std::uint32_t(d[3]) << 1) | (d[2] & 0x01u);
      wacom_ring(pad_, d[1]);
    } else {
      pad_.buttons = (std::uint32_t(d[4]) << 1) | (d[3] & 0x01u);
      wacom_ring(pad_, d[2]);
    }
    return {ReportKind::pad, ""};
  }

  bool tool_known_ = false, eraser_ = false;
  std::uint64_t serial_ = 0;
  std::uint32_t tool_type_ = 0;
  std::int64_t last_x_ = 0, last_y_ = 0;
};

// Graphire / Graphire4 / PenStation, report 2 (wacom_graphire_irq).
class WacomGraphireParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    PenFrame f;
    f.in_range = (s & 0x80) != 0;
    const int tool = (s >> 5) & 3;  // 0 pen, 1 eraser, 2/3 mouse
    if (f.in_range && tool >= 2) return other("mouse tool");
    if (f.in_range) {
      f.eraser = tool == 1;
      f.x = le16(d, 2), f.y = le16(d, 4);
      f.pressure = d[6] | ((d[7] & 3) << 8);
      f.tip = s & 0x01;
      f.barrel = s & 0x02;
      f.barrel2 = s & 0x04;
    }
    return done(d, f, out);
  }
};

// PenPartner, reports 1 and 2 (wacom_penpartner_irq).
class WacomPenPartnerParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    PenFrame f;
    const int p = s8(d[6]);
    f.x = le16(d, 1), f.y = le16(d, 3);
    f.pressure = p + 127;
    if (d[0] == 0x01) {
      f.in_range = d[5] & 0x80;
      f.eraser = d[5] & 0x20;
      f.barrel = d[5] & 0x40;
      f.tip = p > -127;
    } else {
      f.in_range = true;
      f.eraser = d[5] & 0x20;
      f.tip = p > -80 && !f.eraser;
      f.barrel = d[5] & 0x40;
    }
    return done(d, f, out);
  }
};

// Intuos Pro 2 / Intuos (CTL-4100, CTL-6100) / Cintiq Pro "HID generic" pen report 0x10,
// for captures without their descriptor (OpenTabletDriver IntuosV2Report; the PTH-660
// descriptor in ../shared/docs/hid-protocols.md §3.2.5): X u24 @2, Y u24 @5, pressure
// @8, tilt @10/@11; byte 1 tip, barrel, 2nd barrel, eraser, invert, in range, sense.
class WacomIntuosV2Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (!d.empty() && d[0] == 0x11) return pad(d);
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    PenFrame f;
    f.in_range = (s & 0x60) != 0;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.eraser = (s & 0x18) != 0;
    f.x = le24(d, 2), f.y = le24(d, 5), f.pressure = le16(d, 8);
    if (d.size() >= 12) f.tilt_x_deg = s8(d[10]), f.tilt_y_deg = s8(d[11]);
    // Distance @16 counts up towards the surface (Z; the kernel reports 63 − it), the
    // serial @17 and its high half @21, the tool type @25.
    if (d.size() >= 17 && f.in_range) f.distance_max = 63, f.distance = 63 - std::min<int>(d[16], 63);
    if (d.size() >= 27) {
      f.serial = (std::uint64_t(le16(d, 17)) | (std::uint64_t(le16(d, 19)) << 16)) |
                 ((std::uint64_t(le16(d, 21)) | (std::uint64_t(le16(d, 23)) << 16)) << 32);
      f.tool_type = le16(d, 25);
    }
    return done(d, f, out);
  }

 private:
  // The pad report 0x11 as the PTH-660's descriptor lays it out (tests/data/traces/
  // descriptors/wacom_pth660_v145_056a_0357.hid.txt; OpenTabletDriver IntuosV2AuxReport
  // reads byte 1): the keys in byte 1, their capacitive sensors in byte 2 (not presses),
  // the ring's centre button byte 3 bit 0 (button 8), the ring 0-71 in byte 4 bits 0-6
  // with bit 7 a finger on it. Tablets without a ring send zeros there.
  ReportResult pad(std::span<const std::uint8_t> d) {
    pad_ = {};
    if (d.size() < 5) return malformed("pad report shorter than 5 bytes");
    pad_.has_buttons = true;
    pad_.buttons = d[1] | (std::uint32_t(d[3] & 0x01) << 8);
    wacom_ring(pad_, d[4], &quirks_);
    return {ReportKind::pad, ""};
  }
};

// Intuos (2020s, CTL-x100 Bluetooth generation) report 0x1f (OpenTabletDriver
// IntuosV3Report): state in byte 2, X @3, Y @5, pressure @7, tilt @9/@11.
class WacomIntuosV3Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[2];
    PenFrame f;
    f.in_range = true;  // the report comes only while the pen is in proximity
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.x = le16(d, 3), f.y = le16(d, 5), f.pressure = le16(d, 7);
    f.tilt_x_deg = s8(d[9]), f.tilt_y_deg = s8(d[11]);
    return done(d, f, out);
  }
};

// PL pen displays (wacom_pl_irq): 7-bit packed coordinates, signed pressure, and one bit
// that is the eraser or the second button depending on how the pen entered.
class WacomPlParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    PenFrame f;
    f.in_range = d[1] & 0x40;
    if (!f.in_range) {
      entered_ = false;
      return done(d, f, out);
    }
    if (!entered_) eraser_ = d[4] & 0x20, entered_ = true;
    f.x = ((d[1] & 0x03) << 14) + (d[2] << 7) + d[3];
    f.y = ((d[4] & 0x03) << 14) + (d[5] << 7) + d[6];
    f.pressure = ((d[7] ^ 0x40) << 2) + ((d[4] & 0x40) >> 5) + ((d[4] & 0x04) >> 2);
    f.tip = d[4] & 0x08;
    f.barrel = d[4] & 0x10;
    f.barrel2 = (d[4] & 0x20) && !eraser_;
    f.eraser = eraser_;
    return done(d, f, out);
  }

 private:
  bool entered_ = false, eraser_ = false;
};

// PTU pen displays (wacom_ptu_irq): tip, barrel, eraser, 2nd barrel, proximity in byte 1.
class WacomPtuParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    PenFrame f;
    f.in_range = s & 0x20;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.eraser = s & 0x04;
    f.barrel2 = s & 0x10;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    return done(d, f, out);
  }
};

// Bamboo Pad, report 0x10 with sub-report 1 for the pen (OpenTabletDriver BambooPad).
class WacomBambooPadParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    if (d[1] != 0x01) return other("pad or touch report");
    const std::uint8_t s = d[2];
    PenFrame f;
    f.in_range = true;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.eraser = s & 0x08;
    f.x = le16(d, 3), f.y = le16(d, 5), f.pressure = le16(d, 7);
    return done(d, f, out);
  }
};

}  // namespace

std::int32_t wacom_ring_position(std::int64_t v, std::int64_t lmin, std::int64_t lmax, const Quirks& q) {
  const std::int64_t range = lmax - lmin + 1;
  if (q.ring_reversed) v = lmax - v;
  v += q.ring_origin[0] * range / q.ring_origin[1];  // integer division, as the kernel's
  if (v > lmax) v -= range;
  else if (v < lmin) v += range;
  return static_cast<std::int32_t>(v - lmin);
}

const Factory wacom_bpt = make<WacomBptParser>, wacom_intuos = make<WacomIntuosParser>,
              wacom_intuos_v2 = make<WacomIntuosV2Parser>, wacom_intuos_v3 = make<WacomIntuosV3Parser>,
              wacom_graphire = make<WacomGraphireParser>, wacom_penpartner = make<WacomPenPartnerParser>,
              wacom_pl = make<WacomPlParser>, wacom_ptu = make<WacomPtuParser>,
              wacom_bamboo_pad = make<WacomBambooPadParser>;

}  // namespace sketch::hid::parsers
