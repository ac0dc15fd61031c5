// XP-Pen (UGEE) reports: the vendor report 2 after `02 b0 04` (UGEE v2, hid-uclogic-params.c
// uclogic_params_ugee_v2_init) or `02 b0 02`, and report 7 of the firmware mode, which the
// same layout serves; and the variants OpenTabletDriver knows (XP_Pen parsers; the
// kurikaesu userspace driver reads the same bytes). Byte 1: 0xc0 the pen left, 0xf0 and
// up a frame (pad) report; bit 5 in range, bit 4 an auxiliary report, bit 3 the eraser,
// bits 1 and 2 the buttons, bit 0 the tip. X @2, Y @4 (high bytes @10/@11 in 12-byte
// reports), pressure @6, tilt @8/@9 in 10-byte reports.
#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

enum class Variant {
  standard,         // XP_PenReportParser
  gen2,             // pressure offset by 16384, its 14th bit in byte 13; pen when (s & 0xf0) == 0xa0
  offset_pressure,  // 12-byte reports: pressure counts down from 8192, no high bytes
  offset_aux,       // bit 5 marks the auxiliary report; every other report is the pen
  xencelabs,        // eraser in bit 6, a third button in bit 3
};

template <Variant V>
class XpPenParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    PenFrame f;
    if (s == 0xc0) return done(d, f, out);  // the pen left
    if (s >= 0xf0) return frame(d);
    if constexpr (V == Variant::offset_aux) {
      if (s & 0x20) return frame(d);
      f.in_range = true;
    } else if constexpr (V == Variant::gen2) {
      if ((s & 0xf0) != 0xa0) return other("not a pen report");
      f.in_range = true;
    } else {
      if ((s & 0x10) && V != Variant::xencelabs) return frame(d);
      f.in_range = s & 0x20;
    }
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    if constexpr (V == Variant::xencelabs) {
      f.barrel3 = s & 0x08;
      f.eraser = s & 0x40;
    } else {
      f.eraser = s & 0x08;
    }
    f.x = le16(d, 2), f.y = le16(d, 4);
    const std::int64_t p = le16(d, 6);
    const bool wide = d.size() >= 12;
    if constexpr (V == Variant::gen2) {
      f.pressure = std::max<std::int64_t>(0, p - 16384) | (d.size() >= 14 ? std::int64_t(d[13] & 1) << 13 : 0);
    } else if constexpr (V == Variant::offset_pressure) {
      f.pressure = wide ? std::max<std::int64_t>(0, 8192 - p) : p;
    } else {
      // 13 bits on tablets of 8192 levels or fewer (bits 13-15 are not pressure there).
      f.pressure = r_.pressure_max > 0 && r_.pressure_max < 8192 ? (p & 0x1fff) : p;
    }
    if (wide && V != Variant::offset_pressure) f.x |= std::int64_t(d[10]) << 16, f.y |= std::int64_t(d[11]) << 16;
    if (d.size() >= 10) f.tilt_x_deg = s8(d[8]), f.tilt_y_deg = s8(d[9]);
    return done(d, f, out);
  }

 private:
  // The frame (pad) report: the express keys as a bitmap from byte 2, up to 20 of them
  // (OpenTabletDriver XP_PenAuxReport), and the dials in byte 7 (hid-uclogic-params.c
  // bitmap_dial_byte 7, uclogic_raw_event_frame): 1 the first dial clockwise, 2 against
  // it; 0x10 and 0x20 the second dial (Artist 22R Pro).
  ReportResult frame(std::span<const std::uint8_t> d) {
    pad_ = {};
    if (d.size() < 5) return malformed("frame report shorter than 5 bytes");
    pad_.has_buttons = true;
    pad_.buttons = le24(d, 2) & 0xfffffu;
    if (d.size() >= 8) {
      switch (d[7]) {
        case 0x01: pad_.dial = 0, pad_.dial_steps = 1; break;
        case 0x02: pad_.dial = 0, pad_.dial_steps = -1; break;
        case 0x10: pad_.dial = 1, pad_.dial_steps = 1; break;
        case 0x20: pad_.dial = 1, pad_.dial_steps = -1; break;
        default: break;
      }
    }
    return {ReportKind::pad, ""};
  }
};

}  // namespace

const Factory xppen = make<XpPenParser<Variant::standard>>, xppen_gen2 = make<XpPenParser<Variant::gen2>>,
              xppen_offset_pressure = make<XpPenParser<Variant::offset_pressure>>,
              xppen_offset_aux = make<XpPenParser<Variant::offset_aux>>,
              xencelabs = make<XpPenParser<Variant::xencelabs>>;

}  // namespace sketch::hid::parsers
