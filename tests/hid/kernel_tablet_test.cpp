// The pen as the kernel reads it: the report sequences of the kernel's own tablet tests
// (tools/testing/selftests/hid/tests/test_tablet.py and test_wacom_generic.py, from
// hid-tools), run through our decoder, and what we emit compared with what those tests
// require of Linux's evdev stream.
//
// test_tablet.py walks a pen through the states of Microsoft's pen state machine (out of
// range, hovering, touching, hovering with the eraser end, erasing; with and without a
// barrel button) on 15 real descriptors, sends one report per step, and checks after each
// report that BTN_TOUCH, the tool (BTN_TOOL_PEN / BTN_TOOL_RUBBER) and the tested button
// are what the step says, X and Y are the pen's, and each change is a legal transition.
// Several devices have their own firmware habits, which the test reproduces (and which the
// kernel fixes with HID-BPF programs); the device table's quirks are our fixes for them.
// The same sequences are built here — the Pen, its move_to/event per device, the
// transition tables — and each report is encoded from the device's descriptor by
// tests/support/hid_encoder.hpp, a descriptor walk written apart from the decoder's.
//
// Mapping of our events to evdev's: a stroke open is BTN_TOUCH, a sample's tool is the
// BTN_TOOL_*, no proximity is no tool, buttons bit 0/1/2 are BTN_STYLUS/2/3, X and Y are
// the sample's position times the descriptor's logical range. A tool change within
// proximity (our kToolChange sample, after the old tool's stroke ended) is two evdev
// frames: the old tool released, then the new one.
//
// Where we differ on purpose, the difference is listed in kChosenDifferences with its
// reason (and docs/hid.md says the same); any other difference fails, and so does a listed
// one that no longer occurs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hid/decode.hpp"
#include "hid/trace.hpp"
#include "support/hid_encoder.hpp"
#include "support/report_feeder.hpp"

using namespace sketch;
namespace enc = sketch::test::hidenc;

