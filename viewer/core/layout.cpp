#include "core/layout.hpp"

#include "sketch/shading/canvas.hpp"

namespace sketch::viewer {

Areas split_areas(const Rect& w, Layout layout) {
  switch (layout) {
    case Layout::model_only: return {{w.x, w.y, 0, w.h}, w};
    case Layout::sketch_only: return {w, {w.x + w.w, w.y, 0, w.h}};
    case Layout::side_by_side: break;
  }
  const int half = w.w / 2;
  return {{w.x, w.y, half, w.h}, {w.x + half, w.y, w.w - half, w.h}};
}

double next_brush(double r) {
  if (r < kBrushMedium) return kBrushMedium;
  if (r < kBrushLarge) return kBrushLarge;
  return kBrushSmall;
}

}  // namespace sketch::viewer
