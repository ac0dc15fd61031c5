// Shading: SFS pixel-iterations per second on the 1024×768 canvas (the target:
// ≥ 300 M/s; a straightforward C version of the reference does ~50 M/s), brush
// rasterization, and the whole pipeline silhouette + shading → shaded mesh (≤ 0.5 s).
#include <benchmark/benchmark.h>

#include <cmath>

#include "sketch/model.hpp"
#include "sketch/shading/sfs.hpp"
#include "sketch/trimesh.hpp"
#include "support/shapes.hpp"

using namespace sketch;

namespace {

Image test_canvas() {
  Image e(1024, 768, 1.0f);
  for (int y = 0; y < e.height; ++y)
    for (int x = 0; x < e.width; ++x)
      e.at(x, y) = static_cast<float>(0.5 + 0.5 * std::sin(x * 0.05) * std::cos(y * 0.07));
  return e;
}

void BM_TsaiShah(benchmark::State& state) {
  const Image e = test_canvas();
  SfsParams p;
  p.light = {1, 1, 1};
  p.iterations = static_cast<int>(state.range(1));
  p.precision = state.range(0) == 64 ? Precision::f64 : Precision::f32;
  SfsSolver solver;  // buffers reused between solves, as in live preview
  for (auto _ : state) benchmark::DoNotOptimize(solver.solve(e, p));
  state.counters["px-it/s"] = benchmark::Counter(double(e.width) * e.height * p.iterations * state.iterations(),
                                                 benchmark::Counter::kIsRate);
}

// The reference loop as a straightforward scalar transcription (for the ratio).
void BM_TsaiShahScalarReference(benchmark::State& state) {
  const Image e = test_canvas();
  const int W = e.width, H = e.height, iters = 10;
  const double ps = 1, qs = 1, wn = 1e-8;
  std::vector<double> z0(W * H, 0), z1(W * H), s0(W * H, 1), s1(W * H);
  for (auto _ : state) {
    for (int it = 0; it < iters; ++it) {
      for (int i = 0; i < H; ++i)
        for (int j = 0; j < W; ++j) {
          double p = 0, q = 0;
          if (i > 0 && j > 0) p = z0[i * W + j] - z0[i * W + j - 1], q = z0[i * W + j] - z0[(i - 1) * W + j];
          double pq = 1 + p * p + q * q, pqs = 1 + ps * ps + qs * qs;
          double r = (1 + p * ps + q * qs) / (std::sqrt(pq) * std::sqrt(pqs));
          double f = e.pixels[i * W + j] - (r > 0 ? r : 0);
          double df = -((ps + qs) / (std::sqrt(pq) * std::sqrt(pqs)) -
                        (p + q) * (1 + p * ps + q * qs) / (std::sqrt(pq * pq * pq) * std::sqrt(pqs)));
          double k = s0[i * W + j] * df / (wn + s0[i * W + j] * df * df);
          s1[i * W + j] = (1 - k * df) * s0[i * W + j];
          z1[i * W + j] = z0[i * W + j] - k * f;
        }
      std::swap(z0, z1);
      std::swap(s0, s1);
    }
    benchmark::DoNotOptimize(z0.data());
  }
  state.counters["px-it/s"] =
      benchmark::Counter(double(W) * H * iters * state.iterations(), benchmark::Counter::kIsRate);
}

Session shaded_session() {
  test::SessionBuilder b;
  b.stroke(test::ellipse({512, 384}, 400, 300));
  for (int k = 0; k < 20; ++k) {
    std::vector<Vec2> line;
    for (int i = 0; i <= 300; ++i) line.push_back({220 + 2.0 * i, 180 + 20.0 * k + 8 * std::sin(i * 0.1)});
    b.stroke(line, Phase::shading, Tool::pen, 0.8);
  }
  return b.session;
}

void BM_ShadingCanvas(benchmark::State& state) {
  const Session s = shaded_session();
  const auto strokes = shading_strokes(s, {});
  for (auto _ : state) benchmark::DoNotOptimize(shading_canvas(strokes, {}, Brush{kBrushMedium}));
}

void BM_FullPipeline(benchmark::State& state) {
  const Session s = shaded_session();
  ModelParams p;
  p.inflate.ic = 0.6;
  std::size_t tris = 0;
  for (auto _ : state) {
    Model m = build_model(s, p);
    tris = m.mesh.triangles.size();
    benchmark::DoNotOptimize(m);
  }
  state.counters["triangles"] = double(tris);
}

}  // namespace

BENCHMARK(BM_TsaiShah)->Args({64, 10})->Args({32, 10})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TsaiShahScalarReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShadingCanvas)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullPipeline)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
