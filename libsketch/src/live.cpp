#include "sketch/live.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <optional>
#include <system_error>
#include <tuple>

#include "proto/elapsed.hpp"
#include "internal.hpp"
#include "group_by.hpp"
#include "halves.hpp"
#include "sketch/huge_pages.hpp"
#include "sketch/shading/canvas.hpp"
#include "sketch/shading/heightfield.hpp"
#include "sketch/shading/sfs.hpp"

namespace sketch {

namespace {

constexpr int kTile = 16;
// Free heap written once beyond what the warm-up left: the live model's kept buffers and
// the later drawings' outgrow the warm-up's (bench_live: 25 000 page faults after the
// warm-up without it, ~800 with 128 MiB, ~20 with 192), each ~10 µs in the middle of an
// update otherwise.
constexpr std::size_t kPrefaultBytes = std::size_t(192) << 20;

// f on another thread (the machine's other core), its result or exception in the future;
// where no thread can be started, f runs when the result is asked for.
template <class F>
auto beside(F f) -> std::future<decltype(f())> {
  try {
    return std::async(std::launch::async, f);
  } catch (const std::system_error&) {
    return std::async(std::launch::deferred, f);
  }
}

bool same_points(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y) return false;
  return true;
}

bool same_ink(const std::vector<InkStroke>& a, const std::vector<InkStroke>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].eraser != b[k].eraser || a[k].pressure != b[k].pressure || !same_points(a[k].points, b[k].points))
      return false;
  return true;
}

bool same_outline(const std::vector<std::vector<Vec2>>& a, const std::vector<std::vector<Vec2>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same_points(a[k], b[k])) return false;
  return true;
}

// What build_model's outline depends on: every silhouette stroke's points and tool.
std::vector<std::vector<Vec2>> outline_key(const Session& s) {
  std::vector<std::vector<Vec2>> key;
  for (const Stroke& st : s.strokes) {
    if (st.phase != Phase::silhouette) continue;
    std::vector<Vec2> pts{{double(st.id), st.tool == Tool::eraser ? 1.0 : 0.0}};
    for (const Sample& smp : st.samples) pts.push_back({smp.x, smp.y});
    key.push_back(std::move(pts));
  }
  return key;
}

using Rect = SfsSolver::Rect;
bool empty(const Rect& r) { return r.x1 < r.x0 || r.y1 < r.y0; }
void grow(Rect& r, const Rect& by) {
  if (empty(by)) return;
  if (empty(r)) return void(r = by);
  r.x0 = std::min(r.x0, by.x0), r.y0 = std::min(r.y0, by.y0), r.x1 = std::max(r.x1, by.x1), r.y1 = std::max(r.y1, by.y1);
}

// The pixels of `r` (clipped to the image) set to v, or copied from `from` (as large).
void fill(Image& im, Rect r, float v) {
  r.x0 = std::max(r.x0, 0), r.y0 = std::max(r.y0, 0), r.x1 = std::min(r.x1, im.width - 1), r.y1 = std::min(r.y1, im.height - 1);
  for (int y = r.y0; y <= r.y1 && r.x0 <= r.x1; ++y) std::fill_n(&im.at(r.x0, y), r.x1 - r.x0 + 1, v);
}
void copy(const Image& from, Image& to, Rect r) {
  r.x0 = std::max(r.x0, 0), r.y0 = std::max(r.y0, 0), r.x1 = std::min(r.x1, to.width - 1), r.y1 = std::min(r.y1, to.height - 1);
  for (int y = r.y0; y <= r.y1 && r.x0 <= r.x1; ++y) std::copy_n(&from.pixels[std::size_t(y) * std::size_t(from.width) + std::size_t(r.x0)], r.x1 - r.x0 + 1, &to.at(r.x0, y));
}
bool same_size(const Image& a, CanvasSize c) { return a.width == c.width && a.height == c.height; }

// The pixels paint_stroke may ink for the stroke.
Rect stroke_box(const InkStroke& s, const Brush& brush) {
  const PixelBox b = stroke_pixels(s, brush);
  return {b.x0, b.y0, b.x1, b.y1};
}

}  // namespace

double live_scale(CanvasSize canvas, double live_pixels) {
  const double px = double(canvas.width) * double(canvas.height);
  return live_pixels > 0 && px > live_pixels ? std::sqrt(px / live_pixels) : 1.0;
}

ModelParams live_params(ModelParams p, double live_pixels) {
  const double s = live_scale(p.canvas, live_pixels);
  if (p.inflate.sls_px < s) {
    p.inflate.tec_px *= s / p.inflate.sls_px;
    p.inflate.sls_px = s;
  }
  return p;
}

ModelParams outline_preview(ModelParams p, double live_pixels) {
  p.inflate.sls_px = p.inflate.tec_px = 4 * live_scale(p.canvas, live_pixels);
  p.silhouette.close_last = true;
  p.shading.enabled = false;
  return p;
}

