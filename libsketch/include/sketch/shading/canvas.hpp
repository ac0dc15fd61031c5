// Shading strokes → the shading canvas (thesis §3.2.3): a W×H brightness image, white
// paper 1, ink darkens it.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "sketch/image.hpp"
#include "sketch/polygon.hpp"
#include "sketch/session.hpp"
#include "sketch/silhouette.hpp"

namespace sketch {

// The three brush sizes of Fig. 3.13 (radius in px), or any radius.
struct Brush {
  double radius_px = 3.0;
};
constexpr double kBrushSmall = 1.5, kBrushMedium = 3.0, kBrushLarge = 6.0;

// One stroke on the canvas: points in canvas pixels with their pen pressure.
struct InkStroke {
  std::vector<Vec2> points;
  std::vector<double> pressure;  // same length, [0,1]
  bool eraser = false;
};

// Beyond the thesis (which only sets pixels): the brush is swept continuously between
// samples (a capsule per segment, so a fast stroke leaves no gaps), its ink is the
// pen pressure interpolated along the segment, overlapping ink keeps the darker value,
// and an eraser stroke (radius × 2) lifts ink in proportion to its pressure. Pixel (i, j)
// is inked when its centre (j + ½, i + ½) lies within the radius.
void paint_stroke(Image& darkness, const InkStroke& stroke, const Brush& brush);

// The pixels paint_stroke may ink for the stroke, inclusive and not clipped to a canvas:
// its points' box grown by the brush's radius (twice it for an eraser). Empty (x1 < x0)
// for a stroke without points.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
};
PixelBox stroke_pixels(const InkStroke& stroke, const Brush& brush);
// The box's pixels that lie on a width × height image (empty when none do).
inline PixelBox clipped(PixelBox b, int width, int height) {
  return {std::max(b.x0, 0), std::max(b.y0, 0), std::min(b.x1, width - 1), std::min(b.y1, height - 1)};
}

// The session's shading-phase strokes, mapped like the silhouette.
std::vector<InkStroke> shading_strokes(const Session& session, CanvasSize canvas);

// Brightness canvas = 1 − darkness.
Image shading_canvas(const std::vector<InkStroke>& strokes, CanvasSize canvas, const Brush& brush);

}  // namespace sketch
