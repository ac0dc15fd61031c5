// XP-Pen (UGEE) vendor reports (hid-uclogic-params.c uclogic_params_ugee_v2_init;
// OpenTabletDriver's XP_Pen parsers).
#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

// "UGEE v2" vendor mode, report 2 after the 02 b0 04 init.
class XpPenV2Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (auto r = check(d); r.kind != ReportKind::pen) return r;
    const std::uint8_t s = d[1];
    if (s >= 0xf0) return other("frame (pad) report");
    PenFrame f;
    f.in_range = (s & 0x20) && !(s & 0x10) && s != 0xc0;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.eraser = s & 0x08;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6) & 0x1fff;
    if (d.size() >= 12) f.x |= std::int64_t(d[10]) << 16, f.y |= std::int64_t(d[11]) << 16;
    f.tilt_x_deg = s8(d[8]), f.tilt_y_deg = s8(d[9]);
    out = f;
    return kPen;
  }
};

}  // namespace

std::unique_ptr<PenParser> make_xppen_v2(const Protocol& p, const PenRanges& r) { return make<XpPenV2Parser>(p, r); }

}  // namespace sketch::hid::parsers
