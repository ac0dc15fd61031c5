// What a canvas's size costs: the almond (its outline and 14 shading strokes, drawn on a
// 1024×768 canvas and mapped onto each) built whole at 1024×768, 1920×1080 and 3840×2160,
// with every cell meshed (uniform) and with the adaptive mesh (--adaptive 0.3).
//
//   BM_Build/<canvas>/<adaptive>  build_model in this process, warm (its buffers made by
//                                 an earlier build), median of the repetitions
//   counters: triangles; cold_ms and peak_MB — one build in a child forked before any
//             build here, as `sketch mesh` makes it (first-touch page faults and all),
//             and its peak RSS;
//             <stage>_ms — the last warm build's stages (Model::timings);
//             deviation_px (adaptive) — the largest |z| between the adaptive and the
//             uniform surface, shading included, sampled every half pixel off the nodes
//             (tests/support/surface_samples.hpp).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "sketch/model.hpp"
#include "sketch/session.hpp"
#include "support/surface_samples.hpp"

using namespace sketch;

namespace {

constexpr CanvasSize kCanvases[] = {{1024, 768}, {1920, 1080}, {3840, 2160}};

ModelParams params_for(int canvas, bool adaptive) {
  ModelParams p;
  p.canvas = kCanvases[canvas];
  p.inflate.adaptive_error_px = adaptive ? 0.3 : 0;
  return p;
}

const Session& almond() {
  static const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/almond.jsonl");
  return s;
}

// One cold build in a child: its wall time (ms) and peak RSS (MB).
std::pair<double, double> cold_build(const ModelParams& p) {
  int fds[2];
  if (pipe(fds) != 0) return {-1, -1};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const auto t0 = std::chrono::steady_clock::now();
    const Model m = build_model(almond(), p);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(m.mesh.triangles.data());
    [[maybe_unused]] auto n = write(fds[1], &ms, sizeof ms);
    _exit(0);
  }
  close(fds[1]);
  double ms = -1;
  [[maybe_unused]] auto n = read(fds[0], &ms, sizeof ms);
  close(fds[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  return {ms, ru.ru_maxrss / 1024.0};
}

// Each configuration's cold build, made before the benchmarks (whose builds leave the
// process's heap large) run.
std::pair<double, double> cold[3][2];

void BM_Build(benchmark::State& state) {
  const int canvas = static_cast<int>(state.range(0));
  const bool adaptive = state.range(1) != 0;
  const ModelParams p = params_for(canvas, adaptive);
  const auto [cold_ms, peak_mb] = cold[canvas][adaptive];
  std::size_t triangles = 0;
  std::vector<StageTime> stages;
  for (auto _ : state) {
    const Model m = build_model(almond(), p);
    triangles = m.mesh.triangles.size();
    stages = m.timings;
    benchmark::DoNotOptimize(m.mesh.triangles.data());
  }
  // The last build's stages (build_model's timings), warm.
  for (const StageTime& t : stages)
    if (t.stage != "inflate") state.counters[t.stage + "_ms"] = t.ms;
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["cold_ms"] = cold_ms;
  state.counters["peak_MB"] = peak_mb;
  if (adaptive) {
    const Model a = build_model(almond(), p), u = build_model(almond(), params_for(canvas, false));
    const auto su = test::samples_between_nodes(u.mesh, 2.0);
    const auto sa = test::SurfaceSamples(a.mesh, su.x0, su.y0, su.step, su.nx, su.ny);
    state.counters["deviation_px"] = test::deviation(su, sa).largest;
  }
  state.SetLabel(std::to_string(kCanvases[canvas].width) + "x" + std::to_string(kCanvases[canvas].height) +
                 (adaptive ? " adaptive 0.3" : " uniform"));
}

}  // namespace

BENCHMARK(BM_Build)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

int main(int argc, char** argv) {
  almond();
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < 2; ++a) cold[c][a] = cold_build(params_for(c, a != 0));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
