// The model following the pen, headless: each gallery session replayed sample
// by sample at its recorded timing through the viewer's model core (sketch/live.hpp), on
// a virtual clock where a sample waits while the previous work runs. Latency is from a
// sample's time to "mesh ready for upload":
//   shade_*   — a shading sample: its stamp on the canvas, the depth, the height field and
//               the vertices over it (LiveModel::extend_ink), every sample processed;
//   outline_* — a silhouette sample: the coarse preview (SLS 4, the open stroke closed)
//               rebuilt from everything drawn so far, samples that arrive meanwhile shown
//               by the next build (as the viewer coalesces them per frame);
//   lift_*    — an outline stroke's pen lift: the full-resolution model (SLS 1) with the
//               ink already drawn (LiveModel::set_session); what it leaves running for
//               the ink (LiveModel::settle) delays the next ink sample or lift instead.
//               A preview still in flight is stopped, as the viewer stops it (its
//               stop_token): the lift starts when it has ended, measured by running that
//               preview again on another thread and stopping it as far into its run; its
//               samples, and those no preview took, are shown by the full model (counted
//               here, not as outline samples);
//   edit_*    — after the whole session: undo of the last stroke, redo, then a change of
//               the brush, the carving depth, the light and IC, one after another (each
//               kept), each the model of the whole drawing again (set_params, set_session
//               on the same LiveModel).
//   refine_*  — on a canvas larger than the live model's (live_params, sketch/live.hpp: the
//               lifts and edits above are on its grid, 3.25 px at 3840 × 2160), the model
//               at SLS 1 of the whole session once drawn, as the viewer builds it when the
//               pen rests (a LiveModel of its own, kept across the sessions), timed alone.
// BENCH_LIVE_CANVAS=WxH draws the sessions onto another canvas (a pen display's);
// BENCH_LIVE_EXACT=1 keeps the live model at SLS 1 there (the viewer before the live grid).
// Counters: p50, p99 and max per kind, over every sample of every gallery example; the
// page faults after the warm-up (each ~10 µs on a virtual machine, in the middle of an update).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <future>
#include <memory>
#include <stop_token>
#include <string>
#include <nlohmann/json.hpp>

#include "sketch/huge_pages.hpp"
#include "sketch/live.hpp"
#include "sketch/shading/canvas.hpp"
#include "stats.hpp"

using namespace sketch;
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// The process's first-touch page faults so far (every thread's): where a stage's time
// goes on a virtual machine when it writes memory no build wrote before.
long minor_faults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

// The viewer stops the outline preview in flight when the pen lifts: how long the preview
// of `drawn` (its current stroke cut to `samples`) takes to end when stopped `into` ms into
// its run, measured on another thread (this one waits, as the lift would).
double stopped_preview(Session drawn, std::size_t samples, const ModelParams& preview, double into) {
  drawn.strokes.back().samples.resize(samples);
  std::stop_source stop;
  std::atomic<bool> running{false};
  auto run = std::async(std::launch::async, [&] {
    running.store(true);
    try {
      benchmark::DoNotOptimize(build_model(drawn, preview, {}, stop.get_token()));
    } catch (const ModelError&) {
    }
  });
  while (!running.load()) {
  }
  // (From its start: the viewer's preview thread is running already, its start no part of
  // the lift.)
  const auto a = Clock::now();
  while (ms(a, Clock::now()) < into && run.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
  }
  const auto b = Clock::now();
  stop.request_stop();
  run.wait();
  return ms(b, Clock::now());
}

struct Example {
  std::string name;
  double ic = 0.6, thickness = 0;
};

std::vector<Example> gallery() {
  std::ifstream in(std::string(SKETCH_SOURCE_DIR) + "/examples/gallery.json");
  const auto j = nlohmann::json::parse(in);
  std::vector<Example> out;
  for (const auto& e : j["examples"]) out.push_back({e["name"], e.value("ic", 0.6), e.value("thickness", 0.0)});
  return out;
}

using bench::percentile;

// BENCH_LIVE_CANVAS=WxH: the canvas the sessions are drawn onto (default 1024x768).
CanvasSize canvas_from(const char* text) {
  CanvasSize c;
  if (std::sscanf(text, "%dx%d", &c.width, &c.height) != 2 || c.width < 16 || c.height < 16) {
    std::fprintf(stderr, "BENCH_LIVE_CANVAS must be WxH, e.g. 1920x1080\n");
    std::exit(2);
  }
  return c;
}