void LiveModel::warm_up(const ModelParams& params) {
  const CanvasSize c = params.canvas;
  Session s;
  Stroke st;
  st.device = 1, st.id = 1, st.phase = Phase::silhouette, st.ended = true;
  const double r = 0.45 * std::min(c.width, c.height);
  for (int k = 0; k < 200; ++k) {
    Sample smp;
    smp.device = 1, smp.stroke = 1, smp.seq = std::uint64_t(k) + 1, smp.t_us = k * 5000, smp.pressure = 1;
    smp.x = 0.5 + 0.475 * std::cos(2 * M_PI * k / 200);
    smp.y = 0.5 + 0.475 * std::sin(2 * M_PI * k / 200);
    st.samples.push_back(smp);
  }
  s.strokes.push_back(std::move(st));
  try {
    LiveModel live(params);
    live.set_session(s);
    live.begin_ink(false, {0.5 * c.width, 0.5 * c.height}, 1.0);
    for (int k = 1; k <= 8; ++k) live.extend_ink({0.5 * c.width + 4.0 * k, 0.5 * c.height}, 1.0);
    live.end_ink();
    // And the whole ink again (as an undo does: painted, solved and applied from scratch),
    // with a stroke the one drawn above is not: a zigzag over most of the disk, so the
    // displacement's buffers are as large as a well-shaded drawing's. Then a change of
    // IC with that ink (the outline rebuilt beside the kept ink).
    Stroke ink;
    ink.device = 1, ink.id = 2, ink.phase = Phase::shading, ink.ended = true;
    for (int k = 0; k <= 16; ++k) {
      Sample smp;
      smp.device = 1, smp.stroke = 2, smp.seq = std::uint64_t(k) + 1, smp.t_us = 1000000 + k * 5000, smp.pressure = 1;
      smp.x = (0.5 * c.width + 0.6 * r * (k / 8.0 - 1)) / c.width;
      smp.y = (0.5 * c.height + 0.6 * r * (k % 2 ? 1 : -1)) / c.height;
      ink.samples.push_back(smp);
    }
    s.strokes.push_back(std::move(ink));
    live.set_session(s);
    ModelParams other = params;
    other.inflate.ic = params.inflate.ic > 0 ? params.inflate.ic + 0.1 : 0.0;
    if (params.inflate.ic == 0) other.inflate.thickness_px = 1.5 * params.inflate.thickness_px;
    live.set_params(other);
    live.set_session(s);
    live.settle();
  } catch (const std::exception&) {
    // Parameters no model can be built with: the real build will say so.
  }
  prefault_heap(kPrefaultBytes);
}

// What the live model keeps and how it updates it (LiveModel's calls are these).
struct LiveModel::Impl {
  explicit Impl(ModelParams params);
  ~Impl();
  Impl(const Impl&) = delete;  // its helper threads hold `this`
  Impl& operator=(const Impl&) = delete;

  void set_session(const Session& session, std::stop_token stop);
  void set_params(const ModelParams& params);
  void settle();
  void begin_ink(bool eraser, Vec2 at, double pressure);
  void extend_ink(Vec2 at, double pressure);
  void end_ink();
  Changes take_changes();

  using Rect = SfsSolver::Rect;
  void rebuild_outline(const Session& session, std::stop_token stop);
  bool reheight_mesh();
  void reapply_all_ink(const std::vector<InkStroke>& strokes);
  void ink_segment(Vec2 a, Vec2 b, double pa, double pb);
  void update_window(Rect changed);  // canvas → depth → height field → vertices, in a window
  void prepare_displacement();
  void start_ink_work();             // the vertex index and the masks, on other threads
  void full_height_and_apply(Rect canvas_changed);  // canvas_ changed (from model_.canvas) only there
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
  // Darkness; before the current stroke, where the stroke has reached (saved at its first
  // touch of each pixel); the stroke's own ink, 0 outside stroke_box_ (the pixels the last
  // stroke reached, cleared when the next begins). Canvas-sized, each made once: a 4K
  // canvas's image is 33 MB, more to copy or clear than a stroke ever inks.
  Image dark_, before_, stroke_ink_;
  Rect stroke_box_;
  // Where dark_ may not be 0, and so canvas_ not 1: the edits clear and recompute these
  // images (and the depth's, over depth_box_) there only, not over the whole canvas.
  Rect dark_box_;
  bool dark_blank_ = false;           // dark_ all 0 (no ink painted into it since it was cleared)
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
  struct Buffers;                    // working memory kept between updates
  std::unique_ptr<Buffers> buf_;
};

// Marks on items 0 … n − 1 that the next round clears at once (a round's stamp per item).
class Marks {
 public:
  void next_round(std::size_t n) {
    if (stamp_.size() != n || ++round_ == 0) stamp_.assign(n, 0), round_ = 1;
  }
  bool operator[](std::size_t i) const { return stamp_[i] == round_; }
  bool mark(std::size_t i) {  // true when i was not marked yet
    if (stamp_[i] == round_) return false;
    stamp_[i] = round_;
    return true;
  }

 private:
  std::vector<std::uint32_t> stamp_;
  std::uint32_t round_ = 0;
};

// The displacement's working memory, kept for the life of the model: a fresh buffer of a
// few MB is first-touch page faults, ~10 µs a page on a virtual machine —
// more than the work (docs/performance.md). Only a larger mesh than any before grows them.
struct LiveModel::Impl::Buffers {
  std::vector<Vec3> offset, unlimited, saved;
  std::vector<std::uint8_t> moves;
  std::vector<std::uint32_t> moved[2], candidates[2], fresh, changed, ring;
  Marks in_fresh, in_candidates, in_moved, in_ring;
  TurningBuffers turning;
  // The second thread of the inflation, the normals and the displacement, kept: a thread
  // started at a pen lift waits for the other core to wake (0.8-2 ms here after the
  // outline's previews kept only one core busy); a kept one sleeping on a futex, ~0.1 ms.
  Halves team{true};
};

LiveModel::Impl::Impl(ModelParams params) : params_(std::move(params)), buf_(std::make_unique<Buffers>()) {}

void LiveModel::Impl::set_params(const ModelParams& params) {
  const bool outline = params.canvas.width != params_.canvas.width || params.canvas.height != params_.canvas.height ||
                       params.silhouette.irc_px != params_.silhouette.irc_px ||
                       params.silhouette.inner_holes != params_.silhouette.inner_holes ||
                       params.method != params_.method || params.inflate.sls_px != params_.inflate.sls_px ||
                       params.inflate.tec_px != params_.inflate.tec_px ||
                       params.inflate.raised != params_.inflate.raised;
  params_ = params;
  if (outline) outline_key_.clear();  // the next set_session rebuilds it (an IC or thickness change may not)
}

void LiveModel::Impl::set_session(const Session& session, std::stop_token stop) {
  settle();
  stats_.outline.clear();
  auto key = outline_key(session);
  if (!has_model_ || !same_outline(key, outline_key_) || !reheight_mesh()) {
    rebuild_outline(session, std::move(stop));
    outline_key_ = std::move(key);
  }
  if (current_) ink_state_ = false;  // a stroke cut short: the state has ink no stroke list has
  current_.reset();
  reapply_all_ink(params_.shading.enabled ? shading_strokes(session, params_.canvas) : std::vector<InkStroke>{});
}

