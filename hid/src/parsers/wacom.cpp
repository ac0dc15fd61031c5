// Wacom's own report layouts, for tablets whose descriptor does not describe their pen
// report (linuxwacom/input-wacom wacom_wac.c; OpenTabletDriver's Wacom parsers).
#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

// Bamboo / One by Wacom / Intuos CTL-4xx pen, report 2 (wacom_bpt_pen; OpenTabletDriver
// IntuosTabletReport).
class WacomBptParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    PenFrame f;
    const std::uint8_t s = d[1];
    f.in_range = (s & 0x40) != 0;        // proximity: X/Y are valid
    const bool ready = (s & 0x20) != 0;  // pressure and buttons are valid
    if (f.in_range) {
      f.x = le16(d, 2), f.y = le16(d, 4);
      if (ready) {
        f.pressure = le16(d, 6);
        f.tip = s & 0x01;
        f.barrel = s & 0x02;
        f.barrel2 = s & 0x04;
        f.eraser = s & 0x08;
      }
    }
    out = f;
    return kPen;
  }
};

// Intuos 3/4/5/Pro "protocol 4/5" pen, report 2 (wacom_intuos_inout and
// wacom_intuos_general in input-wacom 4.18/wacom_wac.c).
class WacomIntuosParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    if ((s & 0xfc) == 0xc0) {  // tool enters: serial and tool id
      serial_ = (std::uint64_t(d[3] & 0x0f) << 28) | (std::uint64_t(d[4]) << 20) | (std::uint64_t(d[5]) << 12) |
                (std::uint64_t(d[6]) << 4) | (d[7] >> 4);
      const std::uint32_t id = (std::uint32_t(d[2]) << 4) | (d[3] >> 4) | (std::uint32_t(d[7] & 0x0f) << 16) |
                               (std::uint32_t(d[8] & 0xf0) << 8);
      eraser_ = (id & 0x0008) != 0;
      tool_known_ = true;
      out = PenFrame{};
      out.in_range = true;
      out.eraser = eraser_;
      out.serial = serial_;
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
    last_x_ = f.x, last_y_ = f.y;
    out = f;
    return kPen;
  }

 private:
  bool tool_known_ = false, eraser_ = false;
  std::uint64_t serial_ = 0;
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
    out = f;
    return kPen;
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
    out = f;
    return kPen;
  }
};

}  // namespace

std::unique_ptr<PenParser> make_wacom_bpt(const Protocol& p, const PenRanges& r) { return make<WacomBptParser>(p, r); }
std::unique_ptr<PenParser> make_wacom_intuos(const Protocol& p, const PenRanges& r) {
  return make<WacomIntuosParser>(p, r);
}
std::unique_ptr<PenParser> make_wacom_graphire(const Protocol& p, const PenRanges& r) {
  return make<WacomGraphireParser>(p, r);
}
std::unique_ptr<PenParser> make_wacom_penpartner(const Protocol& p, const PenRanges& r) {
  return make<WacomPenPartnerParser>(p, r);
}

}  // namespace sketch::hid::parsers
