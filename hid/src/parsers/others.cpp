// The smaller vendors OpenTabletDriver reads: XENX, FlooGoo, RobotPen.
#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

// XENX (OpenTabletDriver XENXReportParser): report 1, byte 1 the state (0: the pen left;
// bits 1, 2 the buttons, bit 6 the eraser, bit 0 the tip), X @2, Y @4, pressure @6.
// Report 2 is the pad.
class XenxParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    PenFrame f;
    f.in_range = s != 0;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.eraser = s & 0x40;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    return done(d, f, out);
  }
};

// FlooGoo FMA (OpenTabletDriver FmaReportParser): report 1 of 12 bytes, bit 5 in range,
// X @2, Y @4, pressure @6, tilt as signed hundredths of a degree @8/@10.
class FlooGooParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    PenFrame f;
    f.in_range = s & 0x20;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.eraser = s & 0x08;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    f.tilt_x_deg = static_cast<std::int16_t>(le16(d, 8)) * 0.01;
    f.tilt_y_deg = static_cast<std::int16_t>(le16(d, 10)) * 0.01;
    return done(d, f, out);
  }
};

// RobotPen (OpenTabletDriver RobotPenReportParser): byte 1 0x42 while the pen is near,
// X @6, Y @8, pressure @10, the button bit 1 of byte 11; no tip bit. The table gives 1023
// levels, so the pressure is the low 10 bits (OpenTabletDriver reads all 16, which puts
// the button into the pressure).
class RobotPenParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    PenFrame f;
    f.in_range = d[1] == 0x42;
    f.has_tip_bit = false;
    if (f.in_range) {
      f.barrel = d[11] & 0x02;
      f.x = le16(d, 6), f.y = le16(d, 8), f.pressure = le16(d, 10) & 0x03ff;
    }
    return done(d, f, out);
  }
};

}  // namespace

const Factory xenx = make<XenxParser>, floogoo = make<FlooGooParser>, robotpen = make<RobotPenParser>;

}  // namespace sketch::hid::parsers
