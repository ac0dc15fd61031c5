// The drawing: what the artist did, as strokes of the vocabulary's samples on the sketch
// pad, in the phases of the thesis (Fig. 3.2: silhouette, then shading), with undo/redo.
// The pad is a device of its own (id 1) whose samples are normalized over the canvas; a
// session file saves the drawing and the model is regenerated from it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sketch/polygon.hpp"
#include "sketch/session.hpp"
#include "sketch/silhouette.hpp"

namespace sketch::viewer {

class Document {
 public:
  static constexpr int kPadDevice = 1;

  explicit Document(CanvasSize canvas = {}) : canvas_(canvas) {}

  CanvasSize canvas() const { return canvas_; }
  Phase phase() const { return phase_; }
  // The phase change is one action (a key, a button, the pen's barrel button).
  void set_phase(Phase p) { phase_ = p; }
  void toggle_phase() { phase_ = phase_ == Phase::silhouette ? Phase::shading : Phase::silhouette; }

  // A pad sample at a point of the canvas (pixels, y down), clamped onto the canvas.
  Sample pad_sample(Vec2 canvas_px, double pressure, std::int64_t t_us) const;
  // Where a pad sample lies on the canvas (pixels).
  Vec2 canvas_point(const Sample& s) const { return {s.x * canvas_.width, s.y * canvas_.height}; }

  // A stroke in progress; tool eraser removes shading (in the silhouette phase the eraser
  // is ignored: outlines are undone, not erased).
  void begin_stroke(Tool tool, const Sample& first);
  void extend_stroke(const Sample& s);
  void end_stroke();
  bool drawing() const { return current_.has_value(); }
  const std::optional<Stroke>& current() const { return current_; }

  const std::vector<Stroke>& strokes() const { return strokes_; }
  bool can_undo() const { return !strokes_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  void undo();
  void redo();
  void clear();  // a new drawing: empties the undo history too

  // Stroke counts, and a revision that changes whenever the drawing does.
  std::size_t silhouette_strokes() const;
  std::uint64_t revision() const { return revision_; }

  // The drawing as a session (the pad device, its strokes, phase markers) — what
  // `sketch mesh` reads and what the model is built from.
  Session to_session(bool include_current = false) const;
  void save(const std::string& path) const;
  // Loads a session into the drawing (replacing it), mapped onto the pad like the pen.
  void load(const Session& session);

 private:
  CanvasSize canvas_;
  Phase phase_ = Phase::silhouette;
  std::vector<Stroke> strokes_, redo_;
  std::optional<Stroke> current_;
  std::uint64_t revision_ = 0;
};

// Pen pressure → ink line width on the pad (px): a light touch still shows, full pressure
// draws the brush diameter.
double line_width(double pressure, double brush_radius_px);

}  // namespace sketch::viewer
