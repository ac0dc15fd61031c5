// The pad as the firmware emulates it: before a vendor driver switches it to its own
// reports (or where none does), a tablet's buttons, dials and rollers arrive on a
// keyboard, a mouse or a bare button interface of its own — XP-Pen's Deco and Star
// (Ctrl+S, B, …; the dial as Ctrl+'−' and Ctrl+'='), Huion's older tablets, 10moons,
// UGTizer (a Button-page bitmap with the roller on two of its bits), UC-Logic's key
// bitmap (F1–F24 on report 5, as the kernel's hid-uclogic rewrites its descriptor). Read
// from the interface's report descriptor: keyboard keys (modifier bits, key bitmaps, key
// arrays), Button-page bits, the wheel (Generic Desktop 0x38) and horizontal pan
// (Consumer AC Pan 0x238) as dials. Mouse motion is not the pad's and is ignored.
#include <algorithm>

#include "parsers/families.hpp"

namespace sketch::hid::parsers {

namespace {

constexpr std::uint16_t kKeyboardPage = 0x07, kButtonPage = 0x09;
constexpr std::uint32_t kWheel = usage(0x01, 0x38), kAcPan = usage(0x0c, 0x238);

// The frame fields of one input report.
struct FrameReport {
  std::uint8_t id = 0;
  std::vector<const Field*> key_bits, key_arrays, buttons;
  const Field *wheel = nullptr, *pan = nullptr;
  std::size_t need_bytes = 0;  // the report's length by its descriptor, ID included
};

class FrameParser final : public PenParser {
 public:
  FrameParser(ReportDescriptor desc, const DeviceEntry* entry) : desc_(std::move(desc)) {
    if (entry) encoder_ = entry->quirks.pad_encoder_buttons;
    data_offset_ = desc_.uses_report_ids ? 1 : 0;
    std::vector<std::uint8_t> pens;
    for (const PenFields& p : find_pen_reports(desc_)) pens.push_back(p.report_id);
    for (const ReportInfo& r : desc_.reports) {
      if (r.type != ReportType::input || std::find(pens.begin(), pens.end(), r.id) != pens.end()) continue;
      FrameReport fr;
      fr.id = r.id;
      fr.need_bytes = (r.size_bits + 7) / 8 + data_offset_;
      for (const Field& f : desc_.fields) {
        if (f.report_id != r.id || f.type != ReportType::input || f.constant || f.bit_size == 0 || f.bit_size > 32)
          continue;
        const std::uint16_t page = f.usage >> 16;
        // A digitizer's own buttons (a pen's barrel) are the pen's, never the pad's.
        if ((f.application >> 16) == 0x0d) continue;
        if (page == kKeyboardPage && f.variable && f.bit_size == 1) fr.key_bits.push_back(&f);
        else if (page == kKeyboardPage && !f.variable) fr.key_arrays.push_back(&f);
        else if (page == kButtonPage && f.variable && f.bit_size == 1) fr.buttons.push_back(&f);
        else if (f.usage == kWheel && f.relative) fr.wheel = &f;
        else if (f.usage == kAcPan && f.relative) fr.pan = &f;
      }
      if (!fr.key_bits.empty() || !fr.key_arrays.empty() || !fr.buttons.empty() || fr.wheel || fr.pan)
        reports_.push_back(std::move(fr));
    }
  }

  bool usable() const { return !reports_.empty(); }
  const char* protocol() const override { return "frame"; }
  PenRanges native_ranges() const override { return {}; }

