// Pen report parsers, one per protocol family. Every layout cites the source it was
// taken from (see also ../shared/docs/hid-protocols.md §3).
#include "hid/pen.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace sketch::hid {

namespace {

std::uint32_t le16(std::span<const std::uint8_t> d, std::size_t i) { return d[i] | (std::uint32_t(d[i + 1]) << 8); }
std::uint32_t be16(std::span<const std::uint8_t> d, std::size_t i) { return (std::uint32_t(d[i]) << 8) | d[i + 1]; }
std::int8_t s8(std::uint8_t v) { return static_cast<std::int8_t>(v); }

constexpr ReportResult kPen{ReportKind::pen, ""};
ReportResult other(const char* why) { return {ReportKind::other, why}; }
ReportResult malformed(const char* why) { return {ReportKind::malformed, why}; }

PenRanges table_ranges(const DeviceEntry* e, PenRanges r) {
  if (!e) return r;
  bool used = false;
  auto apply = [&](const std::optional<std::int64_t>& v, std::int64_t& slot) {
    if (v) slot = *v, used = true;
  };
  apply(e->x_max, r.x_max);
  apply(e->y_max, r.y_max);
  apply(e->pressure_max, r.pressure_max);
  apply(e->quirks.x_max, r.x_max);
  apply(e->quirks.y_max, r.y_max);
  apply(e->quirks.pressure_max, r.pressure_max);
  if (e->width_mm && e->height_mm) r.width_mm = e->width_mm, r.height_mm = e->height_mm;
  if (used) r.source = "device table";
  return r;
}

// ---------------------------------------------------------------------------------------
// Generic digitizer, driven by the report descriptor (HID Usage Tables ch. 16).
class GenericParser final : public PenParser {
 public:
  GenericParser(ReportDescriptor desc, const DeviceEntry* entry)
      : desc_(std::move(desc)), quirks_(entry ? entry->quirks : Quirks{}) {
    pens_ = find_pen_reports(desc_);
    data_offset_ = desc_.uses_report_ids ? 1 : 0;
    for (const auto& p : pens_) {
      const bool inverted =
          quirks_.in_range_inverted ||
          std::find(quirks_.in_range_inverted_reports.begin(), quirks_.in_range_inverted_reports.end(),
                    p.report_id) != quirks_.in_range_inverted_reports.end();
      inverted_.push_back(inverted);
    }
  }

  bool usable() const { return !pens_.empty(); }
  const char* protocol() const override { return "generic"; }

  PenRanges native_ranges() const override {
    PenRanges r;
    const PenFields& p = pens_.front();
    r.x_min = p.x->logical_min, r.x_max = p.x->logical_max;
    r.y_min = p.y->logical_min, r.y_max = p.y->logical_max;
    r.pressure_max = p.pressure ? p.pressure->logical_max : 1;
    r.width_mm = p.x->physical_extent_mm();
    r.height_mm = p.y->physical_extent_mm();
    r.source = "report descriptor";
    return r;
  }

