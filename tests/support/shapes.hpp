// Synthetic silhouettes for tests and benchmarks: dense "pen" point lists in canvas pixels
// and sessions made from them.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "sketch/polygon.hpp"
#include "sketch/session.hpp"
#include "sketch/silhouette.hpp"

namespace sketch::test {

// Samples a closed parametric curve t ∈ [0,1) densely (spacing ≈ step_px).
inline std::vector<Vec2> dense_curve(const std::function<Vec2(double)>& f, double perimeter_px,
                                     double step_px = 0.5) {
  const int n = std::max(16, static_cast<int>(perimeter_px / step_px));
  std::vector<Vec2> pts;
  for (int i = 0; i < n; ++i) pts.push_back(f(static_cast<double>(i) / n));
  return pts;
}

inline std::vector<Vec2> circle(Vec2 c, double r) {
  return dense_curve([=](double t) { return Vec2{c.x + r * std::cos(2 * M_PI * t), c.y + r * std::sin(2 * M_PI * t)}; },
                     2 * M_PI * r);
}

inline std::vector<Vec2> ellipse(Vec2 c, double a, double b) {
  return dense_curve([=](double t) { return Vec2{c.x + a * std::cos(2 * M_PI * t), c.y + b * std::sin(2 * M_PI * t)}; },
                     2 * M_PI * std::max(a, b));
}

// Concave but monotone along x: a peanut (waist at the centre).
inline std::vector<Vec2> peanut(Vec2 c, double a, double b) {
  return dense_curve(
      [=](double t) {
        double th = 2 * M_PI * t;
        double waist = 1.0 - 0.45 * std::exp(-std::pow(std::cos(th) / 0.35, 2));
        return Vec2{c.x + a * std::cos(th), c.y + b * std::sin(th) * waist};
      },
      2 * M_PI * a);
}

// Polyline through corners, densified.
inline std::vector<Vec2> polyline(const std::vector<Vec2>& corners, bool close = true,
                                  double step_px = 0.5) {
  std::vector<Vec2> pts;
  const std::size_t n = corners.size(), edges = close ? n : n - 1;
  for (std::size_t i = 0; i < edges; ++i) {
    Vec2 a = corners[i], b = corners[(i + 1) % n];
    int k = std::max(1, static_cast<int>(distance(a, b) / step_px));
    for (int j = 0; j < k; ++j) pts.push_back(a + (static_cast<double>(j) / k) * (b - a));
  }
  if (!close) pts.push_back(corners.back());
  return pts;
}

// A session on a canvas-sized "tablet" (no physical size, so x·W, y·H): each point list
// becomes one stroke of the given phase.
struct SessionBuilder {
  CanvasSize canvas;
  Session session;
  int next_stroke = 1;
  std::uint64_t seq = 0;

  explicit SessionBuilder(CanvasSize c = {}) : canvas(c) {}

  SessionBuilder& stroke(const std::vector<Vec2>& canvas_pts, Phase phase = Phase::silhouette,
                         Tool tool = Tool::pen, double pressure = 1.0) {
    Stroke st;
    st.device = 1;
    st.id = next_stroke++;
    st.phase = phase;
    st.tool = tool;
    for (const Vec2& p : canvas_pts) {
      Sample s;
      s.device = 1;
      s.stroke = st.id;
      s.seq = ++seq;
      s.t_us = static_cast<std::int64_t>(seq) * 1000;
      s.x = p.x / canvas.width;
      s.y = p.y / canvas.height;
      s.pressure = pressure;
      s.tool = tool;
      st.samples.push_back(s);
    }
    st.t_begin_us = st.samples.empty() ? 0 : st.samples.front().t_us;
    st.t_end_us = st.samples.empty() ? 0 : st.samples.back().t_us;
    st.ended = true;
    session.strokes.push_back(std::move(st));
    return *this;
  }
};

}  // namespace sketch::test