  ReportResult parse(std::span<const std::uint8_t> report, PenFrame&) override {
    if (report.empty()) return malformed("empty report");
    const std::uint8_t id = desc_.uses_report_ids ? report[0] : 0;
    const auto it = std::find_if(reports_.begin(), reports_.end(), [&](const FrameReport& r) { return r.id == id; });
    if (it == reports_.end()) return other("not a pad report");
    const FrameReport& r = *it;
    if (report.size() < r.need_bytes) return malformed("pad report shorter than its descriptor says");
    pad_ = {};
    auto value = [&](const Field* f) { return f->extract(report, data_offset_).value_or(0); };
    if (!r.key_bits.empty() || !r.key_arrays.empty()) {
      pad_.has_keys = true;
      auto add = [&](std::uint32_t key) {
        if (key == 0 || pad_.key_count >= pad_.keys.size()) return;
        if (std::find(pad_.keys.begin(), pad_.keys.begin() + pad_.key_count, key) != pad_.keys.begin() + pad_.key_count)
          return;
        pad_.keys[pad_.key_count++] = static_cast<std::uint16_t>(key);
      };
      for (const Field* f : r.key_bits)
        if (value(f)) add(f->usage & 0xffff);
      for (const Field* f : r.key_arrays) {
        // An array slot holds an index into its usages; 0 is "no key" (and 1–3 the
        // keyboard's error codes: rollover, POST fail, undefined).
        const std::int64_t v = value(f);
        const std::uint32_t key = (f->usage & 0xffff) + static_cast<std::uint32_t>(v - f->logical_min);
        if (v >= f->logical_min && v <= f->logical_max && key > 3) add(key);
      }
      std::sort(pad_.keys.begin(), pad_.keys.begin() + pad_.key_count);
    }
    if (!r.buttons.empty()) {
      pad_.has_buttons = true;
      for (const Field* f : r.buttons) {
        const int k = static_cast<int>(f->usage & 0xffff) - 1;  // the Button page counts from 1
        if (k >= 0 && k < 32 && value(f)) pad_.buttons |= 1u << k;
      }
      roller();
    }
    if (r.wheel)
      if (const std::int64_t v = value(r.wheel)) pad_.dial = 0, pad_.dial_steps = static_cast<std::int32_t>(v);
    if (r.pan)
      if (const std::int64_t v = value(r.pan)) pad_.dial2 = 1, pad_.dial2_steps = static_cast<std::int32_t>(v);
    return {ReportKind::pad, ""};
  }

 private:
  // Two of the buttons are a roller's quadrature (Gray code): 00 → 01 → 11 → 10 → 00 is a
  // detent one way, the reverse the other. Taken out of the buttons; a detent is a step
  // of dial 0 once the roller is back at rest (00), its sign the way most of the
  // transitions since went.
  void roller() {
    if (encoder_.size() != 2) return;
    const auto bit = [&](int k) -> unsigned { return k >= 0 && k < 32 ? (pad_.buttons >> k) & 1u : 0u; };
    const unsigned state = bit(encoder_[1]) << 1 | bit(encoder_[0]);
    for (int k : encoder_)
      if (k >= 0 && k < 32) pad_.buttons &= ~(1u << k);
    static constexpr int kOrder[4] = {0, 1, 3, 2};  // state → position on the Gray cycle
    const int from = kOrder[roller_state_], to = kOrder[state];
    const int d = (to - from + 4) % 4;
    if (d == 1) ++roller_quarters_;
    if (d == 3) --roller_quarters_;
    roller_state_ = state;
    if (state == 0 && roller_quarters_ != 0) {
      pad_.dial = 0, pad_.dial_steps = roller_quarters_ > 0 ? 1 : -1;
      roller_quarters_ = 0;
    }
  }

  ReportDescriptor desc_;
  std::size_t data_offset_ = 0;
  std::vector<FrameReport> reports_;
  std::vector<int> encoder_;
  unsigned roller_state_ = 0;
  int roller_quarters_ = 0;
};

}  // namespace

std::unique_ptr<PenParser> make_frame(ReportDescriptor descriptor, const DeviceEntry* entry) {
  auto p = std::make_unique<FrameParser>(std::move(descriptor), entry);
  if (!p->usable()) return nullptr;
  return p;
}

}  // namespace sketch::hid::parsers
