#include "core/scheduler.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "proto/elapsed.hpp"

namespace sketch::viewer {

// The thread the full builds run on, kept for the scheduler's life: a thread started at
// each pen lift would first wait for the other core to wake (0.8–2 ms on a virtual
// machine once the previews have kept one core busy; a kept thread sleeping on its
// condition variable wakes in ~0.1 ms), as the live model keeps its own helper.
class ModelScheduler::BuildThread {
 public:
  BuildThread() : thread_([this] { loop(); }) {}
  ~BuildThread() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  BuildThread(const BuildThread&) = delete;
  BuildThread& operator=(const BuildThread&) = delete;

  template <class F>
  std::future<FullBuild> run(F&& job) {
    std::packaged_task<FullBuild()> task(std::forward<F>(job));
    std::future<FullBuild> done = task.get_future();
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(task));
    }
    wake_.notify_one();
    return done;
  }

 private:
  void loop() {
    for (;;) {
      std::packaged_task<FullBuild()> task;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopped, nothing left
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<FullBuild()>> queue_;
  bool stop_ = false;
  std::thread thread_;  // last: started once the rest is there
};

namespace {

template <class T>
bool done(const std::future<T>& f) {
  return f.valid() && f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

// How long the drawing stays as it is before the refine starts: a pen lifted between
// strokes comes down again sooner (the refine would be stopped, its work lost, and at 4K
// it takes the cores from the ink for half a second).
constexpr auto kRefineQuiet = std::chrono::milliseconds(300);

}  // namespace

ModelScheduler::FullBuild ModelScheduler::build(std::unique_ptr<LiveModel> reuse, const Session& s,
                                                const ModelParams& p, std::size_t strokes, std::stop_token stop) {
  FullBuild b;
  b.strokes = strokes;
  const auto t0 = StageClock::now();
  try {
    b.live = reuse ? std::move(reuse) : std::make_unique<LiveModel>(p);
    b.live->set_params(p);
    b.live->set_session(s, std::move(stop));
  } catch (const ModelCancelled&) {
    b.cancelled = true;
  } catch (const std::exception& e) {
    b.error = e.what();
  }
  b.ms = ms_since(t0);
  return b;
}

ModelScheduler::ModelScheduler(ModelParams params, double live_pixels)
    : params_(std::move(params)),
      live_params_(sketch::live_params(params_, live_pixels)),
      live_pixels_(live_pixels),
      build_thread_(std::make_unique<BuildThread>()) {
  // One throwaway full build on the live grid while nothing is drawn yet, so the first
  // outline's model comes as fast as every later one (sketch/live.hpp). (The refine is not
  // waited for by anyone: its first one pays its own first touch.)
  warm_ = std::async(std::launch::async, [p = live_params_] { LiveModel::warm_up(p); });
}

ModelScheduler::~ModelScheduler() {
  refine_stop_.request_stop();
  if (warm_.valid()) warm_.wait();
  if (full_.valid()) full_.wait();
  if (refine_.valid()) refine_.wait();
  if (preview_build_.valid()) preview_build_.wait();
}

void ModelScheduler::set_params(const ModelParams& params) {
  params_ = params;
  live_params_ = sketch::live_params(params_, live_pixels_);
  ++params_generation_;
  rebuild_ = true;
}

void ModelScheduler::wait() const {
  if (full_.valid()) full_.wait();
}

void ModelScheduler::tick(const Document& doc, Screen& screen) {
  const auto& strokes = doc.strokes();
  // A stroke that ended since last frame: the ink one is the live model's already.
  if (strokes.size() > fed_strokes_) {
    for (std::size_t k = fed_strokes_; k < strokes.size(); ++k) {
      const Stroke& st = strokes[k];
      if (st.phase == Phase::shading && live_ && live_->has_model() && !full_.valid() && feeding_ == k) {
        feed_ink(doc, st, screen);
        live_->end_ink();
      } else {
        rebuild_ = true;  // an outline, or ink the live model could not take
      }
    }
    fed_strokes_ = strokes.size();
    feeding_ = SIZE_MAX, fed_samples_ = 0;
  } else if (strokes.size() < fed_strokes_) {
    fed_strokes_ = strokes.size(), rebuild_ = true;
  }
  // The stroke in progress.
  if (const auto& cur = doc.current()) {
    if (cur->phase == Phase::shading && live_ && live_->has_model() && !full_.valid()) {
      if (feeding_ != strokes.size()) feeding_ = strokes.size(), fed_samples_ = 0;
      feed_ink(doc, *cur, screen);
    } else if (cur->phase == Phase::silhouette) {
      launch_preview(doc);
    }
  }
  // The full model.
  if (done(full_)) {
    FullBuild b = full_.get();
    if (b.error.empty()) {
      live_ = std::move(b.live);
      preview_.reset();
      error_.clear();
      last_build_ms_ = b.ms;
      show_all(screen);
      if (b.strokes != doc.strokes().size()) rebuild_ = true;  // the drawing moved on meanwhile
    } else {
      error_ = b.error;
      // The drawing cannot be modelled: the last model stays (set_session leaves it as it
      // was when the outline fails).
      if (b.live && b.live->has_model()) live_ = std::move(b.live);
    }
  }
  if (rebuild_ && !full_.valid() && !doc.drawing()) launch_full(doc, screen);
  // The refine: stopped when the drawing moves on (its model would be of another drawing,
  // and a lift or the ink needs the cores), started once it has been still a moment.
  const auto now = std::chrono::steady_clock::now();
  if (doc.drawing() || doc.revision() != seen_revision_) seen_revision_ = doc.revision(), still_since_ = now;
  if (done(refine_)) take_refine(doc, screen);
  if (refine_.valid()) {
    if (doc.drawing() || rebuild_ || full_.valid() || refine_revision_ != doc.revision()) refine_stop_.request_stop();
  } else if (model() && !full_detail() && !rebuild_ && !full_.valid() && !doc.drawing() &&
             now - still_since_ >= kRefineQuiet &&
             (refine_revision_ != doc.revision() || refine_generation_ != params_generation_)) {
    launch_refine(doc);
  }
  if (done(preview_build_)) {
    auto m = preview_build_.get();
    if (m && !preview_stop_.stop_requested()) {  // (not one the full build has overtaken)
      preview_ = std::move(*m);
      screen.show_preview(*preview_);
    }
  }
}

void ModelScheduler::feed_ink(const Document& doc, const Stroke& st, Screen& screen) {
  for (; fed_samples_ < st.samples.size(); ++fed_samples_) {
    const Sample& s = st.samples[fed_samples_];
    const Vec2 p = doc.canvas_point(s);
    if (fed_samples_ == 0) live_->begin_ink(st.tool == Tool::eraser, p, s.pressure);
    else live_->extend_ink(p, s.pressure);
  }
  auto ch = live_->take_changes();
  if (ch.all) show_all(screen);
  else if (!ch.vertices.empty()) screen.show_vertices(*live_, ch.vertices);
  screen.ink_changed();
}

void ModelScheduler::show_all(Screen& screen) {
  if (!live_ || !live_->has_model()) return;
  live_->take_changes();
  screen.show_model(*live_);
  screen.ink_changed();
}

void ModelScheduler::launch_preview(const Document& doc) {
  // The drawing as it is now: its revision (strokes ended, undone, loaded) and how far the
  // stroke in progress has come.
  const std::pair<std::uint64_t, std::size_t> key{doc.revision(), doc.current() ? doc.current()->samples.size() : 0};
  if (preview_build_.valid() || key == preview_key_) return;
  preview_key_ = key;
  preview_stop_ = std::stop_source();
  preview_build_ = std::async(std::launch::async, [s = doc.to_session(true), p = outline_preview(params_),
                                                   stop = preview_stop_.get_token()]() -> std::optional<Model> {
    try {
      return build_model(s, p, {}, stop);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  });
}

void ModelScheduler::launch_full(const Document& doc, Screen& screen) {
  rebuild_ = false;
  // The preview in flight would show less than the full model and take a core from it.
  preview_stop_.request_stop();
  const Session s = doc.to_session();
  const std::size_t n = doc.strokes().size();
  fed_strokes_ = n, feeding_ = SIZE_MAX, fed_samples_ = 0;
  if (doc.silhouette_strokes() == 0) {
    live_.reset(), preview_.reset(), error_.clear();
    screen.show_nothing();
    screen.ink_changed();
    return;
  }
  // The model on the live grid goes with the build — the one on screen, or the spare when
  // the refined one is on screen (the renderer keeps drawing what it was given): its
  // buffers are warm, and what did not change is kept — the outline's mesh when only ink,
  // undo of ink or a shading parameter changed.
  refine_stop_.request_stop();
  // (With no spare, the refined model becomes it, kept for the next refine, and the build
  // starts a new one.)
  std::unique_ptr<LiveModel> reuse = std::move(live_);
  if (reuse && !on_grid(*reuse, live_params_) && (!spare_ || on_grid(*spare_, live_params_))) std::swap(reuse, spare_);
  full_ = build_thread_->run([s, p = live_params_, n, reuse = std::move(reuse)]() mutable {
    return build(std::move(reuse), s, p, n, {});
  });
}

void ModelScheduler::launch_refine(const Document& doc) {
  refine_revision_ = doc.revision(), refine_generation_ = params_generation_;
  refine_stop_ = std::stop_source();
  // On a thread of its own, not the build thread: a lift must not wait behind it. The
  // spare (the last refined model, its outline's mesh kept when only ink changed) goes
  // with it; a refine of an outline is stopped by the next lift, its ink runs to its end.
  refine_ = std::async(std::launch::async, [s = doc.to_session(), p = params_, n = doc.strokes().size(),
                                            reuse = std::move(spare_), stop = refine_stop_.get_token()]() mutable {
    return build(std::move(reuse), s, p, n, stop);
  });
}

void ModelScheduler::take_refine(const Document& doc, Screen& screen) {
  FullBuild b = refine_.get();
  const bool current = b.live && b.live->has_model() && b.error.empty() && !b.cancelled && !rebuild_ &&
                       !full_.valid() && !doc.drawing() && refine_revision_ == doc.revision() &&
                       refine_generation_ == params_generation_ && b.strokes == doc.strokes().size();
  if (!b.cancelled) refine_error_ = b.error, last_refine_ms_ = b.ms;
  if (!current) {
    if (b.cancelled) refine_revision_ = ~std::uint64_t(0);  // tried again once the drawing is still
    spare_ = std::move(b.live);  // kept for its buffers (a failed refine left it as it was)
    return;
  }
  spare_ = std::move(live_);
  live_ = std::move(b.live);
  show_all(screen);
}

}  // namespace sketch::viewer