void LiveModel::Impl::rebuild_outline(const Session& session, std::stop_token stop) {
  ModelParams p = params_;
  p.shading.enabled = false;
  // Every cell meshed: ink comes after the mesh here, and an adaptive mesh made without it
  // would have no triangles where it lands (adaptive meshing is for whole builds).
  p.inflate.adaptive_error_px = 0;
  const CanvasSize c = params_.canvas;
  std::vector<DrawingPart> parts;
  // Throws ModelError: the last model stays.
  Model m = build_model(session, p, [&](const Silhouette& sil) { parts = sil.parts; }, std::move(stop), &buf_->team);
  stats_.outline = m.timings;
  built_inflate_ = params_.inflate;
  // The ink's canvas and height field stay (reapply_all_ink keeps them when the outline's
  // mask and the ink are as they were: a change of IC, thickness or SLS alone).
  Image canvas = std::move(model_.canvas), field = std::move(model_.height_field);
  model_ = std::move(m);
  model_.canvas = std::move(canvas), model_.height_field = std::move(field);
  has_model_ = true;
  const IndexedMesh& mesh = model_.mesh;
  const std::size_t nv = mesh.vertices.size();
  base_ready_ = false;  // copied when the first ink needs it (prepare_displacement)
  normals_ready_ = false;  // made by reapply_all_ink, for the mesh with its ink (or without)
  undisplaced_ = true;
  // What only ink needs: each vertex's canvas pixel here (from the undisplaced vertices,
  // which ink applied next may move); the rest on other threads once the model is ready
  // (start_ink_work).
  vx_.resize(nv), vy_.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    vx_[i] = static_cast<int>(std::floor(mesh.vertices[i][0]));
    vy_[i] = static_cast<int>(std::floor(c.height - mesh.vertices[i][1]));
  }
  tiles_x_ = (c.width + kTile - 1) / kTile + 2, tiles_y_ = (c.height + kTile - 1) / kTile + 2;
  mask_parts_ = std::move(parts);
  ink_work_due_ = true;
  // (The normals, the blank paper's depth and the ink follow in reapply_all_ink, which
  // set_session always calls next.)
  changes_.all = true;
}

// The outline's mesh for params_.inflate, when it differs from the one the mesh was made
// with in the IC or the thickness alone: each vertex's z from its u (reheight), the
// triangles, the vertices' pixels, the index and the masks kept. False: rebuild it.
bool LiveModel::Impl::reheight_mesh() {
  if (params_.inflate == built_inflate_) return true;
  if (model_.method_used != InflateMethod::general) return false;
  const auto t = StageClock::now();
  // The undisplaced mesh: base_mesh_ when the ink has moved the model's (reapply_all_ink,
  // which set_session calls next, puts the model's back from it). reheight throws before
  // it changes anything: the last model stays.
  IndexedMesh& under = undisplaced_ ? model_.mesh : base_mesh_;
  if (!reheight(under, model_.vertex_u, built_inflate_, params_.inflate)) return false;
  if (undisplaced_) base_ready_ = false;  // copied again when ink needs it
  built_inflate_ = params_.inflate;
  normals_ready_ = false;  // made by reapply_all_ink, as after a rebuild
  changes_.all = true;
  stats_.outline.push_back({"heights", ms_since(t)});
  return true;
}

// On two other threads: each vertex's triangles and the vertices by tile (from the
// triangles, which stay, and the pixels), and the canvas mask and each pixel's distance to
// the rim. Started after the normals of a mesh without ink (they use both cores), before
// the ink of one with it (which needs the mask at once).
void LiveModel::Impl::start_ink_work() {
  if (!ink_work_due_) return;
  ink_work_due_ = false;
  const IndexedMesh& mesh = model_.mesh;
  const std::size_t nv = mesh.vertices.size();
  index_ = beside([this, &mesh, nv] {
    group_by(mesh.triangles.size(), nv, [&](std::size_t f, auto key) {
      for (auto v : mesh.triangles[f]) key(v);
    }, tri_start_, tri_ids_);
    group_by(nv, std::size_t(tiles_x_) * std::size_t(tiles_y_), [&](std::size_t i, auto key) {
      const int tx = std::clamp(vx_[i] / kTile + 1, 0, tiles_x_ - 1), ty = std::clamp(vy_[i] / kTile + 1, 0, tiles_y_ - 1);
      key(std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx));
    }, tile_start_, tile_ids_);
  });
  masks_ = beside([this, c = params_.canvas] {
    Image mask = silhouette_mask(mask_parts_, c);
    mask_same_ = mask.width == mask_.width && mask.height == mask_.height && mask.pixels == mask_.pixels;
    if (mask_same_) return;  // and so is the distance to the rim
    mask_ = std::move(mask);
    rim_distance_ = distance_to_outside(mask_);
  });
}

void LiveModel::Impl::settle() {
  start_ink_work();
  // Both waited for before either may throw: neither thread outlives this call.
  if (index_.valid()) index_.wait();
  if (masks_.valid()) masks_.wait();
  if (index_.valid()) index_.get();
  if (masks_.valid()) masks_.get();
}

LiveModel::Impl::~Impl() {
  if (index_.valid()) index_.wait();
  if (masks_.valid()) masks_.wait();
}

