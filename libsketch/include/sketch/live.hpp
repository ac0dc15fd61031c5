// The model that follows the pen. A long-lived object the viewer keeps: the
// inflated mesh of the outline, the ink canvas, its shape-from-shading depth and height
// field, and the displaced mesh — each shading sample updates only what its brush stamp
// reaches (the canvas rectangle of the new capsule; the depth in that rectangle plus the
// sweeps' reach, recomputed exactly; the height field there, or everywhere when its
// normalization moved; the vertices over it and their normals), with the result equal to
// build_model of the same session (tested to 1e-6 px after every stroke and undo).
#pragma once

#include <cstdint>
#include <memory>
#include <stop_token>
#include <vector>

#include "sketch/model.hpp"

namespace sketch {

// The live model's grid on a large canvas. A pen lift pays for the solve and the mesh over
// every node of the drawing, so on a canvas of more pixels than `live_pixels` (a 1024 × 768
// canvas's, by default) the live model's spacing grows until it has no more nodes than that
// canvas at SLS 1 — 1.63 px at 1920 × 1080, 3.25 px at 3840 × 2160 — and the model at the
// parameters' own spacing follows when the pen rests (the viewer's scheduler refines it).
constexpr double kLivePixels = 1024.0 * 768.0;
// The factor: max(1, sqrt(width · height / live_pixels)).
double live_scale(CanvasSize canvas, double live_pixels = kLivePixels);
// `full` on the live model's grid: SLS at least live_scale px, TEC raised in proportion;
// `full` itself where its SLS is that coarse already.
ModelParams live_params(ModelParams full, double live_pixels = kLivePixels);

// The outline's preview while it is drawn (the viewer, bench_live): the full model's
// parameters on a grid of 4 px (times live_scale on a large canvas), the stroke being drawn
// counted as closed, no shading.
ModelParams outline_preview(ModelParams full, double live_pixels = kLivePixels);

class LiveModel {
 public:
  explicit LiveModel(ModelParams params);
  ~LiveModel();
  LiveModel(const LiveModel&) = delete;  // its helper threads hold `this`
  LiveModel& operator=(const LiveModel&) = delete;

  // Before the first drawing: one throwaway full build, a stroke of ink, the whole ink
  // again and a change of IC (an ellipse across 0.95 of the canvas each way, larger than
  // nearly every drawing, shaded over much of it), so the process's heap and kept
  // mappings (with keep_freed_memory, sketch/huge_pages.hpp) are as large as a drawing's
  // buffers, and the blank paper's depth for these parameters is there, when the first
  // outline is finished; then 192 MiB of free heap written once (prefault_heap). A
  // process's first build otherwise pays first-touch page faults, 3× a later one here,
  // and any buffer larger than the warm-up's pays them in the middle of an update.
  static void warm_up(const ModelParams& params);

  // The whole drawing (load, undo, redo, a parameter or brush change, an outline
  // finished): rebuilds what depends on what changed — the outline's mesh only when the
  // silhouette strokes differ from the last ones, then all the ink. Throws ModelError
  // (the last model stays), ModelCancelled when `stop` is requested while the outline's
  // mesh is built (the ink after it runs to its end).
  void set_session(const Session& session, std::stop_token stop = {});
  void set_params(const ModelParams& params);  // followed by set_session
  const ModelParams& params() const;

  // After an outline's rebuild the model is ready, and what only ink needs (the vertex
  // index, the canvas mask and the distance to the rim) is still being made on two other
  // threads. The first ink and the next set_session wait for it themselves; this waits
  // now (benchmarks: how long that work ran on past the model). Rethrows its exception.
  void settle();

  // One shading stroke, sample by sample (canvas pixels, pressure in [0, 1]). Needs a
  // model (set_session with an outline first); ink off the silhouette is dropped as
  // build_model drops it.
  void begin_ink(bool eraser, Vec2 at, double pressure);
  void extend_ink(Vec2 at, double pressure);
  void end_ink();

  bool has_model() const;
  const Model& model() const;                // mesh displaced; canvas, height field
  const std::vector<Vec3>& normals() const;  // per vertex, of the displaced mesh

  // What moved since the last call: every vertex (a rebuild), or these (sorted, unique).
  struct Changes {
    bool all = false;
    std::vector<std::uint32_t> vertices;
  };
  Changes take_changes();

  // How the last update went (for benchmarks and the viewer's figures).
  struct Stats {
    std::size_t pixels = 0, vertices = 0;  // recomputed by the last sample
    bool renormalized = false;              // the height field's scale moved: every inked vertex redone
    bool ink_kept = false;                  // the last set_session kept the canvas, depth and field
    std::vector<StageTime> outline;         // the last outline rebuild's stages (build_model's, then ours)
  };
  const Stats& last() const;

 private:
  struct Impl;  // live.cpp: the mesh, the ink's canvas, depth and field, their buffers and threads
  std::unique_ptr<Impl> impl_;
};

}  // namespace sketch
