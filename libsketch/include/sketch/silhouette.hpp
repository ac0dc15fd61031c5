// Session → silhouette loops: canvas mapping, joining of interrupted outline strokes,
// resampling (IRC), closing, and the split of self-crossing outlines into simple loops.
#pragma once

#include <string>
#include <vector>

#include "sketch/polygon.hpp"
#include "sketch/session.hpp"

namespace sketch {

struct CanvasSize {
  int width = 1024, height = 768;
};

// Parses "WxH"; throws std::invalid_argument with a one-line reason.
CanvasSize parse_canvas_size(const std::string& text);

// Normalized tablet coordinates → canvas pixels (y down). With the device's physical size
// the tablet area is fitted inside the canvas with its aspect kept and centred; without
// it, x·W and y·H.
struct CanvasMapping {
  double scale_x = 1, scale_y = 1, offset_x = 0, offset_y = 0;
  Vec2 operator()(double x, double y) const { return {offset_x + scale_x * x, offset_y + scale_y * y}; }
};
CanvasMapping canvas_mapping(const DeviceInfo* device, CanvasSize canvas);

// Canvas pixels (y down) ↔ mesh frame (x right, y up, z toward the viewer).
inline Vec2 canvas_to_mesh(Vec2 p, CanvasSize c) { return {p.x, c.height - p.y}; }
inline Vec2 mesh_to_canvas(Vec2 p, CanvasSize c) { return {p.x, c.height - p.y}; }

struct SilhouetteReport {
  std::size_t strokes = 0;          // silhouette strokes used
  std::size_t raw_points = 0;
  std::size_t resampled_points = 0;
  std::size_t crossings = 0;        // self-crossings split
  std::size_t dropped_loops = 0;    // tiny loops (overshoot at the closing point) removed
};

struct Silhouette {
  std::vector<Polygon> loops;  // simple loops in the mesh frame
  SilhouetteReport report;
};

// Throws ModelError (inflate.hpp) for degenerate input: no silhouette stroke, fewer than
// 3 resampled points, zero area, non-finite coordinates.
Silhouette extract_silhouette(const Session& session, CanvasSize canvas, double irc_px);

// The silhouette strokes in canvas pixels, after joining: one point list per outline.
std::vector<std::vector<Vec2>> silhouette_outlines(const Session& session, CanvasSize canvas,
                                                   double join_px);

}  // namespace sketch