  ReportResult parse(std::span<const std::uint8_t> report, PenFrame& out) override {
    if (report.empty()) return malformed("empty report");
    const std::uint8_t id = desc_.uses_report_ids ? report[0] : 0;
    std::size_t k = 0;
    while (k < pens_.size() && pens_[k].report_id != id) ++k;
    if (k == pens_.size()) {
      if (desc_.uses_report_ids && !desc_.report(id)) return malformed("report ID not in the descriptor");
      return other("not a pen report");
    }
    const PenFields& p = pens_[k];
    bool short_report = false;
    auto get = [&](const Field* f) -> std::int64_t {
      if (!f) return 0;
      auto v = f->extract(report, data_offset_);
      if (!v) {
        short_report = true;
        return 0;
      }
      return *v;
    };
    auto bit = [&](const Field* f) { return get(f) != 0; };

    PenFrame fr;
    fr.x = get(p.x) - p.x->logical_min;
    fr.y = get(p.y) - p.y->logical_min;
    fr.pressure = p.pressure ? std::max<std::int64_t>(0, get(p.pressure)) : 0;
    if (p.in_range)
      fr.in_range = bit(p.in_range) != inverted_[k];
    else if (p.sense)
      fr.in_range = bit(p.sense);
    else
      fr.in_range = true;  // mouse-mode pens report only while in proximity
    if (p.tip) {
      fr.tip = bit(p.tip);
    } else if (p.button1) {
      fr.tip = bit(p.button1);
    } else {
      fr.has_tip_bit = false;
    }
    fr.barrel = bit(p.barrel) || (!p.tip && bit(p.button2));
    fr.barrel2 = bit(p.secondary_barrel) || (!p.tip && bit(p.button3));
    bool eraser = bit(p.eraser), invert = bit(p.invert);
    const bool secondary_tip = bit(p.secondary_tip);
    if (quirks_.eraser_is_button2) fr.barrel2 = fr.barrel2 || eraser, eraser = false;
    if (quirks_.secondary_tip_is_button2) fr.barrel2 = fr.barrel2 || secondary_tip;
    if (quirks_.invert_is_button3) fr.barrel3 = invert, invert = false;
    fr.eraser = eraser || invert;
    fr.tilt_x_deg = tilt_degrees(p.x_tilt, get(p.x_tilt));
    fr.tilt_y_deg = tilt_degrees(p.y_tilt, get(p.y_tilt)) * (quirks_.tilt_y_inverted ? -1 : 1);
    fr.serial = static_cast<std::uint64_t>(get(p.serial));
    if (short_report) return malformed("report shorter than its descriptor says");
    out = fr;
    return kPen;
  }

 private:
  static double tilt_degrees(const Field* f, std::int64_t v) {
    if (!f) return 0;
    // Unit 0x14: English rotation, degrees. Without it firmware (Huion, XP-Pen) sends
    // degrees directly, whatever physical range it inherited.
    if (f->unit == 0x14 && f->logical_max > f->logical_min) {
      double t = static_cast<double>(v - f->logical_min) / static_cast<double>(f->logical_max - f->logical_min);
      return (f->physical_min + t * static_cast<double>(f->physical_max - f->physical_min)) *
             std::pow(10.0, f->unit_exponent);
    }
    return static_cast<double>(v);
  }

  ReportDescriptor desc_;
  Quirks quirks_;
  std::vector<PenFields> pens_;
  std::vector<bool> inverted_;
  std::size_t data_offset_ = 0;
};

// A vendor protocol: the reports carry no ranges, so they come from the device table.
class VendorParser : public PenParser {
 public:
  explicit VendorParser(PenRanges r) : r_(std::move(r)) {}
  PenRanges native_ranges() const final { return r_; }

