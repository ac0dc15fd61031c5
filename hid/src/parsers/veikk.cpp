// VEIKK and Acepen (OpenTabletDriver's Veikk and Acepen parsers): a sub-report type in
// byte 1 (0x41 pen, 0x42 pad, 0x43 touchpad) and the pen state in byte 2 (bit 5 in range,
// 0xc0 the pen left, bits 1, 2 the buttons, bit 0 the tip).
#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

enum class Variant {
  wide,       // X u24 @3, Y u24 @6, pressure @9
  wide_tilt,  // and tilt @11/@12
  narrow,     // X @3, Y @5, pressure @7 (V1, A15)
  acepen,     // narrow, and tilt @9/@10
};

template <Variant V>
class VeikkParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) {
      // The pad's sub-reports are shorter than the pen's.
      if (!(r.kind == ReportKind::malformed && d.size() >= 5 && (d[1] == 0x42 || d[1] == 0x43))) return r;
    }
    if (d[1] == 0x42 || d[1] == 0x43) return pad(d);
    if (d[1] != 0x41) return other("not a pen, pad or touchpad report");
    const std::uint8_t s = d[2];
    PenFrame f;
    f.in_range = (s & 0x20) && s != 0xc0;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    if constexpr (V == Variant::wide || V == Variant::wide_tilt) {
      if (d.size() < (V == Variant::wide_tilt ? 13u : 11u)) return malformed(protocol_.short_reason.c_str());
      f.x = le16(d, 3) | (std::int64_t(d[5]) << 16);
      f.y = le16(d, 6) | (std::int64_t(d[8]) << 16);
      f.pressure = le16(d, 9);
      if constexpr (V == Variant::wide_tilt) f.tilt_x_deg = s8(d[11]), f.tilt_y_deg = s8(d[12]);
    } else {
      f.x = le16(d, 3), f.y = le16(d, 5), f.pressure = le16(d, 7);
      if constexpr (V == Variant::acepen) {
        if (d.size() >= 11) f.tilt_x_deg = s8(d[9]), f.tilt_y_deg = s8(d[10]);
      }
    }
    return done(d, f, out);
  }

 private:
  // OpenTabletDriver's VeikkAuxReport and VeikkGestureTouchpadReport: 0x42, the express
  // keys — byte 3 bit 0 down, byte 4 which (a bitmap); 0x43, a swipe on the touchpad —
  // byte 2 bit 0 while it lasts, byte 3 bit 0 up, 1 down, 2 left, 3 right: a step of dial
  // 0 (up +1) or dial 1 (right +1), once, where it begins.
  ReportResult pad(std::span<const std::uint8_t> d) {
    pad_ = {};
    if (d[1] == 0x42) {
      pad_.has_buttons = true;
      pad_.buttons = (d[3] & 0x01) ? d[4] : 0;
      return {ReportKind::pad, ""};
    }
    const bool on = d[2] & 0x01;
    if (on && !swiping_) {
      const std::uint8_t w = d[3];
      if (w & 0x01) pad_.dial = 0, pad_.dial_steps = +1;
      else if (w & 0x02) pad_.dial = 0, pad_.dial_steps = -1;
      else if (w & 0x08) pad_.dial = 1, pad_.dial_steps = +1;
      else if (w & 0x04) pad_.dial = 1, pad_.dial_steps = -1;
    }
    swiping_ = on;
    return {ReportKind::pad, ""};
  }
  bool swiping_ = false;
};

}  // namespace

const Factory veikk = make<VeikkParser<Variant::wide>>, veikk_tilt = make<VeikkParser<Variant::wide_tilt>>,
              veikk_v1 = make<VeikkParser<Variant::narrow>>, acepen = make<VeikkParser<Variant::acepen>>;

}  // namespace sketch::hid::parsers