void LiveModel::Impl::reapply_all_ink(const std::vector<InkStroke>& strokes) {
  if (!has_model_) return;
  const CanvasSize c = params_.canvas;
  z_blank_ = blank_depth(c, params_.shading.sfs);  // the SFS parameters may have changed alone
  IndexedMesh& mesh = model_.mesh;
  // The ink needs the outline's masks (the vertex index only the next stroke does: its
  // thread reads the triangles, which stay, and the vertices' pixels, made before it).
  if (!strokes.empty()) start_ink_work();
  if (!strokes.empty() && masks_.valid()) {
    const auto t = StageClock::now();
    masks_.get();
    stats_.outline.push_back({"masks (waited)", ms_since(t)});
  }
  stats_.ink_kept = false;
  if (!undisplaced_) {
    mesh.vertices = base_mesh_.vertices;
    offset_.assign(base_mesh_.vertices.size(), Vec3(0, 0, 0));
    limited_.assign(base_mesh_.vertices.size(), 0);
  }
  // The same ink with the same brush and light on the same mask (a change of IC, the
  // thickness, the SLS or the carving alone): the canvas, its depth and the height field
  // are what they were; only the displacement is new.
  if (!strokes.empty() && ink_state_ && mask_same_ && params_.shading.brush.radius_px == applied_brush_.radius_px &&
      params_.shading.sfs == applied_sfs_ && same_ink(strokes, applied_ink_) && dark_.width == c.width &&
      dark_.height == c.height) {
    inked_ = true;
    stats_.ink_kept = true;
    model_.shading_strokes = strokes.size();
    model_.shading = ApplyReport{};
    prepare_displacement();
    undisplaced_ = false;
    apply_all();
    changes_.all = true;
    return;
  }
  const auto t = StageClock::now();
  applied_ink_ = strokes, applied_brush_ = params_.shading.brush, applied_sfs_ = params_.shading.sfs;
  ink_state_ = true;
  mask_same_ = true;  // the state is now this mask's
  const Rect was_dark = dark_box_;
  if (!same_size(dark_, c))
    dark_ = Image(c.width, c.height, 0.0f);
  else if (!dark_blank_)
    fill(dark_, dark_box_, 0.0f);
  dark_blank_ = strokes.empty();
  dark_box_ = Rect{};
  for (const auto& s : strokes) {
    paint_stroke(dark_, s, params_.shading.brush);
    grow(dark_box_, stroke_box(s, params_.shading.brush));
  }
  inked_ = !strokes.empty();
  model_.shading_strokes = strokes.size();
  model_.shading = ApplyReport{};
  if (!inked_) {
    model_.canvas = Image{}, model_.height_field = Image{};
    canvas_ = Image{};
    if (!undisplaced_ || !normals_ready_) {
      const auto t = StageClock::now();
      vertex_normals(mesh, normals_, &buf_->team);
      if (params_.shading.apply.displace == Displace::normal) undisplaced_normals_ = normals_;
      normals_ready_ = true;
      stats_.outline.push_back({"normals", ms_since(t)});
    }
    start_ink_work();
    undisplaced_ = true;
    changes_.all = true;
    return;
  }
  // 1 outside the silhouette, 1 − darkness inside: 1 wherever dark_ is 0, so only the
  // boxes of the old and the new darkness can change.
  Rect changed = was_dark;
  if (same_size(canvas_, c)) {
    fill(canvas_, was_dark, 1.0f);
  } else {
    canvas_ = Image(c.width, c.height, 1.0f);
    changed = {0, 0, c.width - 1, c.height - 1};
  }
  grow(changed, dark_box_);
  const Rect& d = dark_box_;
  for (int y = std::max(d.y0, 0); y <= std::min(d.y1, c.height - 1); ++y)
    for (int x = std::max(d.x0, 0); x <= std::min(d.x1, c.width - 1); ++x)
      canvas_.at(x, y) = mask_.at(x, y) < 0.5f ? 1.0f : 1.0f - dark_.at(x, y);
  stats_.outline.push_back({"ink", ms_since(t)});
  full_height_and_apply(changed);
  changes_.all = true;
}

// The undisplaced vertices (Eq. 3.4 reads them: their height bounds the carving) and zero
// offsets, before the first displacement of a new outline's mesh (not at its pen lift).
void LiveModel::Impl::prepare_displacement() {
  if (base_ready_) return;
  const IndexedMesh& mesh = model_.mesh;
  base_mesh_.vertices = mesh.vertices;
  base_mesh_.side = mesh.side;
  base_mesh_.on_rim = mesh.on_rim;
  offset_.assign(mesh.vertices.size(), Vec3(0, 0, 0));
  limited_.assign(mesh.vertices.size(), 0);
  base_ready_ = true;
}

// The height field and the displacement from scratch, exactly as build_model makes them.
void LiveModel::Impl::full_height_and_apply(Rect canvas_changed) {
  const auto t = StageClock::now();
  prepare_displacement();
  undisplaced_ = false;
  const CanvasSize c = params_.canvas;
  // Where the canvas is inked (and whether every pixel is a brightness): within the
  // darkness's box, outside which the canvas is 1.
  Rect inked;
  bool valid = true;
  const Rect& d = dark_box_;
  for (int y = std::max(d.y0, 0); y <= std::min(d.y1, c.height - 1); ++y)
    for (int x = std::max(d.x0, 0); x <= std::min(d.x1, c.width - 1); ++x) {
      const float v = canvas_.at(x, y);
      valid = valid && v >= 0.0f && v <= 1.0f;
      if (v < 1.0f) grow(inked, {x, y, x, y});
    }
  // The depth's images are 0 outside the last depth box; the canvas the model shows is
  // canvas_ but where canvas_ just changed.
  const std::size_t n = canvas_.pixels.size();
  if (hraw_.size() == n && same_size(model_.height_field, c)) {
    const Rect& b = depth_box_;
    for (int y = std::max(b.y0, 0); y <= std::min(b.y1, c.height - 1); ++y)
      std::fill_n(&hraw_[std::size_t(y) * std::size_t(c.width) + std::size_t(b.x0)], b.x1 - b.x0 + 1, 0.0f);
    fill(model_.height_field, depth_box_, 0.0f);
  } else {
    hraw_.assign(n, 0.0f);
    model_.height_field = Image(c.width, c.height, 0.0f);
  }
  row_peak_.assign(std::size_t(c.height), 0.0);
  if (same_size(model_.canvas, c))
    copy(canvas_, model_.canvas, canvas_changed);
  else
    model_.canvas = canvas_;
  ink_box_ = depth_box_ = Rect{};
  if (!empty(inked) && params_.shading.sfs.iterations > 0) {
    // The depth differs from blank paper's only where the canvas is inked and within the
    // sweeps' reach of it: solved from blank paper's depth in that window alone (as the
    // strokes drawn one by one are), equal to a solve of the whole canvas.
    if (!valid) throw SfsError("brightness must be in [0, 1] (NaN or out of range found)");
    sfs_.continue_from(*z_blank_, params_.shading.sfs);
    Rect t;
    const Image& z = sfs_.solve_window(canvas_, params_.shading.sfs, inked, &t);
    signed_sum_ = 0;
    for (int y = t.y0; y <= t.y1; ++y)
      for (int x = t.x0; x <= t.x1; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(c.width) + std::size_t(x);
        if (canvas_.pixels[i] < 1.0f) signed_sum_ += double(z.pixels[i]) - z_blank_->pixels[i], grow(ink_box_, {x, y, x, y});
        if (z.pixels[i] != z_blank_->pixels[i]) grow(depth_box_, {x, y, x, y});
      }
    renormalize();
  } else {
    sfs_ = SfsSolver{};
    signed_sum_ = 0, sign_ = 1, peak_ = 0;
  }
  stats_.outline.push_back({"depth", ms_since(t)});
  apply_all();
}