namespace {

// ---------------------------------------------------------------------------------------
// The states (test_tablet.py's PenState): BTN_TOUCH, the tool, the tested button.

enum class ToolKind { none, pen, rubber };

struct State {
  bool touch = false;
  ToolKind tool = ToolKind::none;
  bool button = false;
  bool operator==(const State&) const = default;
};

constexpr State kOut{false, ToolKind::none, false};
constexpr State kInRange{false, ToolKind::pen, false};
constexpr State kInRangeButton{false, ToolKind::pen, true};
constexpr State kContact{true, ToolKind::pen, false};
constexpr State kContactButton{true, ToolKind::pen, true};
constexpr State kHoverErase{false, ToolKind::rubber, false};
constexpr State kHoverEraseButton{false, ToolKind::rubber, true};
constexpr State kErasing{true, ToolKind::rubber, false};
constexpr State kErasingButton{true, ToolKind::rubber, true};

std::string name(const State& s) {
  if (s == kOut) return "out-of-range";
  if (s == kInRange) return "in-range";
  if (s == kInRangeButton) return "in-range+button";
  if (s == kContact) return "in-contact";
  if (s == kContactButton) return "in-contact+button";
  if (s == kHoverErase) return "hover-erasing";
  if (s == kHoverEraseButton) return "hover-erasing+button";
  if (s == kErasing) return "erasing";
  if (s == kErasingButton) return "erasing+button";
  return fmt::format("touch={} tool={} button={}", s.touch, static_cast<int>(s.tool), s.button);
}

// PenState.valid_transitions (strict) and historically_tolerated_transitions.
std::vector<State> valid_from(const State& s, bool tolerated) {
  std::vector<State> v;
  if (s == kOut) v = {kOut, kInRange, kInRangeButton, kHoverErase, kContact, kContactButton, kErasing};
  if (s == kInRange) v = {kInRange, kInRangeButton, kOut, kContact};
  if (s == kContact) v = {kContact, kContactButton, kInRange};
  if (s == kHoverErase) v = {kHoverErase, kOut, kErasing};
  if (s == kErasing) v = {kErasing, kHoverErase};
  if (s == kInRangeButton) v = {kInRangeButton, kInRange, kOut, kContactButton};
  if (s == kContactButton) v = {kContactButton, kContact, kInRangeButton};
  if (tolerated && (s == kContact || s == kErasing || s == kContactButton)) v.push_back(kOut);
  return v;
}

using StateList = std::vector<State>;
using Named = std::vector<std::pair<std::string, StateList>>;

const Named kLegal = {
    {"in-range", {kInRange}},
    {"in-range -> out-of-range", {kInRange, kOut}},
    {"in-range -> touch", {kInRange, kContact}},
    {"in-range -> touch -> release", {kInRange, kContact, kInRange}},
    {"in-range -> touch -> release -> out-of-range", {kInRange, kContact, kInRange, kOut}},
};
const Named kLegalWithInvert = {
    {"hover-erasing", {kHoverErase}},
    {"hover-erasing -> out-of-range", {kHoverErase, kOut}},
    {"hover-erasing -> erase", {kHoverErase, kErasing}},
    {"hover-erasing -> erase -> release", {kHoverErase, kErasing, kHoverErase}},
    {"hover-erasing -> erase -> release -> out-of-range", {kHoverErase, kErasing, kHoverErase, kOut}},
    {"hover-erasing -> in-range", {kHoverErase, kInRange}},
    {"in-range -> hover-erasing", {kInRange, kHoverErase}},
};
const Named kLegalWithButton = {
    {"hover-button", {kInRangeButton}},
    {"hover-button -> out-of-range", {kInRangeButton, kOut}},
    {"in-range -> button-press", {kInRange, kInRangeButton}},
    {"in-range -> button-press -> button-release", {kInRange, kInRangeButton, kInRange}},
    {"in-range -> touch -> button-press -> button-release", {kInRange, kContact, kContactButton, kContact}},
    {"in-range -> touch -> button-press -> release -> button-release",
     {kInRange, kContact, kContactButton, kInRangeButton, kInRange}},
    {"in-range -> button-press -> touch -> release -> button-release",
     {kInRange, kInRangeButton, kContactButton, kInRangeButton, kInRange}},
    {"in-range -> button-press -> touch -> button-release -> release",
     {kInRange, kInRangeButton, kContactButton, kContact, kInRange}},
};
const Named kTolerated = {
    {"direct-in-contact", {kContact}},
    {"direct-in-contact -> out-of-range", {kContact, kOut}},
};
const Named kToleratedWithInvert = {
    {"direct-erase", {kErasing}},
    {"direct-erase -> out-of-range", {kErasing, kOut}},
};
const Named kBroken = {
    {"in-range -> touch -> erase -> hover-erase", {kInRange, kContact, kErasing, kHoverErase}},
    {"in-range -> erase -> hover-erase", {kInRange, kErasing, kHoverErase}},
    {"hover-erase -> erase -> touch -> in-range", {kHoverErase, kErasing, kContact, kInRange}},
    {"hover-erase -> touch -> in-range", {kHoverErase, kContact, kInRange}},
    {"touch -> erase -> touch -> erase", {kContact, kErasing, kContact, kErasing}},
};

enum class Button { none, primary, secondary, third };

std::uint32_t button_bit(Button b) {
  return b == Button::primary ? 1u : b == Button::secondary ? 2u : b == Button::third ? 4u : 0u;
}

// ---------------------------------------------------------------------------------------
// The pen (test_tablet.py's Pen): its values, by the usage each one fills.

struct Pen {
  std::int64_t x = 0, y = 0;
  bool tipswitch = false;
  std::int64_t tippressure = 15, azimuth = 0;
  bool inrange = false;
  std::int64_t width = 10, height = 10;
  bool barrelswitch = false, secondarybarrelswitch = false, invert = false, eraser = false;
  bool secondarytipswitch = false;
  std::int64_t xtilt = 1, ytilt = 1, twist = 1;
  std::optional<State> current;

  struct Saved {
    std::int64_t x, y, tippressure, azimuth, width, height, twist, xtilt, ytilt;
  };
  std::optional<Saved> old;
  void backup() { old = Saved{x, y, tippressure, azimuth, width, height, twist, xtilt, ytilt}; }
  void restore() {
    if (!old) return;
    x = old->x, y = old->y, tippressure = old->tippressure, azimuth = old->azimuth, width = old->width;
    height = old->height, twist = old->twist, xtilt = old->xtilt, ytilt = old->ytilt;
  }

