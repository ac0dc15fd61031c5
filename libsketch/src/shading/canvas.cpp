#include "sketch/shading/canvas.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace sketch {

PixelBox stroke_pixels(const InkStroke& s, const Brush& brush) {
  if (s.points.empty()) return {};
  const double r = s.eraser ? 2 * brush.radius_px : brush.radius_px;
  double x0 = s.points[0].x, x1 = x0, y0 = s.points[0].y, y1 = y0;
  for (const Vec2& p : s.points) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  auto pixel = [](double v) { return static_cast<int>(std::clamp(v, -1e9, 1e9)); };  // far coordinates stay an int
  return {pixel(std::floor(x0 - r)), pixel(std::floor(y0 - r)), pixel(std::ceil(x1 + r)), pixel(std::ceil(y1 + r))};
}

void paint_stroke(Image& dark, const InkStroke& s, const Brush& brush) {
  if (s.points.empty() || dark.pixels.empty()) return;
  const double r = s.eraser ? 2 * brush.radius_px : brush.radius_px;
  const double r2 = r * r;
  // Ink this stroke lays on each pixel: the maximum over its segments, so the stamps of
  // one stroke do not add up where they overlap.
  auto segment = [&](Vec2 a, Vec2 b, double pa, double pb, auto&& apply) {
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - r)));
    const int x1 = std::min(dark.width - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + r)));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - r)));
    const int y1 = std::min(dark.height - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + r)));
    const Vec2 ab = b - a;
    const double len2 = ab.x * ab.x + ab.y * ab.y;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Vec2 c{x + 0.5, y + 0.5};
        double t = len2 > 0 ? std::clamp(((c.x - a.x) * ab.x + (c.y - a.y) * ab.y) / len2, 0.0, 1.0) : 0.0;
        const Vec2 q = a + t * ab;
        const double dx = c.x - q.x, dy = c.y - q.y;
        if (dx * dx + dy * dy <= r2) apply(x, y, pa + t * (pb - pa));
      }
  };
  // The ink of this stroke, over its bounding box only.
  const PixelBox box = stroke_pixels(s, brush);
  const int ox = std::max(0, box.x0), oy = std::max(0, box.y0);
  const int ex = std::min(dark.width - 1, box.x1), ey = std::min(dark.height - 1, box.y1);
  if (ex < ox || ey < oy) return;  // entirely off the canvas
  Image ink(ex - ox + 1, ey - oy + 1, 0.0f);
  auto take_max = [&](int x, int y, double p) {
    float& v = ink.at(x - ox, y - oy);
    v = std::max(v, static_cast<float>(std::clamp(p, 0.0, 1.0)));
  };
  const std::size_t n = s.points.size();
  auto pressure = [&](std::size_t i) { return i < s.pressure.size() ? s.pressure[i] : 1.0; };
  if (n == 1) segment(s.points[0], s.points[0], pressure(0), pressure(0), take_max);
  for (std::size_t i = 0; i + 1 < n; ++i)
    segment(s.points[i], s.points[i + 1], pressure(i), pressure(i + 1), take_max);
  for (int y = 0; y < ink.height; ++y)
    for (int x = 0; x < ink.width; ++x) {
      const float k = ink.at(x, y);
      if (k <= 0) continue;
      float& d = dark.at(x + ox, y + oy);
      d = s.eraser ? d * (1.0f - k) : std::max(d, k);
    }
}

std::vector<InkStroke> shading_strokes(const Session& session, CanvasSize canvas) {
  std::vector<InkStroke> out;
  for (const Stroke& st : session.strokes) {
    if (st.phase != Phase::shading || st.samples.empty()) continue;
    const CanvasMapping map = canvas_mapping(session.device(st.device), canvas);
    InkStroke ink;
    ink.eraser = st.tool == Tool::eraser;
    for (const Sample& s : st.samples) {
      ink.points.push_back(map(s.x, s.y));
      ink.pressure.push_back(s.pressure);
    }
    out.push_back(std::move(ink));
  }
  return out;
}

Image shading_canvas(const std::vector<InkStroke>& strokes, CanvasSize canvas, const Brush& brush) {
  Image dark(canvas.width, canvas.height, 0.0f);
  for (const auto& s : strokes) paint_stroke(dark, s, brush);
  for (float& v : dark.pixels) v = 1.0f - v;
  return dark;
}

}  // namespace sketch