// Eq. 3.4 on every vertex of the undisplaced mesh, then the limiting (apply_height_field's
// own steps) and the normals.
void LiveModel::Impl::apply_all() {
  const auto t = StageClock::now();
  const CanvasSize c = params_.canvas;
  IndexedMesh& mesh = model_.mesh;
  // The mesh is undisplaced (reapply_all_ink put it back), or displaced by offset_ (a
  // renormalization): its undisplaced normals when the displacement follows them and a
  // new outline has none yet.
  if (params_.shading.apply.displace == Displace::normal && !normals_ready_)
    vertex_normals(mesh, undisplaced_normals_, &buf_->team);
  const std::size_t nv = mesh.vertices.size();
  const bool displaced = !undisplaced_ && offset_.size() == nv;
  Buffers& b = *buf_;
  std::vector<Vec3>& offset = b.offset;  // every one written below; then offset_'s
  offset.resize(nv);
  const std::vector<Vec3>* nn = params_.shading.apply.displace == Displace::normal ? &undisplaced_normals_ : nullptr;
  // By halves on two threads: the offsets and which vertices moved (by halves of the
  // vertices), the triangles with a moved corner (by halves of the triangles, half 0's
  // first: in order).
  const std::size_t nt = mesh.triangles.size();
  std::vector<std::uint8_t>& moves = b.moves;
  moves.resize(nv);
  for (int h = 0; h < 2; ++h) b.moved[h].clear(), b.candidates[h].clear();
  Halves& team = b.team;
  const bool two = nv >= (std::size_t(1) << 16);
  auto offsets = [&](int half) {
    const auto [v0, v1] = half_of(nv, half);
    for (std::size_t i = v0; i < v1; ++i) {
      offset[i] = height_offset(base_mesh_, i, model_.height_field, rim_distance_, c, params_.shading.apply, nn);
      moves[i] = offset[i] != Vec3(0, 0, 0);
      if (moves[i]) b.moved[half].push_back(static_cast<std::uint32_t>(i));
      else if (displaced && offset_[i] != Vec3(0, 0, 0)) mesh.vertices[i] = base_mesh_.vertices[i];  // back in place
    }
  };
  run_halves(team, two, offsets);
  auto faces = [&](int half) {
    const auto [f0, f1] = half_of(nt, half);
    for (std::size_t f = f0; f < f1; ++f) {
      const Triangle& t = mesh.triangles[f];
      if (moves[t[0]] | moves[t[1]] | moves[t[2]]) b.candidates[half].push_back(static_cast<std::uint32_t>(f));
    }
  };
  run_halves(team, two, faces);
  auto joined = [](std::vector<std::uint32_t>* h) -> const std::vector<std::uint32_t>& {
    h[0].insert(h[0].end(), h[1].begin(), h[1].end());
    return h[0];
  };
  const std::vector<std::uint32_t>& moved = joined(b.moved);
  const std::vector<std::uint32_t>& candidates = joined(b.candidates);
  // The limiting changes only moved vertices' offsets (a still vertex's is 0, and stays).
  b.unlimited.resize(moved.size());
  for (std::size_t k = 0; k < moved.size(); ++k) b.unlimited[k] = offset[moved[k]];
  model_.shading.limited =
      limit_turning(mesh.vertices, base_mesh_.vertices, offset, mesh.triangles, candidates, moved, b.turning);
  limited_.assign(nv, 0);
  for (std::size_t k = 0; k < moved.size(); ++k) limited_[moved[k]] = offset[moved[k]] != b.unlimited[k];
  std::swap(offset_, offset);
  stats_.outline.push_back({"displacement", ms_since(t)});
  const auto tn = StageClock::now();
  vertex_normals(mesh, normals_, &team);
  normals_ready_ = true;
  stats_.outline.push_back({"normals", ms_since(tn)});
}

// sign, hraw_, the row peaks, the peak and the whole height field from the depth.
void LiveModel::Impl::renormalize() {
  const CanvasSize c = params_.canvas;
  const Image& z = sfs_.solve_window(canvas_, params_.shading.sfs, Rect{0, 0, -1, -1});  // the cached depth
  sign_ = signed_sum_ < 0 ? -1.0 : 1.0;
  // Outside the depth box the depth is blank paper's: hraw_ and the field stay 0 there.
  const Rect& d = depth_box_;
  peak_ = 0;
  for (int y = d.y0; y <= d.y1; ++y) {
    double m = 0;
    for (int x = d.x0; x <= d.x1; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(c.width) + std::size_t(x);
      const float v = hraw_[i] = static_cast<float>(sign_ * (double(z.pixels[i]) - z_blank_->pixels[i]));
      if (std::isfinite(v)) m = std::max(m, double(v));
    }
    row_peak_[std::size_t(y)] = m;
    peak_ = std::max(peak_, m);
  }
  rescale_field();
}

