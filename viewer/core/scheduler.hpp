// The model follows the drawing, off the UI thread. Shading samples go into the live model
// as they come (its mesh changes in place); an outline stroke being drawn shows a coarse
// preview (outline_preview, sketch/live.hpp); any other change — an outline finished,
// undo, redo, a new drawing, a parameter — builds the full model on a thread kept for the
// purpose, the last model staying on screen meanwhile. On a canvas larger than the live
// model's (live_params, sketch/live.hpp) those builds are on the live grid, and once the
// pen rests the model at the parameters' own spacing is built on a thread of its own and
// takes its place (the refine): the drawing follows the pen at the speed of a small canvas
// and the detail comes when it is still. Window-free: the viewer calls tick() once a frame and
// shows what the Screen is told.
#pragma once

#include <chrono>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <utility>
#include <vector>

#include "core/document.hpp"
#include "sketch/live.hpp"
#include "sketch/model.hpp"

namespace sketch::viewer {

// Where the scheduler's results go (the renderer, in the viewer), in the order they come.
class Screen {
 public:
  virtual ~Screen() = default;
  virtual void show_model(const LiveModel& live) = 0;  // every vertex of a new model
  virtual void show_vertices(const LiveModel& live, const std::vector<std::uint32_t>& moved) = 0;
  virtual void show_preview(const Model& preview) = 0;
  virtual void show_nothing() = 0;  // the drawing has no outline
  virtual void ink_changed() = 0;   // the ink canvas is not what was shown
};

class ModelScheduler {
 public:
  // Starts the process's warm-up (LiveModel::warm_up) for the live grid's parameters.
  // `live_pixels`: live_params's.
  explicit ModelScheduler(ModelParams params, double live_pixels = kLivePixels);
  ~ModelScheduler();  // waits for what is in flight
  ModelScheduler(const ModelScheduler&) = delete;
  ModelScheduler& operator=(const ModelScheduler&) = delete;

  const ModelParams& params() const { return params_; }
  const ModelParams& live_params() const { return live_params_; }  // the lifts' and edits' grid
  void set_params(const ModelParams& params);  // and the drawing built again
  void rebuild() { rebuild_ = true; }          // the drawing changed as a whole (undo, load, ...)

  // Once a frame: follows `doc` (the ink being drawn, strokes ended, builds finished) and
  // tells `screen` what changed.
  void tick(const Document& doc, Screen& screen);

  const LiveModel* model() const { return live_ && live_->has_model() ? live_.get() : nullptr; }
  const Model* preview() const { return preview_ ? &*preview_ : nullptr; }
  const std::string& error() const { return error_; }  // why the last build failed, or ""
  double last_build_ms() const { return last_build_ms_; }
  bool building() const { return full_.valid(); }  // a full build in flight
  // A model on screen, nothing due and nothing in flight (a refine may be).
  bool ready() const { return !rebuild_ && !full_.valid() && model(); }
  bool due() const { return rebuild_ || full_.valid(); }
  // The model on screen is at the parameters' own spacing (not the live grid's).
  bool full_detail() const { return model() && on_grid(*live_, params_); }
  bool refining() const { return refine_.valid(); }
  // A refine is in flight or still to come for the drawing on screen (not one that failed).
  bool refine_pending() const {
    return model() && !full_detail() &&
           (refine_.valid() || refine_revision_ != seen_revision_ || refine_generation_ != params_generation_);
  }
  const std::string& refine_error() const { return refine_error_; }  // why the last refine failed, or ""
  double last_refine_ms() const { return last_refine_ms_; }
  // Blocks until the full build in flight (if any) is done; the next tick takes it.
  void wait() const;

 private:
  // What a full build hands back: the live model (the one on screen when it started, or a
  // new one), the strokes it was built from, why it failed, how long it took.
  struct FullBuild {
    std::unique_ptr<LiveModel> live;
    std::size_t strokes = 0;
    std::string error;
    bool cancelled = false;  // a refine stopped
    double ms = 0;
  };
  class BuildThread;

  // The model of `s` at `p`, on the thread this runs on, from `reuse` (or a new one).
  static FullBuild build(std::unique_ptr<LiveModel> reuse, const Session& s, const ModelParams& p,
                         std::size_t strokes, std::stop_token stop);
  // `live` was built on the grid of `p` (the live grid's, or the parameters' own).
  static bool on_grid(const LiveModel& live, const ModelParams& p) {
    return live.params().inflate.sls_px == p.inflate.sls_px;
  }

  void feed_ink(const Document& doc, const Stroke& st, Screen& screen);
  void show_all(Screen& screen);
  void launch_preview(const Document& doc);
  void launch_full(const Document& doc, Screen& screen);
  void launch_refine(const Document& doc);
  void take_refine(const Document& doc, Screen& screen);

  ModelParams params_, live_params_;
  double live_pixels_;
  std::unique_ptr<BuildThread> build_thread_;
  std::future<void> warm_;
  std::unique_ptr<LiveModel> live_;
  // The other model, on the other grid, kept for its warm buffers and (at the parameters'
  // spacing) its outline's mesh: the next refine or lift starts from it.
  std::unique_ptr<LiveModel> spare_;
  std::optional<Model> preview_;
  std::future<FullBuild> full_, refine_;
  std::stop_source refine_stop_;
  // The drawing and parameters the refine in flight (or the last) was of: one refine each
  // (a failed one is not tried again until either changes; a stopped one is).
  std::uint64_t refine_revision_ = ~std::uint64_t(0), refine_generation_ = 0, params_generation_ = 0;
  std::uint64_t seen_revision_ = ~std::uint64_t(0);
  std::chrono::steady_clock::time_point still_since_{};  // the drawing as it is since
  std::future<std::optional<Model>> preview_build_;
  std::stop_source preview_stop_;  // the preview in flight's
  std::pair<std::uint64_t, std::size_t> preview_key_{0, 0};  // the drawing the last preview was of
  bool rebuild_ = true;
  std::size_t fed_strokes_ = 0, feeding_ = SIZE_MAX, fed_samples_ = 0;
  std::string error_, refine_error_;
  double last_build_ms_ = 0, last_refine_ms_ = 0;
};

}  // namespace sketch::viewer
