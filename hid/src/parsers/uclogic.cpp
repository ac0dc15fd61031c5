// UC-Logic and the brands built on its firmware (Huion, Gaomon, Veikk, ...): their vendor
// reports and parameter strings (hid-uclogic-params.c, hid-uclogic-rdesc.c; the
// hid-bpf-uclogic protocol notes; OpenTabletDriver's UCLogic parsers).
#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

// v1 pen (hid-uclogic-params.c uclogic_params_pen_init_v1; hid-uclogic-rdesc.c v1
// template): report 7, 8 bytes, tip, barrel, 2nd barrel in byte 1, X @2, Y @4, pressure
// @6. Its in-range bit 6 is inverted (1 = out) once the tablet was switched to its
// proprietary mode by reading string 100, and not in firmware mode (the Huion K26
// recording): the first report with the tip down says which, the inverted reading
// until then. The same tablets (and the UC-Logic TWHA60, DrawImage G3, KYE's) send the
// same layout as report 9 before any switch, with bit 7 as in range where the firmware
// has one at all.
class HuionV1Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    PenFrame f;
    const std::uint8_t s = d[1];
    if (d[0] == 0x07) {
      const bool bit = s & 0x40;
      if (!polarity_known_ && (s & 0x01)) inverted_ = !bit, polarity_known_ = true;
      f.in_range = bit != inverted_;
    } else {
      f.in_range = report9_.in_range(s & 0x80);
    }
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    return done(d, f, out);
  }

 private:
  bool polarity_known_ = false, inverted_ = true;
  BitOnceSeen report9_;
};

// OpenTabletDriver's plain tablet report, for tablets it reads without a parser of their
// own: X @2, Y @4, pressure @6, buttons in byte 1, no tip or proximity bit (the pressure
// threshold decides). `Skip` drops a leading byte first.
template <std::size_t Skip>
class PlainTabletParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> report, PenFrame& out) override {
    if (report.size() < Skip + 8) return report.empty() ? malformed("empty report") : malformed(protocol_.short_reason.c_str());
    const auto d = report.subspan(Skip);
    PenFrame f;
    f.in_range = true;
    f.has_tip_bit = false;
    f.barrel = d[1] & 0x02;
    f.barrel2 = d[1] & 0x04;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    return done(report, f, out);
  }
};

// v2 vendor mode, report 8 on interface 0 (hid-bpf-uclogic doc/protocol_v2.md,
// uclogic_params_pen_init_v2): X/Y 16 bits at 2/4 plus high bytes at 8/9 ("fragmented
// hires"), tilt at 10/11 with Y flipped relative to firmware mode.
class HuionV2Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    // Interface 0 in vendor mode sends nothing but report 8: another ID is garbage.
    if (!d.empty() && !is_pen_id(d[0])) return malformed("report ID is not the vendor report 8");
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    if (s & 0x70) return pad(d, s);
    PenFrame f;
    f.in_range = s & 0x80;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.barrel3 = s & 0x08;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    if (d.size() >= 10) f.x |= std::int64_t(d[8]) << 16, f.y |= std::int64_t(d[9]) << 16;
    if (d.size() >= 12) f.tilt_x_deg = s8(d[10]), f.tilt_y_deg = -static_cast<double>(s8(d[11]));
    return done(d, f, out);
  }

 private:
  // The frame sub-reports (docs/hid-protocols.md 3.3.2; the Kamvas 13 Gen 3 captions):
  // 0xe0 buttons, a bitmap from byte 4 (LSB = button 1; the Kamvas's wheel buttons are
  // bits 5 and 6); 0xf0 touch strip or ring, its position in byte 5 (0 = finger off);
  // 0xf1 dial, byte 3 its number (1, 2), byte 5 bit 0 clockwise, bit 1 counter-clockwise.
  ReportResult pad(std::span<const std::uint8_t> d, std::uint8_t s) {
    pad_ = {};
    if (d.size() < 6) return malformed("pad report shorter than 6 bytes");
    switch (s) {
      case 0xe0:
        pad_.has_buttons = true;
        pad_.buttons = le16(d, 4);
        return {ReportKind::pad, ""};
      case 0xf0:
        pad_.strip = 0, pad_.strip_kind = PadControl::strip;
        pad_.strip_value = d[5] ? d[5] : -1;
        return {ReportKind::pad, ""};
      case 0xf1:
        if (d[3] < 1) return malformed("dial report without a dial number");
        pad_.dial = d[3] - 1;
        pad_.dial_steps = (d[5] & 0x01) ? 1 : (d[5] & 0x02) ? -1 : 0;
        return {ReportKind::pad, ""};
      default: return other("pad sub-report of an unknown kind");
    }
  }
};

}  // namespace

const Factory huion_v1 = make<HuionV1Parser>, huion_v2 = make<HuionV2Parser>, tablet = make<PlainTabletParser<0>>,
              tablet_skip1 = make<PlainTabletParser<1>>;

}  // namespace sketch::hid::parsers

namespace sketch::hid {

std::optional<PenRanges> parse_param_string(ParamString layout, std::span<const std::uint8_t> raw) {
  using parsers::le16;
  PenRanges r;
  switch (layout) {
    case ParamString::none: return std::nullopt;
    case ParamString::uclogic_v1:
      if (raw.size() < 12 || raw[1] != 0x03) return std::nullopt;
      r.x_max = le16(raw, 2), r.y_max = le16(raw, 4), r.pressure_max = le16(raw, 8);
      break;
    case ParamString::uclogic_v2:
      // Rejected when it is plain UTF-16 text (a tablet without the v2 block).
      if (raw.size() < 18 || raw[1] != 0x03) return std::nullopt;
      r.x_max = raw[2] | (std::int64_t(raw[3]) << 8) | (std::int64_t(raw[4]) << 16);
      r.y_max = raw[5] | (std::int64_t(raw[6]) << 8) | (std::int64_t(raw[7]) << 16);
      r.pressure_max = le16(raw, 8);
      break;
  }
  const double lpi = le16(raw, 10);
  if (lpi > 0) r.width_mm = r.x_max / lpi * 25.4, r.height_mm = r.y_max / lpi * 25.4;
  r.source = layout == ParamString::uclogic_v1 ? "parameter string 100" : "parameter string 200";
  if (!r.known()) return std::nullopt;
  return r;
}

}  // namespace sketch::hid