// The height field over the depth box from hraw_ and the peak.
void LiveModel::Impl::rescale_field() {
  const CanvasSize c = params_.canvas;
  const Rect& d = depth_box_;
  for (int y = d.y0; y <= d.y1; ++y)
    for (int x = d.x0; x <= d.x1; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(c.width) + std::size_t(x);
      const float v = hraw_[i];
      model_.height_field.pixels[i] =
          peak_ > 0 && std::isfinite(v) ? static_cast<float>(std::clamp(v / peak_, 0.0, 1.0)) : 0.0f;
    }
}

void LiveModel::Impl::begin_ink(bool eraser, Vec2 at, double pressure) {
  if (!has_model_ || !params_.shading.enabled) return;
  settle();
  const CanvasSize c = params_.canvas;
  if (dark_.pixels.empty()) dark_ = Image(c.width, c.height, 0.0f), dark_box_ = Rect{};
  dark_blank_ = false;
  if (canvas_.pixels.empty()) {  // the first ink: the canvas, the depth and the field start blank
    canvas_ = Image(c.width, c.height, 1.0f);
    model_.canvas = canvas_;
    model_.height_field = Image(c.width, c.height, 0.0f);
    hraw_.assign(canvas_.pixels.size(), 0.0f);
    row_peak_.assign(std::size_t(c.height), 0.0);
    signed_sum_ = 0, sign_ = 1, peak_ = 0;
    // Blank paper's solve goes on where the ink falls (not a solve of the whole canvas).
    sfs_.continue_from(*z_blank_, params_.shading.sfs);
    ink_box_ = depth_box_ = Rect{};
    applied_ink_.clear(), applied_brush_ = params_.shading.brush, applied_sfs_ = params_.shading.sfs;
    ink_state_ = true, mask_same_ = true;  // a state of no ink so far, on this mask (settled above)
  }
  // Ink with other parameters than the state's: no longer the state of one stroke list.
  if (params_.shading.brush.radius_px != applied_brush_.radius_px || !(params_.shading.sfs == applied_sfs_))
    ink_state_ = false;
  if (!same_size(stroke_ink_, c))
    stroke_ink_ = Image(c.width, c.height, 0.0f), before_ = Image(c.width, c.height, 0.0f);
  else
    fill(stroke_ink_, stroke_box_, 0.0f);
  stroke_box_ = Rect{};
  current_ = InkStroke{{at}, {pressure}, eraser};
  ++model_.shading_strokes;
  ink_segment(at, at, pressure, pressure);
}

void LiveModel::Impl::extend_ink(Vec2 at, double pressure) {
  if (!current_) return;
  const Vec2 a = current_->points.back();
  const double pa = current_->pressure.back();
  current_->points.push_back(at);
  current_->pressure.push_back(pressure);
  // paint_stroke's first segment of a one-point stroke is the point itself; a second point
  // replaces that stamp by the segment (the point's stamp lies within it).
  ink_segment(a, at, pa, pressure);
}

void LiveModel::Impl::end_ink() {
  if (current_) applied_ink_.push_back(std::move(*current_));
  current_.reset();
}

// One capsule of the current stroke, as paint_stroke lays it: the stroke's own ink is the
// largest over its segments, then composited over the canvas as it was before the stroke.
void LiveModel::Impl::ink_segment(Vec2 a, Vec2 b, double pa, double pb) {
  const Brush& brush = params_.shading.brush;
  const double r = current_->eraser ? 2 * brush.radius_px : brush.radius_px;
  const double r2 = r * r;
  const int W = dark_.width, H = dark_.height;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - r)));
  const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - r)));
  const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + r)));
  if (x1 < x0 || y1 < y0) return;
  const Vec2 ab = b - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  Rect changed{W, H, -1, -1};
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Vec2 cpt{x + 0.5, y + 0.5};
      const double t = len2 > 0 ? std::clamp(((cpt.x - a.x) * ab.x + (cpt.y - a.y) * ab.y) / len2, 0.0, 1.0) : 0.0;
      const Vec2 q = a + t * ab;
      const double dx = cpt.x - q.x, dy = cpt.y - q.y;
      if (dx * dx + dy * dy > r2) continue;
      float& k = stroke_ink_.at(x, y);
      const float nk = std::max(k, static_cast<float>(std::clamp(pa + t * (pb - pa), 0.0, 1.0)));
      if (nk == k) continue;
      // k only grows, and until it does the stroke leaves the pixel's darkness as it was:
      // at the first touch dark_ still holds what the stroke composites over.
      if (k == 0) before_.at(x, y) = dark_.at(x, y), grow(stroke_box_, {x, y, x, y}), grow(dark_box_, {x, y, x, y});
      k = nk;
      const float d0 = before_.at(x, y);
      const float d = current_->eraser ? d0 * (1.0f - k) : std::max(d0, k);
      if (d == dark_.at(x, y)) continue;
      dark_.at(x, y) = d;
      const float e = mask_.at(x, y) < 0.5f ? 1.0f : 1.0f - d;
      if (e == canvas_.at(x, y)) continue;
      canvas_.at(x, y) = e;
      changed.x0 = std::min(changed.x0, x), changed.x1 = std::max(changed.x1, x);
      changed.y0 = std::min(changed.y0, y), changed.y1 = std::max(changed.y1, y);
    }
  stats_ = Stats{};
  if (changed.x1 < changed.x0) return;
  update_window(changed);
}

