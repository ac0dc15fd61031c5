// The vocabulary's events → the document: what sketchd sends while someone draws, and
// what a replayed session sends (core/replay.hpp). Samples are mapped onto the pad with
// each device's own size (canvas_mapping); the pen's barrel button, pressed while
// hovering, changes the phase — the one-action phase change a kiosk needs.
#pragma once

#include <map>

#include "core/document.hpp"
#include "sketch/events.hpp"

namespace sketch::viewer {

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
  };
  const std::map<int, DeviceInfo>& devices() const { return devices_; }
  const PenState& pen() const { return pen_; }

 private:
  std::map<int, CanvasMapping> maps_;
  std::map<int, DeviceInfo> devices_;
  PenState pen_;
  bool new_stroke_ = false, barrel_ = false;
};

}  // namespace sketch::viewer