  // hid-tools matches each field's usage name to an attribute, 0 where there is none.
  std::int64_t value(std::uint32_t usage) const {
    switch (usage) {
      case 0x010030: return x;
      case 0x010031: return y;
      case 0x0d0042: return tipswitch;
      case 0x0d0030: return tippressure;
      case 0x0d003f: return azimuth;
      case 0x0d0032: return inrange;
      case 0x0d0048: return width;
      case 0x0d0049: return height;
      case 0x0d0044: return barrelswitch;
      case 0x0d005a: return secondarybarrelswitch;
      case 0x0d003c: return invert;
      case 0x0d0045: return eraser;
      case 0x0d0043: return secondarytipswitch;
      case 0x0d003d: return xtilt;
      case 0x0d003e: return ytilt;
      case 0x0d0041: return twist;
      default: return 0;
    }
  }
};

// ---------------------------------------------------------------------------------------
// The devices of test_tablet.py, each with the firmware habits its test reproduces.

enum class Kind { generic, gxtp, artist_pro16_gen2, artist24, kamvas_pro19 };

struct DeviceSpec {
  const char* file;  // tests/data/kernel-tablets/<file>.hid.txt
  Kind kind;
  std::uint32_t application;  // the pen report's application collection ("Pen"; "Stylus")
};

const std::vector<DeviceSpec> kDevices = {
    {"nexio_1870_0100", Kind::generic, 0x0d0002},
    {"nexio_1870_010d", Kind::generic, 0x0d0002},
    {"nexio_1870_0119", Kind::generic, 0x0d0002},
    {"atmel_03eb_840b", Kind::generic, 0x0d0002},
    {"n_trig_1b96_0c01", Kind::generic, 0x0d0002},
    {"n_trig_1b96_0c03", Kind::generic, 0x0d0002},
    {"n_trig_1b96_0f00", Kind::generic, 0x0d0002},
    {"n_trig_1b96_0f04", Kind::generic, 0x0d0002},
    {"n_trig_1b96_1000", Kind::generic, 0x0d0002},
    {"GXTP_27c6_0113", Kind::gxtp, 0x0d0002},
    {"Elan_04f3_2A49", Kind::generic, 0x0d0002},
    {"Goodix_27c6_0e00", Kind::generic, 0x0d0002},
    {"XPPen_ArtistPro16Gen2_28bd_095b", Kind::artist_pro16_gen2, 0x0d0002},
    {"XPPen_Artist24_28bd_093a", Kind::artist24, 0x0d0002},
    {"Huion_Kamvas_Pro_19_256c_006b", Kind::kamvas_pro19, 0x0d0020},
};

std::filesystem::path data_dir() { return std::filesystem::path(SKETCH_SOURCE_DIR) / "tests/data/kernel-tablets"; }

hid::TraceDevice load(const std::string& file) {
  const auto t = hid::read_trace_file((data_dir() / (file + ".hid.txt")).string());
  if (!t || t->devices.empty()) throw std::runtime_error(file + ": does not read");
  return t->devices.front();
}

// One device under test: its pen report and what its test does to a pen.
class Device {
 public:
  Device(const DeviceSpec& spec) : spec_(spec), desc_(load(spec.file)) {
    reports_ = enc::input_reports(desc_.descriptor);
    report_ = enc::find_report(reports_, spec.application);
    if (!report_) throw std::runtime_error(std::string(spec.file) + ": no pen report");
    for (const auto& f : report_->fields) {
      if (f.usage == 0x0d0044) fields_.insert("Barrel Switch");
      if (f.usage == 0x0d005a) fields_.insert("Secondary Barrel Switch");
      if (f.usage == 0x0d003c) fields_.insert("Invert");
      if (f.usage == 0x010030) x_ = &f;
      if (f.usage == 0x010031) y_ = &f;
    }
    // The test's own additions: the button the firmware sends under another usage.
    if (spec.kind == Kind::artist_pro16_gen2 || spec.kind == Kind::artist24) fields_.insert("Secondary Barrel Switch");
    if (spec.kind == Kind::kamvas_pro19) fields_.insert("Secondary Barrel Switch"), fields_.insert("Third Barrel Switch");
  }

  const hid::TraceDevice& description() const { return desc_; }
  bool has(const std::string& field) const { return fields_.count(field) > 0; }
  const enc::Field& x_field() const { return *x_; }
  const enc::Field& y_field() const { return *y_; }
  const char* file() const { return spec_.file; }