void LiveModel::Impl::update_window(Rect changed) {
  prepare_displacement();
  const CanvasSize c = params_.canvas;
  const int W = c.width;
  for (int y = changed.y0; y <= changed.y1; ++y)
    for (int x = changed.x0; x <= changed.x1; ++x) model_.canvas.at(x, y) = canvas_.at(x, y);
  // The depth where it can change, exactly as a full solve would give it.
  Rect t;
  const Image& z = sfs_.solve_window(canvas_, params_.shading.sfs, changed, &t);
  stats_.pixels = std::size_t(t.x1 - t.x0 + 1) * std::size_t(t.y1 - t.y0 + 1);
  grow(ink_box_, changed);  // (where the canvas is inked, and more where ink was erased)
  grow(depth_box_, t);      // (where the depth differs from blank paper's)
  // The sum over all inked pixels in index order, as height_field makes it (the sign is all
  // it decides): over the box of the ink.
  double sum = 0;
  for (int y = ink_box_.y0; y <= ink_box_.y1; ++y)
    for (int x = ink_box_.x0; x <= ink_box_.x1; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(W) + std::size_t(x);
      if (canvas_.pixels[i] < 1.0f) sum += double(z.pixels[i]) - z_blank_->pixels[i];
    }
  signed_sum_ = sum;
  const double new_sign = signed_sum_ < 0 ? -1.0 : 1.0;
  std::vector<std::uint32_t> ids;
  const Rect& d = depth_box_;
  if (new_sign != sign_ || !inked_) {
    inked_ = true;
    renormalize();
    stats_.renormalized = true;
  } else {
    for (int y = t.y0; y <= t.y1; ++y) {
      for (int x = t.x0; x <= t.x1; ++x) {
        const std::size_t i = std::size_t(y) * W + x;
        hraw_[i] = static_cast<float>(sign_ * (double(z.pixels[i]) - z_blank_->pixels[i]));
      }
      double m = 0;
      for (int x = d.x0; x <= d.x1; ++x) {
        const float v = hraw_[std::size_t(y) * W + x];
        if (std::isfinite(v)) m = std::max(m, double(v));
      }
      row_peak_[std::size_t(y)] = m;
    }
    double peak = 0;
    for (int y = d.y0; y <= d.y1; ++y) peak = std::max(peak, row_peak_[std::size_t(y)]);
    if (peak != peak_) {
      peak_ = peak;
      rescale_field();
      stats_.renormalized = true;
    } else {
      for (int y = t.y0; y <= t.y1; ++y)
        for (int x = t.x0; x <= t.x1; ++x) {
          const std::size_t i = std::size_t(y) * W + x;
          const float v = hraw_[i];
          model_.height_field.pixels[i] =
              peak_ > 0 && std::isfinite(v) ? static_cast<float>(std::clamp(v / peak_, 0.0, 1.0)) : 0.0f;
        }
    }
  }
  if (stats_.renormalized) {
    // The field's scale or sign moved: every vertex that is displaced or may now be, all of
    // them over the depth box (the field is 0 outside it, and so are their offsets). Many
    // of the mesh's (a tenth or more): the whole displacement, on both cores, instead.
    ids = vertices_over({d.x0 - 1, d.y0 - 1, d.x1 + 1, d.y1 + 1});
    if (ids.size() >= model_.mesh.vertices.size() / 10) {
      stats_.vertices = ids.size();
      undisplaced_ = false;
      const std::size_t stages = stats_.outline.size();  // (those of the last set_session)
      apply_all();
      stats_.outline.resize(stages);
      changes_.all = true;
      return;
    }
  } else {
    ids = vertices_over({t.x0 - 1, t.y0 - 1, t.x1 + 1, t.y1 + 1});
  }
  apply_vertices(ids);
}

// The vertices whose pixel lies in r, sorted (each is in one tile: no repeats).
std::vector<std::uint32_t> LiveModel::Impl::vertices_over(Rect r) const {
  std::vector<std::uint32_t> out;
  const int tx0 = std::clamp(r.x0 / kTile + 1 - 1, 0, tiles_x_ - 1), tx1 = std::clamp(r.x1 / kTile + 1 + 1, 0, tiles_x_ - 1);
  const int ty0 = std::clamp(r.y0 / kTile + 1 - 1, 0, tiles_y_ - 1), ty1 = std::clamp(r.y1 / kTile + 1 + 1, 0, tiles_y_ - 1);
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      const std::size_t t = std::size_t(ty) * std::size_t(tiles_x_) + std::size_t(tx);
      for (std::uint32_t q = tile_start_[t]; q < tile_start_[t + 1]; ++q)
        if (const std::uint32_t v = tile_ids_[q]; vx_[v] >= r.x0 && vx_[v] <= r.x1 && vy_[v] >= r.y0 && vy_[v] <= r.y1)
          out.push_back(v);
    }
  std::sort(out.begin(), out.end());
  return out;
}

