// What a first-time user should do next, and what the window is busy with: the status
// line's text from the drawing's state. Plain code, tested without a window.
#pragma once

#include <cstddef>
#include <string>

#include "sketch/events.hpp"

namespace sketch::viewer {

struct GuideState {
  Phase phase = Phase::silhouette;
  std::size_t outline_strokes = 0, shading_strokes = 0;
  bool drawing = false;       // a stroke is in progress
  bool building = false;      // the full model is being built
  bool has_model = false;
  bool pen = false;           // a tablet is connected through sketchd
  bool kiosk = false;
  bool attract = false;       // the kiosk's attract loop is playing: nobody is drawing
  bool take_home = false;     // the model's QR code is on screen
  std::string model_error;    // the last build's one-line error, if any
};

// One sentence: "Draw the outline of an object with the pen", "Shade inside it — …".
std::string guide(const GuideState& s);

}  // namespace sketch::viewer
