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

 private:
  std::map<int, CanvasMapping> maps_;
  bool new_stroke_ = false, barrel_ = false;
};

}  // namespace sketch::viewer
