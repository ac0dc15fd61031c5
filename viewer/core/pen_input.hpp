// The vocabulary's events → the document: what sketchd sends while someone draws, and
// what a replayed session sends (core/replay.hpp). Samples are mapped onto the pad with
// each device's own size (canvas_mapping); the pen's barrel button, pressed while
// hovering, changes the phase — the one-action phase change a kiosk needs.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "core/document.hpp"
#include "sketch/events.hpp"

namespace sketch::viewer {

// What a pad control does in the viewer. The default bindings (kiosks work from the pad
// alone): button 1 outline ⇄ shade, 2 undo, 3 redo, 4 the next brush size, 5 a new
// drawing; the keys pads send as shortcuts — z undo, y redo, [ and ] the brush, = + and -
// zoom, n a new drawing; dial 1 and ring 1 the brush size (clockwise larger), dial 2 and
// ring 2 the zoom, strip 1 the zoom, strip 2 the brush size. A tablet's settings file
// rebinds any of them ("pad", docs/settings.md).
enum class PadAction { none, toggle_phase, undo, redo, next_brush, new_drawing, brush_larger, brush_smaller, zoom_in, zoom_out };
// "undo", ... for the side panel; the settings' names are the same but "phase", "new".
const char* describe(PadAction action);

// What each control does: a button's action, or what a dial's, ring's or strip's turn
// changes (a step one way is the first action, the other way the second).
class PadBindings {
 public:
  enum class Turn { none, brush_size, zoom };
  PadBindings();  // the defaults above
  // The defaults with a settings file's "pad" entries over them (hid::PenSettings::pad,
  // already checked by its parser).
  static PadBindings with(const std::map<std::string, std::string>& pad);
  PadAction button(int index) const;
  Turn turn(PadControl control, int index) const;
  // A step of `control` one way (+1) or the other (−1) as an action.
  PadAction step(PadControl control, int index, int direction) const;
  // "button 1: outline ⇄ shade", ..., one line per bound control, for the panel.
  std::vector<std::string> describe() const;

 private:
  std::map<int, PadAction> buttons_;
  std::map<std::pair<PadControl, int>, Turn> turns_;
};

// A tablet's bindings from its settings file in `dir` (VVVV-PPPP.json, else default.json):
// the bindings and where they came from ("default bindings", "from FILE"), or the
// defaults and why the file did not apply ("FILE: line 3: pad: ...").
std::pair<PadBindings, std::string> load_bindings(const std::string& dir, int vendor_id, int product_id);
// sketchd's settings folder ($XDG_CONFIG_HOME/sketchd, or ~/.config/sketchd).
std::string default_settings_dir();

class PenInput {
 public:
  // Applies one event. Returns true when it was pen activity (a sample or a stroke).
  bool apply(const Event& event, Document& doc);

  // What the side panel shows of the tablets: the devices present, and the pen's last
  // state (pressure, tilt, buttons, in proximity, tip down).
  struct PenState {
    bool in_proximity = false, tip = false;
    double pressure = 0, tilt_x = 0, tilt_y = 0;
    std::uint32_t buttons = 0;
    Tool tool = Tool::pen;
    std::int64_t t_us = 0;
    int device = 0;
    // Where the tablet reports them: the hover distance ([0,1], 0 nearest; −1 not
    // reported) and the pen's identity (serial and tool id; 0 not reported).
    double distance = -1;
    std::uint64_t tool_serial = 0;
    std::uint32_t tool_type = 0;
  };
  const std::map<int, DeviceInfo>& devices() const { return devices_; }
  // Pen displays mapped to one monitor (DeviceInfo::monitor, from the tablet's settings):
  // where a normalized pen position lands in canvas pixels, as the app works it out from
  // the monitor's and the window's geometry; nullopt when that monitor is not connected,
  // and the tablet then maps onto the canvas like any other.
  using ScreenMapping = std::function<std::optional<Vec2>(const std::string& monitor, double x, double y)>;
  void set_screen_mapping(ScreenMapping m) { screen_ = std::move(m); }
  const PenState& pen() const { return pen_; }
  // The pad's actions since the last call, in order (the document's own ones — the phase —
  // are applied already; the others are the app's to run).
  std::vector<PadAction> take_pad_actions() { return std::exchange(actions_, {}); }
  // Whether a pad has been seen (the panel then shows the bindings).
  bool pad_seen() const { return pad_seen_; }
  // The bindings of a tablet (by device id; the defaults until set), and where they came
  // from or why its settings did not apply.
  void set_bindings(int device, PadBindings b, std::string source) {
    bindings_[device] = {std::move(b), std::move(source)};
  }
  const PadBindings& bindings(int device) const;
  std::string bindings_source(int device) const;
  // Called when a tablet appears (its DeviceInfo): the settings file's bindings for its
  // ids, or nullopt to keep the defaults. The app reads the files.
  using BindingsLookup = std::function<std::pair<PadBindings, std::string>(const DeviceInfo&)>;
  void set_bindings_lookup(BindingsLookup f) { lookup_ = std::move(f); }

 private:
  // The step a ring's (wrapping) or strip's finger made: +1, −1 or 0.
  int touch_step(const PadEvent& e);

  std::map<int, std::pair<PadBindings, std::string>> bindings_;
  BindingsLookup lookup_;

  std::vector<PadAction> actions_;
  ScreenMapping screen_;
  std::map<std::tuple<int, PadControl, int>, std::optional<int>> touched_;  // (device, ring or strip, index) → last position
  bool pad_seen_ = false;
  std::map<int, DeviceInfo> devices_;
  PenState pen_;
  bool new_stroke_ = false, barrel_ = false;
};

}  // namespace sketch::viewer