  void move_to(Pen& p, const State& s, Button b) {
    switch (spec_.kind) {
      case Kind::artist_pro16_gen2: return move_xppen(p, s, b, true);
      case Kind::artist24: return move_xppen(p, s, b, false);
      case Kind::kamvas_pro19: return move_kamvas(p, s, b);
      default: return move_generic(p, s, b);
    }
  }

  // The reports one step sends (PenDigitizer.event and its overrides).
  std::vector<std::vector<std::uint8_t>> event(const Pen& p, Button b) {
    switch (spec_.kind) {
      case Kind::gxtp: return event_gxtp(p);
      case Kind::artist_pro16_gen2: return event_pro16(p);
      case Kind::artist24: return event_artist24(p, b);
      case Kind::kamvas_pro19: return event_kamvas(p, b);
      default: return {report(p)};
    }
  }

 private:
  std::vector<std::uint8_t> report(const Pen& p) const {
    auto r = enc::encode(*report_, [&](std::uint32_t u) { return p.value(u); });
    if (spec_.kind == Kind::kamvas_pro19 && !r.empty() && r[0] == 0x0a) {
      r[1] &= 0xdf;                  // the second Eraser usage (bit 5) is null
      if (r[1] & 0x40) r[1] |= 0x80;  // the last bit follows In Range (bit 6)
    }
    return r;
  }

  static void out_of_range(Pen& p, bool zero_xy) {
    p.backup();
    if (zero_xy) p.x = 0, p.y = 0;
    p.tipswitch = false, p.tippressure = 0, p.azimuth = 0, p.inrange = false, p.width = 0, p.height = 0;
    p.invert = false, p.eraser = false, p.xtilt = 0, p.ytilt = 0, p.twist = 0;
    p.barrelswitch = false, p.secondarybarrelswitch = false, p.secondarytipswitch = false;
  }

  static void move_generic(Pen& p, const State& s, Button b) {
    if (p.current == kOut) p.restore();
    auto set = [&](bool tip, bool inrange, bool invert, bool eraser) {
      p.tipswitch = tip, p.inrange = inrange, p.invert = invert, p.eraser = eraser;
    };
    if (s == kOut) {
      out_of_range(p, true);
    } else if (s == kInRange || s == kContact) {
      set(s == kContact, true, false, false);
      p.barrelswitch = p.secondarybarrelswitch = false;
    } else if (s == kInRangeButton || s == kContactButton) {
      set(s == kContactButton, true, false, false);
      p.barrelswitch = b == Button::primary, p.secondarybarrelswitch = b == Button::secondary;
    } else if (s == kHoverErase) {
      set(false, true, true, false);
      p.barrelswitch = p.secondarybarrelswitch = false;
    } else if (s == kErasing) {
      set(false, true, false, true);
      p.barrelswitch = p.secondarybarrelswitch = false;
    }
    p.current = s;
  }

  // XPPen_ArtistPro16Gen2_28bd_095b.move_to and XPPen_Artist24_28bd_093a's, which is the
  // same but for what out of range does to X and Y (zeroed on the first, kept on the
  // second) and the eraser end the Artist 24's pen has not (its tests never ask for
  // those states): the second button is the Eraser bit, and the eraser end touching is
  // Tip Switch with Invert.
  static void move_xppen(Pen& p, const State& s, Button b, bool zero_xy_out) {
    if (p.current == kOut) p.restore();
    if (s == kOut) {
      out_of_range(p, zero_xy_out);
    } else if (s == kInRange || s == kContact) {
      p.tipswitch = s == kContact, p.inrange = true, p.invert = false, p.eraser = false, p.barrelswitch = false;
    } else if (s == kInRangeButton || s == kContactButton) {
      p.tipswitch = s == kContactButton, p.inrange = true, p.invert = false;
      p.barrelswitch = b == Button::primary, p.eraser = b == Button::secondary;
    } else if (s == kHoverErase) {
      p.tipswitch = false, p.inrange = true, p.invert = true, p.eraser = false, p.barrelswitch = false;
    } else if (s == kErasing) {
      p.tipswitch = true, p.inrange = true, p.invert = true, p.eraser = false, p.barrelswitch = false;
    }
    p.current = s;
  }

