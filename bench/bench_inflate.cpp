// Silhouette → mesh: a disk of radius 300 px on the 1024x768 canvas (the targets:
// ≤ 50 ms indexed mesh and ≤ 300 ms with OpenMesh at SLS = TEC = 1; ≤ 5 ms at 4).
#include <benchmark/benchmark.h>

#include "sketch/model.hpp"
#include "sketch/trimesh.hpp"
#include "support/shapes.hpp"

using namespace sketch;

namespace {

Session disk_session() {
  test::SessionBuilder b;
  b.stroke(test::circle({512, 384}, 300));
  return b.session;
}

ModelParams params_for(double step) {
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = step;
  p.inflate.ic = 1.0;
  return p;
}

void BM_Silhouette(benchmark::State& state) {
  const Session s = disk_session();
  for (auto _ : state) benchmark::DoNotOptimize(extract_silhouette(s, {}, 10.0));
}

void BM_InflateIndexed(benchmark::State& state) {
  const double step = static_cast<double>(state.range(0));
  const ModelParams p = params_for(step);
  const Silhouette sil = extract_silhouette(disk_session(), p.canvas, p.silhouette);
  const SweepAxis axis = choose_sweep_axis(sil.loops);
  std::size_t tris = 0;
  for (auto _ : state) {
    IndexedMesh m = inflate_sweep(sil.loops, axis, p.inflate);
    tris = m.triangles.size();
    benchmark::DoNotOptimize(m);
  }
  state.counters["triangles"] = static_cast<double>(tris);
  state.counters["tri/s"] = benchmark::Counter(static_cast<double>(tris) * state.iterations(),
                                               benchmark::Counter::kIsRate);
}

void BM_ToOpenMesh(benchmark::State& state) {
  const ModelParams p = params_for(static_cast<double>(state.range(0)));
  const Model m = build_model(disk_session(), p);
  for (auto _ : state) benchmark::DoNotOptimize(to_trimesh(m.mesh));
  state.counters["tri/s"] =
      benchmark::Counter(static_cast<double>(m.mesh.triangles.size()) * state.iterations(),
                         benchmark::Counter::kIsRate);
}

// Samples → OpenMesh TriMesh with normals: everything but file output.
void BM_SilhouetteToTriMesh(benchmark::State& state) {
  const ModelParams p = params_for(static_cast<double>(state.range(0)));
  const Session s = disk_session();
  std::size_t tris = 0;
  for (auto _ : state) {
    Model m = build_model(s, p);
    TriMesh tm = to_trimesh(m.mesh);
    tris = tm.n_faces();
    benchmark::DoNotOptimize(tm);
  }
  state.counters["triangles"] = static_cast<double>(tris);
  state.counters["tri/s"] = benchmark::Counter(static_cast<double>(tris) * state.iterations(),
                                               benchmark::Counter::kIsRate);
}

// The general method: a five-pointed star of radius 300 px on the 1024×768
// canvas, not monotone; SLS = 1 (default), 2, 4 (live preview). Targets: ≤ 100 ms at the
// default resolution, ≤ 16 ms at the preview setting.
void BM_InflateGeneral(benchmark::State& state) {
  std::vector<Vec2> corners;
  for (int k = 0; k < 10; ++k) {
    const double a = M_PI * k / 5, r = k % 2 ? 130 : 300;
    corners.push_back({512 + r * std::cos(a), 384 + r * std::sin(a)});
  }
  test::SessionBuilder b;
  b.stroke(test::polyline(corners));
  InflateParams p;
  p.sls_px = p.tec_px = static_cast<double>(state.range(0));
  p.ic = 1.0;
  const Silhouette sil = extract_silhouette(b.session, {}, 10.0);
  std::size_t tris = 0;
  for (auto _ : state) {
    IndexedMesh m = inflate_general(sil.loops, p);
    tris = m.triangles.size();
    benchmark::DoNotOptimize(m);
  }
  state.counters["triangles"] = static_cast<double>(tris);
}

// A drawing of several parts: a cat's head, two ears over it, two eyes
// (raised), a mouth (a groove) and four whiskers (tubes), at SLS 1 (default), 2 and 4:
// interpretation and inflation of all parts. Target: within the single outline's times
// above (the star).
void BM_InflateDrawing(benchmark::State& state) {
  test::SessionBuilder b;
  b.stroke(test::circle({512, 430}, 230));
  for (double x : {390.0, 634.0}) b.stroke(test::polyline({{x - 80, 300}, {x, 120}, {x + 80, 300}}));
  b.stroke(test::circle({430, 390}, 30)).stroke(test::circle({594, 390}, 30));
  b.stroke(test::polyline({{450, 520}, {512, 550}, {574, 520}}, false));
  for (double y : {470.0, 500.0}) {
    b.stroke(test::polyline({{300, y}, {160, y - 20}}, false));
    b.stroke(test::polyline({{724, y}, {864, y - 20}}, false));
  }
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = static_cast<double>(state.range(0));
  p.shading.enabled = false;
  std::size_t tris = 0, parts = 0;
  for (auto _ : state) {
    Model m = build_model(b.session, p);
    tris = m.mesh.triangles.size(), parts = m.parts.size();
    benchmark::DoNotOptimize(m);
  }
  state.counters["triangles"] = static_cast<double>(tris);
  state.counters["parts"] = static_cast<double>(parts);
}

}  // namespace

BENCHMARK(BM_InflateDrawing)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InflateGeneral)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Silhouette)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InflateIndexed)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ToOpenMesh)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SilhouetteToTriMesh)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
