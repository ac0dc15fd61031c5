// A tablet's settings, as its user chose them: the pressure curve, the tip threshold,
// the worn-tip offset, the active area, rotation and left-handed use (docs/settings.md).
// One JSON file per model in $XDG_CONFIG_HOME/sketchd/ (VVVV-PPPP.json, or default.json);
// read here, applied by the stroke segmenter to every frame.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace sketch::hid {

struct PenSettings {
  // xf86-input-wacom's PressCurve: the cubic Bézier from (0,0) to (100,100) through the
  // control points (x1,y1) and (x2,y2), in percent. {0, 0, 100, 100} is linear.
  std::array<double, 4> pressure_curve{0, 0, 100, 100};
  // Pressure (fraction of full, after the worn-tip offset) at which the tip counts as
  // down; on tablets with a tip bit both must agree. Absent: the tip bit, or 2 % without one.
  std::optional<double> tip_threshold;
  // libinput's automatic worn-tip offset: the pressure a worn tip reads while hovering is
  // taken as zero (up to 20 %, beyond which it is a pen already pressing).
  bool worn_tip_offset = true;
  // The part of the tablet used, as fractions of its active area: x0, y0, x1, y1.
  std::array<double, 4> area{0, 0, 1, 1};
  int rotation = 0;  // degrees clockwise: 0, 90, 180 or 270
  bool left_handed = false;  // the tablet turned round: adds 180 to the rotation
  // Smoothing of the position: the 1€ filter (Casiez, Roussel, Vogel, CHI 2012), off
  // unless set. min_cutoff (Hz) sets the jitter removed at rest, beta how fast the cutoff
  // rises with speed (less lag), d_cutoff (Hz) the derivative's filter.
  struct OneEuro {
    double min_cutoff = 1.0, beta = 0.007, d_cutoff = 1.0;
    bool operator==(const OneEuro&) const = default;
  };
  std::optional<OneEuro> smoothing;
  // A pen display: the monitor (its output name as xrandr and GLFW say it, "DP-1") the
  // tablet lies on, so that clients map the pen onto that monitor's pixels instead of
  // their own canvas (xf86-input-wacom's MapToOutput). Empty: not a pen display, or not
  // mapped. The daemon passes it on in the device record; the viewer uses it.
  std::string monitor;
  // The pad's controls rebound ("pad": {"button 1": "undo", "key z": "undo", "dial 1":
  // "zoom", ...}): control → action, as the viewer runs them (sketchd passes the pad's
  // events on and does not read these). Controls and actions as pad_control() and
  // kPadActions say; the viewer's defaults stand for every control not named.
  std::map<std::string, std::string> pad;

  bool linear_curve() const { return pressure_curve == std::array<double, 4>{0, 0, 100, 100}; }
  bool operator==(const PenSettings&) const = default;
};

// A pad control as the settings name it: "button N" (1-based), "key K" (a key a pad
// sends as a keyboard: a letter, a digit, F1-F24, or its HID usage "0x1d"), "dial N",
// "ring N", "strip N". Returns the control and its 0-based index as PadEvent numbers it
// (a key is button 256 + its usage), or nullopt.
struct PadControlName {
  enum Kind { button, dial, ring, strip } kind = button;
  int index = 0;
  auto operator<=>(const PadControlName&) const = default;
};
std::optional<PadControlName> pad_control(std::string_view name);
// The name of button `index` as the settings and the viewer's list give it: "button 3",
// "key z", "key F17", "key 0x87".
std::string pad_button_name(int index);
// The actions a control can be bound to: the buttons' (each press does it once) and the
// dials', rings' and strips' (each step turns it one way or the other).
inline constexpr std::array<std::string_view, 10> kPadButtonActions = {
    "none", "phase", "undo", "redo", "next brush", "new", "brush larger", "brush smaller", "zoom in", "zoom out"};
inline constexpr std::array<std::string_view, 3> kPadTurnActions = {"none", "brush size", "zoom"};

// Parses a settings file's text. Throws std::invalid_argument with "line N: key: what is
// wrong" (or "line N: not JSON: ...") for anything it cannot take; unknown keys are errors
// too (a typo must not be silently ignored).
PenSettings parse_settings(const std::string& text);
// The JSON of settings (what --list prints and docs/settings.md shows).
std::string settings_json(const PenSettings& s);
// The file for a device in `dir`: DIR/VVVV-PPPP.json, else DIR/default.json, else none.
std::optional<std::string> settings_file(const std::string& dir, std::uint16_t vendor_id, std::uint16_t product_id);
// $XDG_CONFIG_HOME/sketchd, or ~/.config/sketchd.
std::string default_settings_dir();

// The curve at pressure p in [0,1]: solves x(t) = p on the Bézier and returns y(t).
double apply_pressure_curve(const std::array<double, 4>& curve, double p);

// The 1€ filter of one coordinate.
class OneEuroFilter {
 public:
  explicit OneEuroFilter(PenSettings::OneEuro p = {}) : p_(p) {}
  // The filtered value of `x` read at `t_us`; the first call (and after reset) passes x.
  double operator()(double x, std::int64_t t_us);
  void reset() { have_ = false; }

 private:
  static double alpha(double cutoff_hz, double dt_s);
  PenSettings::OneEuro p_;
  bool have_ = false;
  double x_ = 0, dx_ = 0;
  std::int64_t t_ = 0;
};

// Where a normalized point of the whole tablet lands after area and rotation (x, y in
// [0,1], y down). Points outside the area are clamped to its edge (`outside` set).
struct Mapped {
  double x = 0, y = 0, tilt_x = 0, tilt_y = 0;
  bool outside = false;
};
Mapped map_point(const PenSettings& s, double x, double y, double tilt_x, double tilt_y);

}  // namespace sketch::hid
