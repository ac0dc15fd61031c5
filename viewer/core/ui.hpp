// The on-screen controls (kiosk visitors have no keyboard) and the window layout:
// plain code, tested without a window.
#pragma once

#include <string>
#include <vector>

#include "core/rect.hpp"

namespace sketch::viewer {

enum class Action { phase, brush, undo, redo, clear, save, export_model, layout, wireframe, material, reset_view };

struct Button {
  Action action;
  std::string label;
  Rect rect;
};

enum class Layout { side_by_side, model_only, sketch_only };

struct Areas {
  Rect toolbar, pad, model;
};

Areas layout_areas(int w, int h, Layout layout);
std::vector<Button> toolbar_buttons(const Rect& toolbar, bool kiosk);
const Button* hit(const std::vector<Button>& buttons, double x, double y);

// Brush sizes cycle small → medium → large (Fig. 3.13).
double next_brush(double radius_px);

}  // namespace sketch::viewer
