#include "sketch/silhouette.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "sketch/inflate.hpp"

namespace sketch {

CanvasSize parse_canvas_size(const std::string& text) {
  auto x = text.find_first_of("xX");
  if (x == std::string::npos) throw std::invalid_argument("canvas size must look like 1024x768");
  CanvasSize c;
  auto parse = [&](std::string_view s, int& out) {
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (ec != std::errc() || ptr != s.data() + s.size() || out < 8 || out > 16384)
      throw std::invalid_argument("canvas width and height must be integers in [8, 16384]");
  };
  std::string_view v(text);
  parse(v.substr(0, x), c.width);
  parse(v.substr(x + 1), c.height);
  return c;
}

CanvasMapping canvas_mapping(const DeviceInfo* device, CanvasSize canvas) {
  CanvasMapping m;
  const double W = canvas.width, H = canvas.height;
  if (device && device->width_mm && device->height_mm) {
    const double px_per_mm = std::min(W / *device->width_mm, H / *device->height_mm);
    m.scale_x = *device->width_mm * px_per_mm;
    m.scale_y = *device->height_mm * px_per_mm;
    m.offset_x = 0.5 * (W - m.scale_x);
    m.offset_y = 0.5 * (H - m.scale_y);
  } else {
    m.scale_x = W;
    m.scale_y = H;
  }
  return m;
}

std::vector<std::vector<Vec2>> silhouette_outlines(const Session& session, CanvasSize canvas,
                                                   double join_px) {
  std::vector<std::vector<Vec2>> outlines;
  for (const Stroke& st : session.strokes) {
    if (st.phase != Phase::silhouette || st.tool != Tool::pen || st.samples.empty()) continue;
    const CanvasMapping map = canvas_mapping(session.device(st.device), canvas);
    std::vector<Vec2> pts;
    pts.reserve(st.samples.size());
    for (const Sample& s : st.samples) pts.push_back(map(s.x, s.y));
    // A pen lifted mid-outline: continue the open outline when the new stroke starts
    // near where it stopped.
    if (!outlines.empty()) {
      auto& cur = outlines.back();
      const bool open = distance(cur.front(), cur.back()) > join_px;
      if (open && distance(cur.back(), pts.front()) <= join_px) {
        cur.insert(cur.end(), pts.begin(), pts.end());
        continue;
      }
    }
    outlines.push_back(std::move(pts));
  }
  return outlines;
}

Silhouette extract_silhouette(const Session& session, CanvasSize canvas, double irc_px) {
  if (!std::isfinite(irc_px) || irc_px <= 0) throw ModelError("IRC must be a positive number of pixels");
  Silhouette out;
  auto outlines = silhouette_outlines(session, canvas, 3.0 * irc_px);
  if (outlines.empty()) throw ModelError("session has no silhouette stroke");
  for (const auto& raw : outlines) {
    ++out.report.strokes;
    out.report.raw_points += raw.size();
    for (const Vec2& p : raw)
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        throw ModelError("silhouette has a non-finite coordinate");
    std::vector<Vec2> mesh_pts;
    mesh_pts.reserve(raw.size());
    for (const Vec2& p : raw) mesh_pts.push_back(canvas_to_mesh(p, canvas));
    Polygon poly = resample(mesh_pts, irc_px);
    out.report.resampled_points += poly.size();
    if (poly.size() < 3)
      throw ModelError(fmt::format(
          "silhouette has {} point{} after resampling with IRC = {} px (needs at least 3)",
          poly.size(), poly.size() == 1 ? "" : "s", irc_px));
    const auto crossings = self_crossings(poly);
    out.report.crossings += crossings.size();
    auto loops = split_at_crossings(poly);
    double largest = 0, total = 0;
    for (const auto& l : loops) {
      largest = std::max(largest, std::abs(signed_area(l)));
      total += std::abs(signed_area(l));
    }
    // A figure eight's lobes have opposite orientations: measure each loop, not the sum.
    if (total < 1.0) throw ModelError("silhouette encloses no area");
    // Overshooting the start when closing the outline leaves a sliver loop: drop loops
    // smaller than IRC² or 1 % of the largest part.
    const double min_area = std::max(irc_px * irc_px, 0.01 * largest);
    std::vector<Polygon> kept;
    for (auto& l : loops) {
      if (l.size() >= 3 && std::abs(signed_area(l)) >= min_area)
        kept.push_back(std::move(l));
      else
        ++out.report.dropped_loops;
    }
    // A crossing may only separate side-by-side loops (a figure eight, thesis Fig. 4.6);
    // a curl whose loops overlap has no meaning as a silhouette.
    for (std::size_t i = 0; i < kept.size(); ++i)
      for (std::size_t j = i + 1; j < kept.size(); ++j)
        if (loops_overlap(kept[i], kept[j])) {
          const Vec2 at = crossings.empty() ? kept[i].front()
                                            : mesh_to_canvas(crossings.front().point, canvas);
          throw ModelError(fmt::format(
              "silhouette crosses itself at ({:.0f}, {:.0f}) px and the loops it makes "
              "overlap; only a crossing between side-by-side loops (a figure eight) can be "
              "modelled",
              at.x, at.y));
        }
    for (auto& l : kept) out.loops.push_back(std::move(l));
  }
  if (out.loops.empty()) throw ModelError("silhouette encloses no area");
  return out;
}

}  // namespace sketch
