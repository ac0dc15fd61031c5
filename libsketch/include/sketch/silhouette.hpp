// Session → silhouette: canvas mapping, resampling (IRC), and what each silhouette stroke
// means — outlines closed and joined, parts by containment, attached parts, tubes,
// grooves, holes and dots.
#pragma once

#include <optional>

#include <string>
#include <vector>

#include "sketch/inflate.hpp"
#include "sketch/polygon.hpp"
#include "sketch/session.hpp"

namespace sketch {

struct CanvasSize {
  int width = 1024, height = 768;
};


// Normalized tablet coordinates → canvas pixels (y down). With the device's physical size
// the tablet area is fitted inside the canvas with its aspect kept and centred; without
// it, x·W and y·H.
struct CanvasMapping {
  double scale_x = 1, scale_y = 1, offset_x = 0, offset_y = 0;
  Vec2 operator()(double x, double y) const { return {offset_x + scale_x * x, offset_y + scale_y * y}; }
};
CanvasMapping canvas_mapping(const DeviceInfo* device, CanvasSize canvas);
// Millimetres on the tablet per canvas pixel, as canvas_mapping fits the tablet's area into
// the canvas; nullopt without the device's physical size (a mouse, a tablet of unknown size).
std::optional<double> mm_per_pixel(const DeviceInfo* device, CanvasSize canvas);
// The same for a session: the device its silhouette was drawn with.
std::optional<double> drawn_mm_per_pixel(const Session& session, CanvasSize canvas);

// Canvas pixels (y down) ↔ mesh frame (x right, y up, z toward the viewer).
inline Vec2 canvas_to_mesh(Vec2 p, CanvasSize c) { return {p.x, c.height - p.y}; }
inline Vec2 mesh_to_canvas(Vec2 p, CanvasSize c) { return {p.x, c.height - p.y}; }

struct SilhouetteReport {
  std::size_t strokes = 0;          // silhouette strokes
  std::size_t raw_points = 0;
  std::size_t resampled_points = 0;
  std::size_t crossings = 0;        // self-crossings split
  std::size_t dropped_loops = 0;    // tiny loops (overshoot at the closing point) removed
  std::size_t filled_gaps = 0;      // areas filled: small gaps between parts, and areas open strokes enclose
  std::size_t enclosed_areas = 0;   // of those, areas that open strokes alone enclose (a house drawn as lines)
};

// What one silhouette stroke became. Every stroke of the silhouette phase gets one.
enum class StrokeRole {
  outline,   // a closed (or nearly closed) stroke: a part
  joined,    // one of several strokes joined into one closed outline
  attached,  // an open stroke whose ends are on a part: closed against it (a leg, an ear)
  tube,      // an open stroke with one end or none on a part (a stem, a whisker, a tail)
  raised,    // a closed stroke inside a part: a raised part on it (an eye, a window)
  hole,      // a closed stroke drawn with the eraser end, or inside a part with --inner holes
  groove,    // an open stroke inside a part: a groove on its front (a mouth, an eyebrow)
  dot,       // a dot or tap: ignored
};
const char* to_string(StrokeRole role);

struct StrokeMeaning {
  int stroke = 0;  // the session's stroke id
  StrokeRole role = StrokeRole::outline;
  int part = -1;     // the part it made or belongs to; -1 for dots (and grooves: see note)
  std::string note;  // "joined with stroke 3 across 12 px", "overshoot trimmed", ...
};

enum class PartKind { outline, attached, tube, raised, hole, filler };
const char* to_string(PartKind kind);

struct DrawingPart {
  PartKind kind = PartKind::outline;  // filler: a small gap enclosed by crossing parts, filled (no stroke)
  Region region;     // mesh frame; the union of its loops
  int parent = -1;   // attached, tube: the part it sticks out of; raised, hole: the part it is in
  std::vector<int> strokes;  // session stroke ids
  std::size_t outline_loops = 0;  // region.loops[0, this) follow the strokes; the rest join them (bridges)
};

struct Silhouette {
  std::vector<Polygon> loops;  // every part's outline loops, mesh frame (display, the sweep)
  std::vector<DrawingPart> parts;
  std::vector<GrooveLine> grooves;
  std::vector<StrokeMeaning> strokes;  // in the session's stroke order
  SilhouetteReport report;
};

struct SilhouetteOptions {
  double irc_px = 10.0;      // Input Point Resampling Constant (§3.2.1)
  bool inner_holes = false;  // closed strokes inside a part are holes, not raised parts
  bool close_last = false;   // the live preview: the stroke being drawn is closed, whatever its gap
};

// The silhouette strokes interpreted (docs/mesh.md, "Drawings"): dots dropped; strokes
// that close, nearly close or overshoot their start closed (the overshoot trimmed);
// open strokes whose ends meet joined; closed outlines by containment into parts, raised
// parts and holes; open strokes into attached parts, tubes and grooves. Throws ModelError
// when nothing can be inflated (no silhouette stroke, only dots, a non-finite coordinate).
Silhouette extract_silhouette(const Session& session, CanvasSize canvas, const SilhouetteOptions& options);
inline Silhouette extract_silhouette(const Session& session, CanvasSize canvas, double irc_px) {
  SilhouetteOptions o;
  o.irc_px = irc_px;
  return extract_silhouette(session, canvas, o);
}

// "5 strokes → 2 parts: outline (strokes 1+2 joined), tube (3); raised (4); 1 dot ignored (5)".
std::string describe(const Silhouette& silhouette);

// The parts as the general inflation takes them.
std::vector<PartShape> part_shapes(const std::vector<DrawingPart>& parts);

// The silhouette strokes in canvas pixels, after joining consecutive strokes that continue
// one another: one point list per outline (the viewer's live outline).
std::vector<std::vector<Vec2>> silhouette_outlines(const Session& session, CanvasSize canvas,
                                                   double join_px);

}  // namespace sketch