 protected:
  PenRanges r_;
};

// ---------------------------------------------------------------------------------------
// Wacom Bamboo / One by Wacom / Intuos CTL-4xx pen, report 2
// (linuxwacom/input-wacom wacom_wac.c wacom_bpt_pen; OpenTabletDriver IntuosTabletReport).
class WacomBptParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  const char* protocol() const override { return "wacom-bpt"; }
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (d.empty()) return malformed("empty report");
    if (d[0] != 0x02) return other("not a pen report");
    if (d.size() < 9) return malformed("bpt pen report shorter than 9 bytes");
    PenFrame f;
    const std::uint8_t s = d[1];
    f.in_range = (s & 0x40) != 0;  // proximity: X/Y are valid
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

// Wacom Intuos 3/4/5/Pro "protocol 4/5" pen, report 2 (wacom_intuos_inout and
// wacom_intuos_general in input-wacom 4.18/wacom_wac.c).
class WacomIntuosParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  const char* protocol() const override { return "wacom-intuos"; }
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (d.empty()) return malformed("empty report");
    if (d[0] != 0x02 && d[0] != 0x10) return other("not a pen report");
    if (d.size() < 10) return malformed("Intuos pen report shorter than 10 bytes");
    const std::uint8_t s = d[1];
    if ((s & 0xfc) == 0xc0) {  // tool enters: serial and tool id
      serial_ = (std::uint64_t(d[3] & 0x0f) << 28) | (std::uint64_t(d[4]) << 20) |
                (std::uint64_t(d[5]) << 12) | (std::uint64_t(d[6]) << 4) | (d[7] >> 4);
      const std::uint32_t id = (std::uint32_t(d[2]) << 4) | (d[3] >> 4) |
                               (std::uint32_t(d[7] & 0x0f) << 16) | (std::uint32_t(d[8] & 0xf0) << 8);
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

// Wacom Graphire / Graphire4 / PenStation, report 2 (wacom_graphire_irq).
class WacomGraphireParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  const char* protocol() const override { return "wacom-graphire"; }
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (d.empty()) return malformed("empty report");
    if (d[0] != 0x02) return other("not a pen report");
    if (d.size() < 8) return malformed("Graphire pen report shorter than 8 bytes");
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

// Wacom PenPartner, reports 1 and 2 (wacom_penpartner_irq).
class WacomPenPartnerParser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  const char* protocol() const override { return "wacom-penpartner"; }
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (d.empty()) return malformed("empty report");
    if (d[0] != 0x01 && d[0] != 0x02) return other("not a pen report");
    if (d.size() < 7) return malformed("PenPartner report shorter than 7 bytes");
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

// ---------------------------------------------------------------------------------------
// Huion/UC-Logic v1 pen, report 7: the in-range bit is inverted (hid-uclogic-params.c
// uclogic_params_pen_init_v1, UCLOGIC_PARAMS_PEN_INRANGE_INVERTED).
class HuionV1Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  const char* protocol() const override { return "huion-v1"; }
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (d.empty()) return malformed("empty report");
    if (d[0] != 0x07) return other("not a pen report");
    if (d.size() < 8) return malformed("v1 pen report shorter than 8 bytes");
    PenFrame f;
    const std::uint8_t s = d[1];
    f.in_range = (s & 0x40) == 0;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    out = f;
    return kPen;
  }

};

// Huion/Gaomon v2 vendor mode, report 8 on interface 0 (hid-bpf-uclogic doc/protocol_v2.md,
// hid-uclogic uclogic_params_pen_init_v2): X/Y 16 bits at 2/4 plus high bytes at 8/9
// ("fragmented hires"), tilt at 10/11 with Y flipped relative to firmware mode.
class HuionV2Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  const char* protocol() const override { return "huion-v2"; }
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (d.empty()) return malformed("empty report");
    if (d[0] != 0x08) return malformed("report ID is not the vendor report 8");
    if (d.size() < 8) return malformed("v2 report shorter than 8 bytes");
    const std::uint8_t s = d[1];
    if (s & 0x70) return other("pad, dial or touch-strip report");
    PenFrame f;
    f.in_range = s & 0x80;
    f.tip = s & 0x01;
    f.barrel = s & 0x02;
    f.barrel2 = s & 0x04;
    f.barrel3 = s & 0x08;
    f.x = le16(d, 2), f.y = le16(d, 4), f.pressure = le16(d, 6);
    if (d.size() >= 10) f.x |= std::int64_t(d[8]) << 16, f.y |= std::int64_t(d[9]) << 16;
    if (d.size() >= 12) f.tilt_x_deg = s8(d[10]), f.tilt_y_deg = -static_cast<double>(s8(d[11]));
    out = f;
    return kPen;
  }

};

