// The generic digitizer parser, driven by the report descriptor (HID Usage Tables ch. 16),
// with the device table's quirks for firmware that lies.
#include <algorithm>
#include <cmath>

#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

// Generic digitizer, driven by the report descriptor (HID Usage Tables ch. 16).
class GenericParser final : public PenParser {
 public:
  GenericParser(ReportDescriptor desc, const DeviceEntry* entry)
      : desc_(std::move(desc)), quirks_(entry ? entry->quirks : Quirks{}) {
    pens_ = find_pen_reports(desc_);
    data_offset_ = desc_.uses_report_ids ? 1 : 0;
    auto listed = [](const std::vector<int>& ids, int id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };
    for (const auto& p : pens_) {
      // A learned polarity starts inverted and is settled by the first report with the tip
      // down (the pen is then in range, whatever the bit says).
      const bool learned = listed(quirks_.in_range_polarity_learned_reports, p.report_id);
      inverted_.push_back(learned || quirks_.in_range_inverted || listed(quirks_.in_range_inverted_reports, p.report_id));
      unsettled_.push_back(learned);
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
    if (p.in_range) {
      const bool range_bit = bit(p.in_range);
      if (unsettled_[k] && p.tip && bit(p.tip)) inverted_[k] = !range_bit, unsettled_[k] = false;
      fr.in_range = range_bit != inverted_[k];
    } else if (p.sense) {
      fr.in_range = bit(p.sense);
    } else {
      fr.in_range = true;  // mouse-mode pens report only while in proximity
    }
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
  std::vector<bool> inverted_, unsettled_;
  std::size_t data_offset_ = 0;
};

}  // namespace

std::unique_ptr<PenParser> make_generic(ReportDescriptor descriptor, const DeviceEntry* entry) {
  auto p = std::make_unique<GenericParser>(std::move(descriptor), entry);
  if (!p->usable()) return nullptr;
  return p;
}

}  // namespace sketch::hid::parsers
