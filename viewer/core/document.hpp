// The drawing: what the artist did, as strokes on the sketch pad canvas, in the phases of
// the thesis (Fig. 3.2: silhouette, then shading), with undo/redo. The drawing is the
// document: a session file saves it and the model is regenerated from it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sketch/polygon.hpp"
#include "sketch/session.hpp"
#include "sketch/silhouette.hpp"

namespace sketch::viewer {

struct PadPoint {
  Vec2 canvas;            // canvas pixels, y down
  double pressure = 1.0;  // [0,1]
  std::int64_t t_us = 0;
};

struct PadStroke {
  Phase phase = Phase::silhouette;
  Tool tool = Tool::pen;
  std::vector<PadPoint> points;
};

class Document {
 public:
  explicit Document(CanvasSize canvas = {}) : canvas_(canvas) {}

  CanvasSize canvas() const { return canvas_; }
  Phase phase() const { return phase_; }
  // The phase change is one action (a key, a button, the pen's barrel button).
  void set_phase(Phase p) { phase_ = p; }
  void toggle_phase() { phase_ = phase_ == Phase::silhouette ? Phase::shading : Phase::silhouette; }

  // A stroke in progress; tool eraser removes shading (in the silhouette phase the eraser
  // is ignored: outlines are undone, not erased).
  void begin_stroke(Tool tool, PadPoint p);
  void extend_stroke(PadPoint p);
  void end_stroke();
  bool drawing() const { return current_.has_value(); }
  const std::optional<PadStroke>& current() const { return current_; }

  const std::vector<PadStroke>& strokes() const { return strokes_; }
  bool can_undo() const { return !strokes_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  void undo();
  void redo();
  void clear();  // undoable as one step? No: clear empties the undo history (a new drawing)

  // Stroke counts, and a revision that changes whenever the drawing does.
  std::size_t silhouette_strokes() const;
  std::uint64_t revision() const { return revision_; }

  // The drawing as a session (device = the pad, normalized over the canvas, with phase
  // markers) — what `sketch mesh` reads and what the model is built from.
  Session to_session(bool include_current = false) const;
  void save(const std::string& path) const;
  // Loads a session file into the drawing (replacing it); throws InputError.
  void load(const Session& session);

 private:
  CanvasSize canvas_;
  Phase phase_ = Phase::silhouette;
  std::vector<PadStroke> strokes_, redo_;
  std::optional<PadStroke> current_;
  std::uint64_t revision_ = 0;
};

// Pen pressure → ink line width on the pad (px): a light touch still shows, full pressure
// draws the brush diameter.
double line_width(double pressure, double brush_radius_px);

}  // namespace sketch::viewer