// XP-Pen "UGEE v2" vendor mode, report 2 after the 02 b0 04 init (hid-uclogic-params.c
// uclogic_params_ugee_v2_init; OpenTabletDriver XP_PenReportParser).
class XpPenV2Parser final : public VendorParser {
 public:
  using VendorParser::VendorParser;
  const char* protocol() const override { return "xppen-v2"; }
  ReportResult parse(std::span<const std::uint8_t> d, PenFrame& out) override {
    if (d.empty()) return malformed("empty report");
    if (d[0] != 0x02) return other("not a pen report");
    if (d.size() < 10) return malformed("XP-Pen v2 report shorter than 10 bytes");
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

std::vector<std::string> protocol_names() {
  return {"generic", "wacom-bpt", "wacom-intuos", "wacom-graphire", "wacom-penpartner",
          "huion-v1", "huion-v2", "xppen-v2"};
}

std::unique_ptr<PenParser> make_pen_parser(const DeviceEntry* entry,
                                           std::span<const std::uint8_t> descriptor,
                                           bool has_descriptor, const std::string& forced,
                                           std::string& why) {
  std::unique_ptr<GenericParser> generic;
  if (has_descriptor) {
    auto desc = parse_descriptor(descriptor);
    if (!desc) {
      why = fmt::format("report descriptor: byte {}: {}", desc.error().position, desc.error().reason);
      if (forced.empty() || forced == "generic") return nullptr;
    } else {
      generic = std::make_unique<GenericParser>(std::move(*desc), entry);
    }
  }
  std::string protocol = forced;
  if (protocol.empty()) {
    if (generic && generic->usable()) return generic;
    if (entry && !entry->vendor_protocol.empty() && has_descriptor)
      protocol = entry->vendor_protocol;  // an opaque vendor descriptor: vendor mode
    else if (entry && entry->protocol != "generic")
      protocol = entry->protocol;
  }
  if (protocol == "generic") {
    if (generic && generic->usable()) return generic;
    why = has_descriptor ? "the report descriptor has no pen report" : "generic protocol needs a report descriptor";
    return nullptr;
  }
  const PenRanges r = table_ranges(entry, PenRanges{});
  if (protocol == "wacom-bpt") return std::make_unique<WacomBptParser>(r);
  if (protocol == "wacom-intuos") return std::make_unique<WacomIntuosParser>(r);
  if (protocol == "wacom-graphire") return std::make_unique<WacomGraphireParser>(r);
  if (protocol == "wacom-penpartner") return std::make_unique<WacomPenPartnerParser>(r);
  if (protocol == "huion-v1") return std::make_unique<HuionV1Parser>(r);
  if (protocol == "huion-v2") return std::make_unique<HuionV2Parser>(r);
  if (protocol == "xppen-v2") return std::make_unique<XpPenV2Parser>(r);
  if (protocol.empty())
    why = entry ? "the report descriptor has no pen report and the device table names no vendor protocol"
                : "no pen report in the descriptor and the device is not in the device table";
  else
    why = fmt::format("unknown protocol \"{}\"", protocol);
  return nullptr;
}

PenRanges resolve_ranges(const PenRanges& native, const DeviceEntry* entry,
                         const std::optional<PenRanges>& param_string) {
  PenRanges r = native;
  if (param_string) {
    r.x_min = r.y_min = 0;
    r.x_max = param_string->x_max, r.y_max = param_string->y_max;
    r.pressure_max = param_string->pressure_max;
    if (param_string->width_mm) r.width_mm = param_string->width_mm, r.height_mm = param_string->height_mm;
    r.source = param_string->source;
  }
  return table_ranges(entry, r);
}

std::optional<PenRanges> parse_uclogic_v1_params(std::span<const std::uint8_t> raw) {
  if (raw.size() < 12 || raw[1] != 0x03) return std::nullopt;
  PenRanges r;
  r.x_max = le16(raw, 2), r.y_max = le16(raw, 4), r.pressure_max = le16(raw, 8);
  const double lpi = le16(raw, 10);
  if (lpi > 0) r.width_mm = r.x_max / lpi * 25.4, r.height_mm = r.y_max / lpi * 25.4;
  r.source = "parameter string 100";
  if (!r.known()) return std::nullopt;
  return r;
}

std::optional<PenRanges> parse_uclogic_v2_params(std::span<const std::uint8_t> raw) {
  // Rejected when it is plain UTF-16 text (a tablet without the v2 block).
  if (raw.size() < 18 || raw[1] != 0x03) return std::nullopt;
  PenRanges r;
  r.x_max = raw[2] | (std::int64_t(raw[3]) << 8) | (std::int64_t(raw[4]) << 16);
  r.y_max = raw[5] | (std::int64_t(raw[6]) << 8) | (std::int64_t(raw[7]) << 16);
  r.pressure_max = le16(raw, 8);
  const double lpi = le16(raw, 10);
  if (lpi > 0) r.width_mm = r.x_max / lpi * 25.4, r.height_mm = r.y_max / lpi * 25.4;
  r.source = "parameter string 200";
  if (!r.known()) return std::nullopt;
  return r;
}

}  // namespace sketch::hid