  // Huion_Kamvas_Pro_19_256c_006b.move_to: the second button is Secondary Tip Switch, the
  // third Invert — which is also the eraser end hovering.
  static void move_kamvas(Pen& p, const State& s, Button b) {
    if (p.current == kOut) p.restore();
    if (s == kOut) {
      out_of_range(p, false);
    } else if (s == kInRange || s == kContact) {
      p.tipswitch = s == kContact, p.inrange = true, p.invert = false, p.eraser = false;
      p.barrelswitch = false, p.secondarytipswitch = false;
    } else if (s == kInRangeButton || s == kContactButton) {
      p.tipswitch = s == kContactButton, p.inrange = true, p.eraser = false;
      p.barrelswitch = b == Button::primary, p.secondarytipswitch = b == Button::secondary;
      p.invert = b == Button::third;
    } else if (s == kHoverErase) {
      p.tipswitch = false, p.inrange = true, p.invert = true, p.eraser = false;
      p.barrelswitch = false, p.secondarytipswitch = false;
    } else if (s == kErasing) {
      p.tipswitch = false, p.inrange = true, p.invert = false, p.eraser = true;
      p.barrelswitch = false, p.secondarytipswitch = false;
    }
    p.current = s;
  }

  // GXTP_pen.event: In Range drops to 0 while the tip stays down and the pen moves;
  // Invert is released as soon as Eraser is set.
  std::vector<std::vector<std::uint8_t>> event_gxtp(const Pen& p) {
    Pen q = p;
    if (p.tipswitch && gxtp_prev_tip_) q.inrange = false;
    gxtp_prev_tip_ = p.tipswitch;
    if (p.eraser) q.invert = false;
    return {report(q)};
  }

  // XPPen_ArtistPro16Gen2_28bd_095b.event: the coil sits above the tip, so a tilted pen
  // reports its position moved by h·sin(tilt) (h in logical units, from the test).
  std::vector<std::vector<std::uint8_t>> event_pro16(const Pen& p) const {
    Pen q = p;
    constexpr double kTipHeight = 0.055677699, kWidth = 13.567, kHeight = 8.480;
    const double hx = kTipHeight * (32767 / kWidth), hy = kTipHeight * (32767 / kHeight);
    auto offset = [](double h, std::int64_t deg) {  // Python's round(): half to even
      return static_cast<std::int64_t>(std::nearbyint(h * std::sin(static_cast<double>(deg) * M_PI / 180)));
    };
    if (q.xtilt != 0) q.x += offset(hx, q.xtilt);
    if (q.ytilt != 0) q.y += offset(hy, q.ytilt);
    return {report(q)};
  }

  std::vector<std::uint8_t> intermediate(const Pen& p, const State& s, Button b) {
    Pen q = p;
    move_to(q, s, b);
    return report(q);
  }

  // XPPen_Artist24_28bd_093a.event: the firmware adds reports around the second button
  // (an out-of-range, then the hovering state) and an in-range before leaving from contact.
  std::vector<std::vector<std::uint8_t>> event_artist24(const Pen& p, Button b) {
    std::vector<std::vector<std::uint8_t>> rs;
    const State now = *p.current;
    if (previous_ == kContact && now == kOut) rs.push_back(intermediate(p, kInRange, b));
    if (b == Button::secondary) {
      if ((previous_ == kInRange && now == kInRangeButton) || (previous_ == kInRangeButton && now == kInRange))
        rs.push_back(intermediate(p, kOut, b));
      if (previous_ == kContact && now == kContactButton)
        rs.push_back(intermediate(p, kOut, b)), rs.push_back(intermediate(p, kInRangeButton, b));
      if (previous_ == kContactButton && now == kContact)
        rs.push_back(intermediate(p, kOut, b)), rs.push_back(intermediate(p, kInRange, b));
    }
    rs.push_back(report(p));
    previous_ = now;
    return rs;
  }

  // Huion_Kamvas_Pro_19_256c_006b.event: the eraser end is presented only after leaving
  // proximity (an out-of-range report between pen and eraser modes), and a button held
  // while the pen comes in shows it hovering first.
  std::vector<std::vector<std::uint8_t>> event_kamvas(const Pen& p, Button b) {
    std::vector<std::vector<std::uint8_t>> rs;
    const State now = *p.current;
    const auto pen_mode = [](const State& s) {
      return s == kInRange || s == kInRangeButton || s == kContact || s == kContactButton;
    };
    const auto eraser_mode = [](const State& s) {
      return s == kHoverErase || s == kHoverEraseButton || s == kErasing || s == kErasingButton;
    };
    if ((pen_mode(previous_) && eraser_mode(now)) || (eraser_mode(previous_) && pen_mode(now)))
      rs.push_back(intermediate(p, kOut, b));
    if (previous_ == kOut && now == kInRangeButton) rs.push_back(intermediate(p, kInRange, b));
    rs.push_back(report(p));
    previous_ = now;
    return rs;
  }

