// The generic digitizer parser, driven by the report descriptor (HID Usage Tables ch. 16),
// with the device table's quirks for firmware that lies.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

// The pen fields the parser reads, in one order: each report's values are extracted into
// an array indexed by these.
enum Slot { kX, kY, kPressure, kInRange, kSense, kTip, kButton1, kBarrel, kButton2, kSecondaryBarrel, kButton3,
            kEraser, kInvert, kSecondaryTip, kXTilt, kYTilt, kSerial, kSerialHi, kToolType, kZ, kSlots };

// A field compiled for extraction: a 64-bit little-endian read at `byte`, a shift and a
// mask (fields are at most 32 bits, so shift + size <= 39 bits fit the read).
struct Compiled {
  std::uint32_t byte = 0;
  std::uint8_t shift = 0, bits = 0;
  bool is_signed = false;
  std::uint64_t mask = 0;  // 0: the report has no such field (value 0)
};

// Generic digitizer, driven by the report descriptor (HID Usage Tables ch. 16).
class GenericParser final : public PenParser {
 public:
  GenericParser(ReportDescriptor desc, const DeviceEntry* entry)
      : desc_(std::move(desc)), quirks_(entry ? entry->quirks : Quirks{}) {
    pens_ = find_pen_reports(desc_);
    pads_ = find_pad_reports(desc_);
    data_offset_ = desc_.uses_report_ids ? 1 : 0;
    auto listed = [](const std::vector<int>& ids, int id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };
    for (const auto& p : pens_) {
      // A learned polarity starts inverted and is settled by the first report with the tip
      // down (the pen is then in range, whatever the bit says).
      const bool learned = listed(quirks_.in_range_polarity_learned_reports, p.report_id);
      inverted_.push_back(learned || quirks_.in_range_inverted || listed(quirks_.in_range_inverted_reports, p.report_id));
      unsettled_.push_back(learned);
      compile(p);
    }
  }

