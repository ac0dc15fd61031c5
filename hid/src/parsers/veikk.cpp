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
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    if (d[1] != 0x41) return other("pad or touchpad report");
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
};

}  // namespace

const Factory veikk = make<VeikkParser<Variant::wide>>, veikk_tilt = make<VeikkParser<Variant::wide_tilt>>,
              veikk_v1 = make<VeikkParser<Variant::narrow>>, acepen = make<VeikkParser<Variant::acepen>>;

}  // namespace sketch::hid::parsers