  DeviceSpec spec_;
  hid::TraceDevice desc_;
  std::vector<enc::Report> reports_;
  const enc::Report* report_ = nullptr;
  const enc::Field *x_ = nullptr, *y_ = nullptr;
  std::set<std::string> fields_;
  bool gxtp_prev_tip_ = false;
  State previous_ = kOut;
};

// ---------------------------------------------------------------------------------------
// Our decoder, report by report, as evdev would show it.

class Decoder {
 public:
  explicit Decoder(const hid::DeviceDescription& d) : feeder_(d) {}

  // Feeds one report; returns the evdev frames it makes: none, one, or — where the tool
  // changed (a sample flagged kToolChange) — two, as hid-input releases the old tool in a
  // frame of its own (BTN_TOUCH 0, the tool 0, SYN) before it sets the new one.
  int feed(const std::vector<std::uint8_t>& r) {
    const std::vector<TabletEvent> out = feeder_.feed(r);
    int frames = out.empty() ? 0 : 1;
    for (const auto& e : out) {
      if (const auto* p = std::get_if<Proximity>(&e)) {
        if (!p->in) state_ = kOut, sample_.reset();
      } else if (const auto* s = std::get_if<Sample>(&e)) {
        if (s->flags & kToolChange) frames = 2;
        sample_ = *s;
        state_.touch = s->stroke.has_value();
        state_.tool = s->tool == Tool::eraser ? ToolKind::rubber : ToolKind::pen;
      }
    }
    return frames;
  }

  State state(Button tested) const {
    State s = state_;
    s.button = s.tool != ToolKind::none && sample_ && (sample_->buttons & button_bit(tested));
    return s;
  }
  std::uint32_t other_buttons(Button tested) const {
    return state_.tool != ToolKind::none && sample_ ? sample_->buttons & ~button_bit(tested) : 0;
  }
  const std::optional<Sample>& sample() const { return sample_; }