  bool usable() const { return !pens_.empty(); }
  void set_from_table() { from_table_ = true; }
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
      if (desc_.uses_report_ids && !desc_.report(id))
        return from_table_ ? other("not the pen's report") : malformed("report ID not in the descriptor");
      for (const PadFields& pad : pads_)
        if (pad.report_id == id) return pad_report(pad, report);
      return other("not a pen report");
    }
    const PenReport& pr = reports_[k];
    // Every field lies within the report (else it is malformed): one unaligned load per
    // field where 8 bytes remain from its first byte, bytes one by one near the end.
    if (report.size() < pr.need_bytes) return malformed("report shorter than its descriptor says");
    const std::uint8_t* data = report.data();
    const std::size_t size = report.size();
    std::int64_t v[kSlots];
    for (int f = 0; f < kSlots; ++f) {
      const Compiled& c = pr.fields[f];
      std::uint64_t w = 0;
      if (c.byte + 8 <= size) {
        std::memcpy(&w, data + c.byte, sizeof w);
      } else {
        for (std::size_t i = c.byte; i < size && i < c.byte + 8; ++i) w |= std::uint64_t(data[i]) << (8 * (i - c.byte));
      }
      const std::uint64_t raw = (w >> c.shift) & c.mask;
      v[f] = c.is_signed && ((raw >> (c.bits - 1)) & 1) ? static_cast<std::int64_t>(raw) - (std::int64_t(1) << c.bits)
                                                        : static_cast<std::int64_t>(raw);
    }
    return frame(k, v, out);
  }

 private:
  struct PenReport {
    Compiled fields[kSlots];
    std::size_t need_bytes = 0;  // the report's length that holds every field
    // Tilt in degrees, unit 0x14 (English rotation): the logical range mapped onto the
    // physical one, times 10^exponent; firmware without the unit (Huion, XP-Pen) sends
    // degrees directly.
    struct Tilt {
      bool mapped = false;
      std::int64_t logical_min = 0;
      double logical_span = 1, physical_min = 0, physical_span = 0, scale = 1;
      double degrees(std::int64_t v) const {
        if (!mapped) return static_cast<double>(v);
        const double t = static_cast<double>(v - logical_min) / logical_span;
        return (physical_min + t * physical_span) * scale;
      }
    } tilt[2];
  };

  static const Field* field_of(const PenFields& p, int slot) {
    const Field* const all[kSlots] = {p.x,      p.y,      p.pressure, p.in_range,         p.sense,   p.tip,
                                      p.button1, p.barrel, p.button2, p.secondary_barrel, p.button3, p.eraser,
                                      p.invert,  p.secondary_tip, p.x_tilt, p.y_tilt, p.serial, p.serial_hi,
                                      p.tool_type, p.z};
    return all[slot];
  }

  void compile(const PenFields& p) {
    PenReport r;
    for (int f = 0; f < kSlots; ++f) {
      const Field* fd = field_of(p, f);
      if (!fd || fd->bit_size == 0 || fd->bit_size > 32) continue;  // extract() gives nothing for these either
      const std::size_t first_bit = data_offset_ * 8 + fd->bit_offset;
      Compiled& c = r.fields[f];
      c.byte = static_cast<std::uint32_t>(first_bit / 8);
      c.shift = static_cast<std::uint8_t>(first_bit % 8);
      c.bits = static_cast<std::uint8_t>(fd->bit_size);
      c.is_signed = fd->is_signed;
      c.mask = (std::uint64_t(1) << fd->bit_size) - 1;
      r.need_bytes = std::max(r.need_bytes, (first_bit + fd->bit_size + 7) / 8);
    }
    for (int axis = 0; axis < 2; ++axis) {
      const Field* t = axis == 0 ? p.x_tilt : p.y_tilt;
      if (t && t->unit == 0x14 && t->logical_max > t->logical_min) {
        auto& m = r.tilt[axis];
        m.mapped = true;
        m.logical_min = t->logical_min;
        m.logical_span = static_cast<double>(t->logical_max - t->logical_min);
        m.physical_min = static_cast<double>(t->physical_min);
        m.physical_span = static_cast<double>(t->physical_max - t->physical_min);
        m.scale = std::pow(10.0, t->unit_exponent);
      }
    }
    reports_.push_back(r);
  }

  ReportResult frame(std::size_t k, const std::int64_t (&v)[kSlots], PenFrame& out) {
    const PenFields& p = pens_[k];
    const PenReport& pr = reports_[k];
    PenFrame fr;
    fr.x = v[kX] - p.x->logical_min;
    fr.y = v[kY] - p.y->logical_min;
    fr.pressure = p.pressure ? std::max<std::int64_t>(0, v[kPressure]) : 0;
    bool range_bit = true;  // mouse-mode pens report only while in proximity
    if (p.in_range) {
      range_bit = v[kInRange] != 0;
      if (unsettled_[k] && p.tip && v[kTip] != 0) inverted_[k] = !range_bit, unsettled_[k] = false;
      range_bit = range_bit != static_cast<bool>(inverted_[k]);
    } else if (p.sense) {
      range_bit = v[kSense] != 0;
    }
    bool tip = p.tip ? v[kTip] != 0 : p.button1 ? v[kButton1] != 0 : false;
    fr.has_tip_bit = p.tip || p.button1;
    bool eraser = v[kEraser] != 0, invert = v[kInvert] != 0;
    if (quirks_.drop_false_releases && false_release(tip, v[kBarrel] != 0, eraser, range_bit))
      return other("a report the firmware adds around the second button (dropped)");
    fr.barrel = v[kBarrel] != 0 || (!p.tip && v[kButton2] != 0);
    fr.barrel2 = v[kSecondaryBarrel] != 0 || (!p.tip && v[kButton3] != 0);
    const bool secondary_tip = v[kSecondaryTip] != 0;
    if (quirks_.eraser_is_button2) fr.barrel2 = fr.barrel2 || eraser, eraser = false;
    if (quirks_.secondary_tip_is_button2) fr.barrel2 = fr.barrel2 || secondary_tip;
    if (quirks_.invert_at_entry_is_eraser) {
      if (!range_bit) {
        entered_ = true, eraser_mode_ = false;
      } else {
        if (entered_ && (invert || eraser)) eraser_mode_ = true;
        if (!eraser_mode_) fr.barrel3 = invert, invert = false, entered_ = false;
      }
    }
    if (quirks_.invert_is_button3) fr.barrel3 = invert, invert = false;
    // As hid-input reads a pen (the HID digitizer tables): Invert is the eraser end in
    // range, Eraser the eraser end touching (with or without Tip Switch), and any of
    // In Range, Tip Switch, Invert and Eraser keeps the tool in proximity — a report with
    // the tip down is in range whatever In Range says (GXTP's controller clears it).
    // Where we differ from hid-input: Eraser with no pressure at all is not contact —
    // Huion's and XP-Pen's firmware modes send their pens' second button as Eraser while
    // hovering, and no eraser end touches with zero pressure.
    fr.eraser = eraser || invert;
    fr.tip = tip || (eraser && (!p.pressure || fr.pressure > 0));
    fr.in_range = range_bit || tip || eraser || invert;
    if (quirks_.coil_height_mm > 0) {
      correct_coil(fr.x, *p.x, pr.tilt[0].degrees(v[kXTilt]), p.x_tilt != nullptr);
      correct_coil(fr.y, *p.y, pr.tilt[1].degrees(v[kYTilt]), p.y_tilt != nullptr);
    }
    fr.tilt_x_deg = p.x_tilt ? pr.tilt[0].degrees(v[kXTilt]) : 0;
    fr.tilt_y_deg = (p.y_tilt ? pr.tilt[1].degrees(v[kYTilt]) : 0) * (quirks_.tilt_y_inverted ? -1 : 1);
    fr.serial = static_cast<std::uint64_t>(v[kSerial] & 0xffffffff) | (static_cast<std::uint64_t>(v[kSerialHi] & 0xffffffff) << 32);
    fr.tool_type = static_cast<std::uint32_t>(v[kToolType]);
    if (p.z && p.z->logical_max > p.z->logical_min && fr.in_range) {
      fr.distance_max = static_cast<std::int32_t>(std::min<std::int64_t>(p.z->logical_max - p.z->logical_min, INT32_MAX));
      fr.distance = static_cast<std::int32_t>(std::clamp<std::int64_t>(p.z->logical_max - v[kZ], 0, fr.distance_max));
    }
    out = fr;
    return kPen;
  }

  // XP-Pen Artist 24 (drop_false_releases): true for a report that is not the pen's. An
  // out of range while the tip was down is the firmware's around the second button, and
  // so is a report where the tip and Eraser (the second button) change together.
  bool false_release(bool tip, bool barrel, bool eraser, bool in_range) {
    const unsigned state = (tip ? 1u : 0u) | (barrel ? 2u : 0u) | (eraser ? 4u : 0u) | (in_range ? 8u : 0u);
    if (state == prev_state_) return false;
    if (!in_range) return (prev_state_ & 1u) != 0;
    const unsigned changed = state ^ prev_state_;
    prev_state_ = state;
    return (changed & 5u) == 5u;
  }

  // The coil above the tip (coil_height_mm): a pen tilted by t reports its position moved
  // by h·sin t along the axis, h in the axis's logical units; the offset is rounded as
  // the kernel's tables are, and the position stays within the axis.
  void correct_coil(std::int64_t& pos, const Field& axis, double tilt_deg, bool has_tilt) const {
    const double extent = axis.physical_extent_mm().value_or(0);
    if (!has_tilt || !(extent > 0) || tilt_deg == 0) return;
    const double span = static_cast<double>(axis.logical_max - axis.logical_min);
    const double h = quirks_.coil_height_mm / extent * span;
    const auto offset = static_cast<std::int64_t>(std::nearbyint(h * std::sin(tilt_deg * M_PI / 180)));
    pos = std::clamp<std::int64_t>(pos - offset, 0, axis.logical_max - axis.logical_min);
  }

  // A pad report: its buttons as a bitmap, its ring's position (−1 while no finger is on
  // it, as TouchRingStatus says), its strip's (0 means the finger left, as on Wacom's
  // strips).
  ReportResult pad_report(const PadFields& pad, std::span<const std::uint8_t> report) {
    pad_ = {};
    const std::size_t off = data_offset_;
    std::optional<std::int64_t> ring, status, strip, strip2;
    bool whole = true;
    auto read = [&](const Field* f, std::optional<std::int64_t>& v) {
      if (f) v = f->extract(report, off), whole = whole && v.has_value();
    };
    read(pad.ring, ring), read(pad.ring_status, status), read(pad.strip, strip), read(pad.strip2, strip2);
    for (std::size_t b = 0; b < pad.buttons.size() && whole; ++b) {
      std::optional<std::int64_t> v;
      read(pad.buttons[b], v);
      if (v && *v) pad_.buttons |= 1u << b;
    }
    if (!whole) return malformed("pad report shorter than its descriptor says");
    pad_.has_buttons = !pad.buttons.empty();
    if (ring) {
      const Field& f = *pad.ring;
      const bool on = status ? *status != 0 : true;
      pad_.strip = 0, pad_.strip_kind = PadControl::ring;
      pad_.strip_max = static_cast<std::int32_t>(f.logical_max - f.logical_min);
      const bool valid = on && *ring >= f.logical_min && *ring <= f.logical_max;
      // Wacom's TouchRing is turned as hid-wacom turns it; a Dial among the function
      // keys is reported as it is, as hid-input does.
      pad_.strip_value = !valid                ? -1
                         : f.usage == 0xff0d0138 ? wacom_ring_position(*ring, f.logical_min, f.logical_max, quirks_)
                                                 : static_cast<std::int32_t>(*ring - f.logical_min);
    } else if (strip) {
      const std::int64_t v = *strip;
      pad_.strip = 0, pad_.strip_kind = PadControl::strip;
      pad_.strip_max = static_cast<std::int32_t>(std::clamp<std::int64_t>(pad.strip->logical_max, 0, INT32_MAX));
      pad_.strip_value = v > 0 && v <= pad_.strip_max ? static_cast<std::int32_t>(v) : -1;
      if (strip2) {  // the second strip, of the same range (Wacom's pads have two alike)
        pad_.strip2 = 1;
        pad_.strip2_value = *strip2 > 0 && *strip2 <= pad_.strip_max ? static_cast<std::int32_t>(*strip2) : -1;
      }
    }
    return {ReportKind::pad, ""};
  }

  ReportDescriptor desc_;
  Quirks quirks_;
  std::vector<PenFields> pens_;
  std::vector<PadFields> pads_;
  std::vector<PenReport> reports_;  // pens_[k] compiled
  std::vector<std::uint8_t> inverted_, unsettled_;
  std::size_t data_offset_ = 0;
  bool from_table_ = false;                          // the table's pen_descriptor
  unsigned prev_state_ = 0;                          // drop_false_releases
  bool entered_ = true, eraser_mode_ = false;        // invert_at_entry_is_eraser
};

}  // namespace

std::unique_ptr<PenParser> make_generic(ReportDescriptor descriptor, const DeviceEntry* entry) {
  auto p = std::make_unique<GenericParser>(std::move(descriptor), entry);
  if (!p->usable()) return nullptr;
  return p;
}

std::unique_ptr<PenParser> make_generic_from_table(ReportDescriptor descriptor, const DeviceEntry* entry) {
  auto p = std::make_unique<GenericParser>(std::move(descriptor), entry);
  if (!p->usable()) return nullptr;
  p->set_from_table();
  return p;
}

}  // namespace sketch::hid::parsers
