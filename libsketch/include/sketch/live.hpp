// The model that follows the pen (issue 15). A long-lived object the viewer keeps: the
// inflated mesh of the outline, the ink canvas, its shape-from-shading depth and height
// field, and the displaced mesh — each shading sample updates only what its brush stamp
// reaches (the canvas rectangle of the new capsule; the depth in that rectangle plus the
// sweeps' reach, recomputed exactly; the height field there, or everywhere when its
// normalization moved; the vertices over it and their normals), with the result equal to
// build_model of the same session (tested to 1e-6 px after every stroke and undo).
#pragma once

#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sketch/model.hpp"
#include "sketch/shading/sfs.hpp"

namespace sketch {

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
  // (the last model stays).
  void set_session(const Session& session);
  void set_params(const ModelParams& params);  // followed by set_session
  const ModelParams& params() const { return params_; }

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

  bool has_model() const { return has_model_; }
  const Model& model() const { return model_; }            // mesh displaced; canvas, height field
  const std::vector<Vec3>& normals() const { return normals_; }  // per vertex, of the displaced mesh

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
  const Stats& last() const { return stats_; }

 private:
  using Rect = SfsSolver::Rect;
  void rebuild_outline(const Session& session);
  bool reheight_mesh();
  void reapply_all_ink(const std::vector<InkStroke>& strokes);
  void ink_segment(Vec2 a, Vec2 b, double pa, double pb);
  void update_window(Rect changed);  // canvas → depth → height field → vertices, in a window
  void prepare_displacement();
  void start_ink_work();             // the vertex index and the masks, on other threads
  void full_height_and_apply();
  void apply_all();                  // the displacement of every vertex from the height field
  void renormalize();                // sign and peak of the height field from hraw_
  void rescale_field();              // the field over the depth box from hraw_ and the peak
  void apply_vertices(const std::vector<std::uint32_t>& ids);
  void update_normals(const std::vector<std::uint32_t>& moved);
  std::vector<std::uint32_t> vertices_over(Rect r) const;

  ModelParams params_;
  bool has_model_ = false;
  Model model_;
  InflateParams built_inflate_;    // what model_.mesh's heights were made with
  IndexedMesh base_mesh_;          // the undisplaced mesh (sides, rim)
  std::vector<Vec3> offset_;       // base_mesh_.vertices + offset_ = the displaced vertices
  std::vector<std::uint8_t> limited_;  // offsets the turning limit reduced
  std::vector<Vec3> normals_;
  bool undisplaced_ = false;       // the mesh is base_mesh_, offset_ and limited_ zero, normals_ its own
  bool normals_ready_ = false;     // normals_ are this mesh's (an outline rebuild leaves them to the ink's step)
  bool base_ready_ = false;        // base_mesh_, offset_ and limited_ are this mesh's
  std::vector<std::uint32_t> tri_start_, tri_ids_;  // vertex → incident triangles (CSR)
  std::vector<int> vx_, vy_;       // each vertex's canvas pixel (⌊x⌋, ⌊y⌋)
  std::vector<std::uint32_t> tile_start_, tile_ids_;  // vertices by 16-px tile of their pixel (CSR)
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<Vec3> undisplaced_normals_;  // Displace::normal only
  std::vector<std::vector<Vec2>> outline_key_;     // the silhouette strokes the mesh was built from
  Image mask_, rim_distance_;
  Image dark_, before_, stroke_ink_;  // darkness; before the current stroke; the stroke's own ink
  Image canvas_;                      // brightness, 1 outside the silhouette: the SFS input
  SfsSolver sfs_;
  std::shared_ptr<const Image> z_blank_;  // the depth of blank paper (shared by the process)
  std::vector<float> hraw_;           // sign · (Z − Z_blank) per pixel, as height_field makes it
  std::vector<double> row_peak_;      // the largest finite hraw_ of each row
  double signed_sum_ = 0, sign_ = 1, peak_ = 0;
  Rect ink_box_, depth_box_;          // where the canvas is inked; where the depth is not blank paper's
  bool inked_ = false;
  std::optional<InkStroke> current_;
  Changes changes_;
  Stats stats_;
  // The ink the canvas, the depth and the height field were made from, with the brush and
  // the light; ink_state_ false when they are no one stroke list's (a stroke cut short).
  std::vector<InkStroke> applied_ink_;
  Brush applied_brush_;
  SfsParams applied_sfs_;
  bool ink_state_ = false;
  bool mask_same_ = false;  // the mask is the one the ink state was made on
  std::vector<DrawingPart> mask_parts_;  // the outline's parts, for its mask
  bool ink_work_due_ = false;             // an outline rebuild's index and masks not started yet
  std::future<void> index_, masks_;  // the last outline rebuild's work for the ink (settle)
  struct Buffers;                    // working memory kept between updates (live.cpp)
  std::unique_ptr<Buffers> buf_;
};

}  // namespace sketch