 private:
  test::ReportFeeder feeder_;
  State state_ = kOut;
  std::optional<Sample> sample_;
};

// One sequence of one test; "" when we agree with the kernel's test, else why not.
std::string run_states(const DeviceSpec& spec, const StateList& list, bool scribble, bool strict, Button button) {
  Device dev(spec);
  Decoder dec(dev.description());
  State ours = kOut;
  std::string why;
  auto post = [&](Pen& p, const State& from, const std::string& step) {
    for (const auto& r : dev.event(p, button)) {
      const int frames = dec.feed(r);
      if (frames == 0) continue;
      std::vector<State> seen;
      if (frames == 2) seen.push_back(kOut);  // the old tool's release
      seen.push_back(dec.state(button));
      for (const State& now : seen) {
        const auto ok = valid_from(ours, !strict);
        if (why.empty() && std::find(ok.begin(), ok.end(), now) == ok.end())
          why = fmt::format("{}: moving from {} to {} is forbidden", step, name(ours), name(now));
        ours = now;
      }
    }
    (void)from;
    if (!why.empty()) return;
    const State want = *p.current;
    if (ours != want) {
      why = fmt::format("{}: {} where the kernel's test wants {}", step, name(ours), name(want));
      return;
    }
    if (const auto other = dec.other_buttons(button))
      why = fmt::format("{}: buttons {:#x} set beside the tested one", step, other);
    if (want.tool != ToolKind::none && dec.sample()) {
      const auto& fx = dev.x_field();
      const auto& fy = dev.y_field();
      const double want_x = static_cast<double>(p.x - fx.logical_min) / static_cast<double>(fx.logical_max - fx.logical_min);
      const double want_y = static_cast<double>(p.y - fy.logical_min) / static_cast<double>(fy.logical_max - fy.logical_min);
      // Normalized positions in double precision: equal to 1e-9 of the range (the
      // ranges are below 2^17, so one logical unit is above 7e-6).
      if (why.empty() && (std::abs(dec.sample()->x - want_x) > 1e-9 || std::abs(dec.sample()->y - want_y) > 1e-9))
        why = fmt::format("{}: position ({:.6f}, {:.6f}) where the kernel reports X {} of {}, Y {} of {} ({:.6f}, {:.6f})",
                          step, dec.sample()->x, dec.sample()->y, p.x, fx.logical_max, p.y, fy.logical_max, want_x,
                          want_y);
    }
  };
  Pen p;
  p.x = 50, p.y = 60;
  State cur = kOut;
  dev.move_to(p, kOut, button);
  post(p, cur, "start out of range");
  cur = *p.current;
  for (std::size_t k = 0; k < list.size() && why.empty(); ++k) {
    const State& s = list[k];
    if (scribble && cur != kOut) {
      p.x += 1, p.y -= 1;
      post(p, cur, fmt::format("step {} ({}), moving", k + 1, name(cur)));
    }
    dev.move_to(p, s, button);
    if (scribble && s != kOut) p.x += 1, p.y -= 1;
    post(p, cur, fmt::format("step {} ({})", k + 1, name(s)));
    cur = *p.current;
  }
  return why;
}

struct Sequence {
  std::string device, test, id;  // "TestNexio_1870_0100", "test_valid_pen_states", "in-range-scribble"
  std::string result;            // "" = agrees
};

std::vector<Sequence> tablet_sequences() {
  std::vector<Sequence> out;
  for (const auto& spec : kDevices) {
    Device probe(spec);
    auto add = [&](const char* test, const Named& lists, bool strict, Button b) {
      for (const auto& [id, list] : lists)
        for (bool scribble : {true, false})
          out.push_back({spec.file, test, fmt::format("{}-{}", id, scribble ? "scribble" : "static"),
                         run_states(spec, list, scribble, strict, b)});
    };
    add("test_valid_pen_states", kLegal, true, Button::none);
    add("test_tolerated_pen_states", kTolerated, false, Button::none);
    if (probe.has("Barrel Switch")) add("test_valid_primary_button_pen_states", kLegalWithButton, true, Button::primary);
    if (probe.has("Secondary Barrel Switch"))
      add("test_valid_secondary_button_pen_states", kLegalWithButton, true, Button::secondary);
    if (probe.has("Third Barrel Switch")) add("test_valid_third_button_pen_states", kLegalWithButton, true, Button::third);
    if (probe.has("Invert")) {
      add("test_valid_invert_pen_states", kLegalWithInvert, true, Button::none);
      add("test_tolerated_invert_pen_states", kToleratedWithInvert, false, Button::none);
      add("test_tolerated_broken_pen_states", kBroken, false, Button::none);
    }
  }
  return out;
}

// Differences we choose, with their reason (docs/hid.md, "The pen as the kernel reads it").
// Key: "device/test/id", with "*" matching any id.
const std::map<std::string, std::string> kChosenDifferences = {};

bool chosen(const Sequence& s, std::string* reason) {
  for (const auto& key : {fmt::format("{}/{}/{}", s.device, s.test, s.id), fmt::format("{}/{}/*", s.device, s.test)})
    if (auto it = kChosenDifferences.find(key); it != kChosenDifferences.end()) {
      if (reason) *reason = it->second;
      return true;
    }
  return false;
}

}  // namespace

// Every sequence of test_tablet.py on every device: agree, or differ as chosen.
TEST(KernelTabletTests, EverySequenceAgreesOrDiffersAsChosen) {
  const auto seqs = tablet_sequences();
  std::size_t agree = 0;
  std::map<std::string, std::pair<int, int>> per_device;
  for (const auto& s : seqs) {
    auto& [n, ok] = per_device[s.device];
    ++n;
    std::string reason;
    const bool is_chosen = chosen(s, &reason);
    if (s.result.empty()) {
      ++agree, ++ok;
      EXPECT_FALSE(is_chosen) << s.device << " " << s.test << "[" << s.id << "] agrees now: drop it from kChosenDifferences";
    } else {
      EXPECT_TRUE(is_chosen) << s.device << " " << s.test << "[" << s.id << "]: " << s.result;
    }
  }
  std::string table;
  for (const auto& [d, c] : per_device) table += fmt::format("  {:34} {:3} of {:3}\n", d, c.second, c.first);
  std::cout << fmt::format("test_tablet.py: {} of {} sequences agree ({:.1f} %)\n{}", agree, seqs.size(),
                           100.0 * static_cast<double>(agree) / static_cast<double>(seqs.size()), table);
  EXPECT_GE(static_cast<double>(agree), 0.95 * static_cast<double>(seqs.size()));
}
