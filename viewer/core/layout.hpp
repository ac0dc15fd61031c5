// The window's areas: the drawing area (what the menu bar, the side panel and the status
// line leave) split between the sketch pad and the 3D view. Plain code, tested without a
// window.
#pragma once

#include "core/rect.hpp"

namespace sketch::viewer {

enum class Layout { side_by_side, model_only, sketch_only };

struct Areas {
  Rect pad, model;
};

Areas split_areas(const Rect& work, Layout layout);

// Brush sizes cycle small → medium → large (Fig. 3.13).
double next_brush(double radius_px);

}  // namespace sketch::viewer