void BM_Live(benchmark::State& state) {
  keep_freed_memory();  // as the viewer's process does (sketch/huge_pages.hpp)
  bool warm = false;
  long warm_faults = 0;  // the page faults by the end of the warm-up
  std::unique_ptr<LiveModel> kept, refined;
  std::vector<double> shade, outline, lift, edit, refine;
  double live_sls = 1;
  for (auto _ : state) {
    shade.clear(), outline.clear(), lift.clear(), edit.clear(), refine.clear();
    for (const Example& ex : gallery()) {
      const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/" + ex.name + ".jsonl");
      ModelParams exact;
      if (const char* c = std::getenv("BENCH_LIVE_CANVAS")) exact.canvas = canvas_from(c);
      exact.inflate.ic = ex.ic;
      if (ex.thickness > 0) exact.inflate.thickness_px = ex.thickness;
      const char* keep_exact = std::getenv("BENCH_LIVE_EXACT");
      // The live model's parameters (the viewer's scheduler gives it these).
      const ModelParams full = keep_exact && std::string(keep_exact) == "1" ? exact : live_params(exact);
      live_sls = full.inflate.sls_px;
      const ModelParams preview = outline_preview(exact);
      if (!warm) LiveModel::warm_up(full), warm = true, warm_faults = minor_faults();  // as the viewer does at start
      // One live model for every drawing, as the viewer keeps it (its buffers stay).
      if (!kept) kept = std::make_unique<LiveModel>(full);
      LiveModel& live = *kept;
      live.set_params(full);
      Session so_far = s;
      so_far.strokes.clear();
      double busy_until = -1e300;  // virtual ms
      // The work a lift leaves running for the ink on the other threads (the vertex index
      // and the masks, LiveModel::settle), in virtual time: the next ink sample or lift
      // waits for it.
      double settled_at = -1e300;
      for (const Stroke& st : s.strokes) {
        so_far.strokes.push_back(st);
        so_far.strokes.back().samples.clear();
        Stroke& cur = so_far.strokes.back();
        const bool ink = st.phase == Phase::shading;
        const CanvasMapping map = canvas_mapping(s.device(st.device), full.canvas);
        std::vector<double> waiting;    // outline samples not yet shown
        std::vector<double> in_flight;  // the latencies of the preview in flight's samples, once shown
        double preview_started = 0;     // virtual ms
        std::size_t preview_samples = 0;  // of the current stroke, in the preview in flight
        for (std::size_t k = 0; k < st.samples.size(); ++k) {
          const Sample& smp = st.samples[k];
          const double t = smp.t_us / 1000.0;
          cur.samples.push_back(smp);
          if (ink) {
            if (!live.has_model()) continue;
            const double start = std::max({t, busy_until, settled_at});
            const auto a = Clock::now();
            const Vec2 p = map(smp.x, smp.y);
            if (k == 0) live.begin_ink(st.tool == Tool::eraser, p, smp.pressure);
            else live.extend_ink(p, smp.pressure);
            busy_until = start + ms(a, Clock::now());
            shade.push_back(busy_until - t);
            if (const char* v = std::getenv("BENCH_LIVE_VERBOSE"); v && std::string(v) == "2" && busy_until - t > 16.7)
              std::fprintf(stderr, "%s shade sample %zu: %.1f ms (waited %.1f)%s, %zu vertices\n", ex.name.c_str(), k,
                           busy_until - t, start - t, live.last().renormalized ? ", renormalized" : "", live.last().vertices);
          } else {
            waiting.push_back(t);
            if (t < busy_until) continue;  // shown by the next build
            outline.insert(outline.end(), in_flight.begin(), in_flight.end());  // the last preview was shown
            const auto a = Clock::now();
            try {
              benchmark::DoNotOptimize(build_model(so_far, preview));
            } catch (const ModelError&) {
            }
            preview_started = t, preview_samples = cur.samples.size();
            busy_until = t + ms(a, Clock::now());
            in_flight.clear();
            for (double w : waiting) in_flight.push_back(busy_until - w);
            waiting.clear();
          }
        }
        if (ink) {
          live.end_ink();
        } else {
          // Pen lift: the full model, with the ink drawn so far.
          const double t = st.samples.empty() ? 0 : st.samples.back().t_us / 1000.0;
          if (busy_until > t) {
            busy_until = t + stopped_preview(so_far, preview_samples, preview, t - preview_started);
          } else {
            outline.insert(outline.end(), in_flight.begin(), in_flight.end());
          }
          in_flight.clear(), waiting.clear();
          const double start = std::max({t, busy_until, settled_at});
          const long faults = minor_faults();
          const auto a = Clock::now();
          live.set_session(so_far);
          const auto b = Clock::now();
          const long lift_faults = minor_faults() - faults;
          busy_until = start + ms(a, b);
          lift.push_back(busy_until - t);
          live.settle();
          settled_at = busy_until + ms(b, Clock::now());
          if (std::getenv("BENCH_LIVE_VERBOSE")) {
            std::fprintf(stderr, "%s lift %.1f ms (waited %.1f):", ex.name.c_str(), busy_until - t, start - t);
            for (const StageTime& st : live.last().outline) std::fprintf(stderr, " %s %.1f", st.stage.c_str(), st.ms);
            std::fprintf(stderr, "; the ink's index and masks %.1f ms later; %ld page faults\n", settled_at - busy_until,
                         lift_faults);
          }
        }
      }
      // The pen rests: the refine, on a model of its own.
      if (full.inflate.sls_px != exact.inflate.sls_px) {
        live.settle();
        if (!refined) refined = std::make_unique<LiveModel>(exact);
        refined->set_params(exact);
        const long faults = minor_faults();
        const auto a = Clock::now();
        refined->set_session(s);
        refine.push_back(ms(a, Clock::now()));
        refined->settle();
        if (std::getenv("BENCH_LIVE_VERBOSE")) {
          std::fprintf(stderr, "%s refine %.1f ms:", ex.name.c_str(), refine.back());
          for (const StageTime& st : refined->last().outline) std::fprintf(stderr, " %s %.1f", st.stage.c_str(), st.ms);
          std::fprintf(stderr, "; %zu triangles (live %zu); %ld page faults\n", refined->model().mesh.triangles.size(),
                       live.model().mesh.triangles.size(), minor_faults() - faults);
        }
      }
      // The edits, each timed alone.
      auto timed = [&](const char* what, const ModelParams& p, const Session& session) {
        live.settle();  // the last edit's leftover work, before this one's clock starts
        const long faults = minor_faults();
        const auto a = Clock::now();
        live.set_params(p);
        try {
          live.set_session(session);
        } catch (const ModelError&) {
          return;  // nothing left to model (the undo took the only outline): the viewer clears
        }
        edit.push_back(ms(a, Clock::now()));
        const long edit_faults = minor_faults() - faults;
        if (std::getenv("BENCH_LIVE_VERBOSE")) {
          std::fprintf(stderr, "%s %s %.1f ms:", ex.name.c_str(), what, edit.back());
          for (const StageTime& st : live.last().outline) std::fprintf(stderr, " %s %.1f", st.stage.c_str(), st.ms);
          std::fprintf(stderr, "%s; %ld page faults\n", live.last().ink_kept ? " (the ink's depth and field kept)" : "",
                       edit_faults);
        }
      };
      Session undone = s;
      if (!undone.strokes.empty()) undone.strokes.pop_back();
      timed("undo", full, undone);
      timed("redo", full, s);
      // One control at a time, each change kept, as a person turns them.
      ModelParams p = full;
      p.shading.brush.radius_px *= 1.5;
      timed("brush", p, s);
      p.shading.apply.depth_px *= 1.5;
      timed("depth", p, s);
      p.shading.sfs.light.x += 0.2;
      timed("light", p, s);
      p.inflate.ic = ex.ic > 0 ? ex.ic + 0.1 : 0.0;
      if (ex.ic == 0) p.inflate.thickness_px = 1.5 * full.inflate.thickness_px;
      timed("ic", p, s);
    }
  }
  state.counters["shade_p50_ms"] = percentile(shade, 0.5);
  state.counters["shade_p99_ms"] = percentile(shade, 0.99);
  state.counters["shade_max_ms"] = percentile(shade, 1.0);
  state.counters["outline_p50_ms"] = percentile(outline, 0.5);
  state.counters["outline_p99_ms"] = percentile(outline, 0.99);
  state.counters["outline_max_ms"] = percentile(outline, 1.0);
  state.counters["lift_p50_ms"] = percentile(lift, 0.5);
  state.counters["lift_p99_ms"] = percentile(lift, 0.99);
  state.counters["lift_max_ms"] = percentile(lift, 1.0);
  state.counters["edit_p50_ms"] = percentile(edit, 0.5);
  state.counters["edit_p99_ms"] = percentile(edit, 0.99);
  state.counters["edit_max_ms"] = percentile(edit, 1.0);
  if (!refine.empty()) {
    state.counters["refine_p50_ms"] = percentile(refine, 0.5);
    state.counters["refine_max_ms"] = percentile(refine, 1.0);
  }
  state.counters["live_sls_px"] = live_sls;
  state.counters["page_faults"] = static_cast<double>(minor_faults() - warm_faults);  // after the warm-up
  state.counters["shade_samples"] = static_cast<double>(shade.size());
  state.counters["outline_samples"] = static_cast<double>(outline.size());
  state.counters["lifts"] = static_cast<double>(lift.size());
  state.counters["edits"] = static_cast<double>(edit.size());
}

}  // namespace

BENCHMARK(BM_Live)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
