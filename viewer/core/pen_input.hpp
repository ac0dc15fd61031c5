// The vocabulary's events → the document: what sketchd sends while someone draws, and
// what a replayed session sends (core/replay.hpp). Samples are mapped onto the pad with
// each device's own size (canvas_mapping); the pen's barrel button, pressed while
// hovering, changes the phase — the one-action phase change a kiosk needs.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <optional>
#include <utility>
#include <vector>

#include "core/document.hpp"
#include "sketch/events.hpp"

namespace sketch::viewer {

// What a pad control does in the viewer (the default bindings; kiosks work from the pad
// alone): button 1 outline ⇄ shade, 2 undo, 3 redo, 4 the next brush size, 5 a new
// drawing; a dial's turn makes the brush larger (clockwise) or smaller.
enum class PadAction { none, toggle_phase, undo, redo, next_brush, new_drawing, brush_larger, brush_smaller };
PadAction pad_action(const PadEvent& event);
// "Button 1: outline ⇄ shade", ... for the side panel.
const char* describe(PadAction action);
inline constexpr int kBoundPadButtons = 5;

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

 private:
  PadAction ring_action(const PadEvent& e);

  std::vector<PadAction> actions_;
  ScreenMapping screen_;
  std::map<std::pair<int, int>, std::optional<int>> rings_;  // (device, ring) → last position
  bool pad_seen_ = false;
  std::map<int, CanvasMapping> maps_;
  std::map<int, DeviceInfo> devices_;
  PenState pen_;
  bool new_stroke_ = false, barrel_ = false;
};

}  // namespace sketch::viewer
