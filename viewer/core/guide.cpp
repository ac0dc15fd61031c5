#include "core/guide.hpp"

namespace sketch::viewer {

std::string guide(const GuideState& s) {
  const std::string tool = s.pen ? "the pen" : "the mouse";
  const std::string next = s.kiosk ? "press SHADE" : "press TAB (or the pen's button)";
  if (s.attract) return "Touch the screen and draw the outline of anything — it becomes a 3D model you can take home";
  if (!s.model_error.empty()) return "That drawing cannot be modelled: " + s.model_error + " — undo, or draw again";
  if (s.phase == Phase::silhouette) {
    if (s.outline_strokes == 0 && !s.drawing) return "Draw the outline of an object with " + tool;
    if (s.drawing) return "Close the outline where you started — the model follows the line";
    if (s.building) return "Building the model…";
    return "Add to the outline (ears, a stem, eyes), or " + next + " to shade inside it";
  }
  if (!s.has_model) return s.building ? "Building the model…" : "Draw an outline first: press TAB to go back";
  if (s.take_home && !s.drawing && !s.building)
    return "Scan the code with your phone to take your model home — or keep shading";
  if (s.shading_strokes == 0 && !s.drawing)
    return "Shade inside the outline with " + tool + " — the ink becomes relief; " + next + " to go back";
  return s.kiosk ? "Keep shading, UNDO a stroke, or NEW for another drawing"
                 : "Keep shading; Ctrl+Z undoes a stroke; File ▸ Export saves the model (GLB for phones)";
}

}  // namespace sketch::viewer