// New offsets for `ids` (Eq. 3.4), then apply_height_field's limiting over the triangles
// around them: every vertex of those triangles takes part, the others with the offsets
// they have.
void LiveModel::Impl::apply_vertices(const std::vector<std::uint32_t>& ids) {
  prepare_displacement();
  undisplaced_ = false;
  IndexedMesh& mesh = model_.mesh;
  const CanvasSize c = params_.canvas;
  const std::vector<Vec3>* nn = params_.shading.apply.displace == Displace::normal ? &undisplaced_normals_ : nullptr;
  const Vec3 zero(0, 0, 0);
  if (limited_.size() != mesh.vertices.size()) limited_.assign(mesh.vertices.size(), 0);
  // The vertices recomputed from scratch ("fresh"): `ids` and their one-ring, so each has
  // all its triangles among the candidates; grown, and everything redone, while the
  // limiting reaches a vertex outside them or one that an earlier update limited — so
  // the result is the one a full apply gives, whatever the order of the updates.
  Buffers& b = *buf_;
  Marks& in_fresh = b.in_fresh;
  std::vector<std::uint32_t>& fresh = b.fresh;
  in_fresh.next_round(mesh.vertices.size());
  fresh.clear();
  auto add_ring = [&](std::uint32_t v) {
    if (in_fresh.mark(v)) fresh.push_back(v);
    for (std::uint32_t q = tri_start_[v]; q < tri_start_[v + 1]; ++q)
      for (std::uint32_t w : mesh.triangles[tri_ids_[q]])
        if (in_fresh.mark(w)) fresh.push_back(w);
  };
  for (std::uint32_t v : ids) add_ring(v);
  std::vector<std::uint32_t>& candidates = b.candidates[0];
  std::vector<std::uint32_t>& moved = b.moved[0];
  std::vector<Vec3>& saved = b.saved;
  for (int pass = 0; pass < 64; ++pass) {
    for (std::uint32_t v : fresh) offset_[v] = height_offset(base_mesh_, v, model_.height_field, rim_distance_, c, params_.shading.apply, nn);
    b.in_candidates.next_round(mesh.triangles.size()), b.in_moved.next_round(mesh.vertices.size());
    candidates.clear(), moved.clear();
    for (std::uint32_t v : fresh)
      for (std::uint32_t q = tri_start_[v]; q < tri_start_[v + 1]; ++q) {
        const std::uint32_t f = tri_ids_[q];
        if (b.in_candidates[f]) continue;
        const Triangle& t = mesh.triangles[f];
        if (offset_[t[0]] != zero || offset_[t[1]] != zero || offset_[t[2]] != zero)
          b.in_candidates.mark(f), candidates.push_back(f);
      }
    for (std::uint32_t f : candidates)
      for (std::uint32_t v : mesh.triangles[f])
        if (!b.in_moved[v] && offset_[v] != zero) b.in_moved.mark(v), moved.push_back(v);
    // A corner limited by an earlier update must be redone too.
    bool grew = false;
    for (std::uint32_t v : moved)
      if (!in_fresh[v] && limited_[v]) add_ring(v), grew = true;
    if (grew) continue;
    saved.resize(moved.size());
    for (std::size_t k = 0; k < moved.size(); ++k) saved[k] = offset_[moved[k]];
    for (std::uint32_t v : fresh)
      if (!b.in_moved[v]) mesh.vertices[v] = base_mesh_.vertices[v] + offset_[v];
    limit_turning(mesh.vertices, base_mesh_.vertices, offset_, mesh.triangles, candidates, moved, b.turning);
    // Limited outside the fresh vertices: grow and redo (their offsets back as they were).
    for (std::size_t k = 0; k < moved.size(); ++k) {
      const std::uint32_t v = moved[k];
      if (offset_[v] != saved[k] && !in_fresh[v]) add_ring(v), grew = true;
    }
    if (!grew) {
      for (std::size_t k = 0; k < moved.size(); ++k) limited_[moved[k]] = offset_[moved[k]] != saved[k];
      for (std::uint32_t v : fresh)
        if (!b.in_moved[v]) limited_[v] = 0;
      break;
    }
    for (std::size_t k = 0; k < moved.size(); ++k) offset_[moved[k]] = saved[k];
    for (std::uint32_t v : moved) mesh.vertices[v] = base_mesh_.vertices[v] + offset_[v];
  }
  stats_.vertices = fresh.size();
  std::vector<std::uint32_t>& changed = b.changed;
  changed.assign(fresh.begin(), fresh.end());
  for (std::uint32_t v : moved)
    if (!in_fresh[v]) changed.push_back(v);
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  update_normals(changed);
}

void LiveModel::Impl::update_normals(const std::vector<std::uint32_t>& moved) {
  const IndexedMesh& mesh = model_.mesh;
  std::vector<std::uint32_t>& ring = buf_->ring;
  Marks& in_ring = buf_->in_ring;
  ring.clear();
  in_ring.next_round(mesh.vertices.size());
  for (std::uint32_t v : moved)
    for (std::uint32_t q = tri_start_[v]; q < tri_start_[v + 1]; ++q)
      for (std::uint32_t w : mesh.triangles[tri_ids_[q]])
        if (in_ring.mark(w)) ring.push_back(w);
  for (std::uint32_t w : ring) {
    Vec3 n(0, 0, 0);
    for (std::uint32_t q = tri_start_[w]; q < tri_start_[w + 1]; ++q) {
      const Triangle& t = mesh.triangles[tri_ids_[q]];
      const Vec3& a = mesh.vertices[t[0]];
      n += OpenMesh::cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a);
    }
    const double len = n.norm();
    normals_[w] = len > 0 ? n / len : n;
  }
  if (!changes_.all) changes_.vertices.insert(changes_.vertices.end(), ring.begin(), ring.end());
}

LiveModel::Changes LiveModel::Impl::take_changes() {
  Changes c = std::move(changes_);
  changes_ = Changes{};
  if (!c.all) {
    std::sort(c.vertices.begin(), c.vertices.end());
    c.vertices.erase(std::unique(c.vertices.begin(), c.vertices.end()), c.vertices.end());
  }
  return c;
}

LiveModel::LiveModel(ModelParams params) : impl_(std::make_unique<Impl>(std::move(params))) {}
LiveModel::~LiveModel() = default;
void LiveModel::set_session(const Session& session, std::stop_token stop) { impl_->set_session(session, std::move(stop)); }
void LiveModel::set_params(const ModelParams& params) { impl_->set_params(params); }
const ModelParams& LiveModel::params() const { return impl_->params_; }
void LiveModel::settle() { impl_->settle(); }
void LiveModel::begin_ink(bool eraser, Vec2 at, double pressure) { impl_->begin_ink(eraser, at, pressure); }
void LiveModel::extend_ink(Vec2 at, double pressure) { impl_->extend_ink(at, pressure); }
void LiveModel::end_ink() { impl_->end_ink(); }
bool LiveModel::has_model() const { return impl_->has_model_; }
const Model& LiveModel::model() const { return impl_->model_; }
const std::vector<Vec3>& LiveModel::normals() const { return impl_->normals_; }
LiveModel::Changes LiveModel::take_changes() { return impl_->take_changes(); }
const LiveModel::Stats& LiveModel::last() const { return impl_->stats_; }

}  // namespace sketch
