// KYE/Genius and Waltop tablets, and the layouts OpenTabletDriver reads with the same
// parsers (Lifetec, ViewSonic WoodPad).
#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

// KYE/Genius EasyPen, MousePen and PenSketch (linux drivers/hid/hid-kye.c): "DataFormat
// 2" report 0x10 once the feature report 5 (12 10 11 12 00 00 00) enabled it, and the
// same layout as report 9 before: byte 1 tip, barrel, tablet pick (2nd button), bit 7
// in range; X @2, Y @4, pressure @6. The firmware's own descriptor describes no pen (or
// caps its maxima at 32767): the kernel replaces it, and so do we, by this layout.
// Report 0x11 is the mouse tool.
class KyeParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (!d.empty() && d[0] == 0x11) return other("mouse tool");
    if (!d.empty() && d[0] == 0x12) return frame(d);
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    PenFrame f;
    f.in_range = in_range_.in_range(s & 0x80);
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    return done(d, f, out);
  }

 private:
  // The frame buttons, report 0x12 beside the pen's (hid-kye.c kye_tablet_fixup appends
  // the *_control_rdesc of EasyPen M406/M506/M610X, PenSketch M912/T609A and MousePen
  // M508X to the pen's descriptor): byte 1 a bitmap of up to 8 keys; the MousePen M508X's
  // scroll wheel is a signed step count in byte 4 (AC Scroll, relative), which the others
  // leave 0.
  ReportResult frame(std::span<const std::uint8_t> d) {
    pad_ = {};
    if (d.size() < 2) return malformed("frame report shorter than 2 bytes");
    pad_.has_buttons = true;
    pad_.buttons = d[1];
    if (d.size() >= 5 && d[4] != 0) pad_.dial = 0, pad_.dial_steps = s8(d[4]);
    return {ReportKind::pad, ""};
  }

  BitOnceSeen in_range_;
};

// Genius tablets of the second generation and Waltop's "tablet" mode (feature reports
// 02 04 00, 02 02 00, 02 10 01; OpenTabletDriver GeniusReportParserV2): report 2, X @1,
// Y @3, state in byte 5 (bit 2: the tip, so the pressure @6 is valid; bits 3, 4: the
// buttons). Report 5 is the button strip.
class GeniusV2Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[5];
    PenFrame f;
    f.in_range = true;
    f.tip = s & 0x04;
    f.barrel = s & 0x08;
    f.barrel2 = s & 0x10;
    f.x = le16(d, 1), f.y = le16(d, 3), f.pressure = f.tip ? le16(d, 6) : 0;
    return done(d, f, out);
  }
};

// Waltop in its default mode (linux drivers/hid/hid-waltop.c, the fixed descriptors):
// report 16, byte 1 low nibble the pressed switch as an array (1 tip, 2 barrel, 3 tablet
// pick), bit 4 in range; X @2, Y @4, pressure @6. Report 2 is the vendor "tablet" mode,
// read like Genius V2.
class WaltopParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    if (d[0] == 0x02) return vendor_mode_.parse(d, out);
    const std::uint8_t s = d[1];
    PenFrame f;
    f.in_range = s & 0x10;
    const int pressed = s & 0x0f;
    f.tip = pressed == 1;
    f.barrel = pressed == 2;
    f.barrel2 = pressed == 3;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    return done(d, f, out);
  }
  WaltopParser(const Protocol& p, PenRanges r, Quirks q) : VendorParser(p, r, q), vendor_mode_(p, r, q) {}

 private:
  GeniusV2Parser vendor_mode_;
};

// Lifetec (OpenTabletDriver LifetecReportParser): report 2, X @1, Y @3, buttons in byte 5
// bits 3 and 4, pressure @6; no tip bit (the pressure threshold decides).
class LifetecParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    PenFrame f;
    f.in_range = true;
    f.has_tip_bit = false;
    f.barrel = d[5] & 0x08;
    f.barrel2 = d[5] & 0x10;
    f.x = le16(d, 1), f.y = le16(d, 3), f.pressure = le16(d, 6);
    return done(d, f, out);
  }
};

// ViewSonic WoodPad (OpenTabletDriver WoodPadReport): state in byte 9 (bits 0 and 1 both
// set: a pen report; bit 2 the tip; bits 3, 4 the buttons), X @1, Y @5, pressure @10,
// tilt @12/@13.
class ViewSonicParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[9];
    if ((s & 0x03) != 0x03) return other("not a pen report");
    PenFrame f;
    f.in_range = true;
    f.tip = s & 0x04;
    f.barrel = s & 0x08;
    f.barrel2 = s & 0x10;
    f.x = le16(d, 1), f.y = le16(d, 5), f.pressure = f.tip ? le16(d, 10) : 0;
    f.tilt_x_deg = s8(d[12]), f.tilt_y_deg = s8(d[13]);
    return done(d, f, out);
  }
};

}  // namespace

const Factory kye = make<KyeParser>, genius_v2 = make<GeniusV2Parser>, waltop = make<WaltopParser>,
              lifetec = make<LifetecParser>, viewsonic = make<ViewSonicParser>;

}  // namespace sketch::hid::parsers
