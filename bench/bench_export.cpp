// Writing a model of about 1 M triangles in every format, against writing the same number
// of bytes with one write(2) to the same folder — the disk's own speed, measured in the
// same run (the targets: binary formats within 3× of it, text formats within 12×).
// BM_FitToBytes/N: the fish with its ink (505 k triangles) fitted into a GLB of N bytes
// with its normal maps (`sketch mesh --max-bytes N`'s fit_model_to_bytes, in memory).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "sketch/export.hpp"
#include "sketch/model.hpp"
#include "sketch/session.hpp"
#include "support/shapes.hpp"

using namespace sketch;

namespace {

const IndexedMesh& million() {
  static const IndexedMesh m = [] {
    test::SessionBuilder b;
    b.stroke(test::circle({512, 384}, 330));
    ModelParams p;
    p.inflate.sls_px = p.inflate.tec_px = 1;
    p.shading.enabled = false;
    return build_model(b.session, p).mesh;
  }();
  return m;
}

const std::string kDir = std::filesystem::temp_directory_path() / "sketch-bench-export";

void BM_Export(benchmark::State& state, MeshFormat format) {
  const IndexedMesh& m = million();
  std::filesystem::create_directories(kDir);
  const std::string path = kDir + "/model" + extension_of(format);
  std::size_t bytes = 0;
  for (auto _ : state) {
    export_mesh(m, path);
    bytes = std::filesystem::file_size(path);
  }
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(bytes) * state.iterations() / 1e6, benchmark::Counter::kIsRate);
}

// The floor: the same bytes (the format's file size) in one write(2), to a new file.
void BM_SingleWrite(benchmark::State& state, MeshFormat format) {
  const std::size_t n = encode_mesh(million(), format).size();
  const std::string buf(n, 'x');
  std::filesystem::create_directories(kDir);
  const std::string path = kDir + "/raw" + extension_of(format);
  for (auto _ : state) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::size_t left = n;
    const char* p = buf.data();
    while (left) {
      const ssize_t w = ::write(fd, p, left);
      if (w <= 0) break;
      p += w, left -= static_cast<std::size_t>(w);
    }
    ::close(fd);
  }
  state.counters["MB"] = static_cast<double>(n) / 1e6;
}

}  // namespace

BENCHMARK_CAPTURE(BM_SingleWrite, obj, MeshFormat::obj)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Export, obj, MeshFormat::obj)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SingleWrite, off, MeshFormat::off)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Export, off, MeshFormat::off)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SingleWrite, ply, MeshFormat::ply)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Export, ply, MeshFormat::ply)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SingleWrite, stl, MeshFormat::stl)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Export, stl, MeshFormat::stl)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SingleWrite, glb, MeshFormat::glb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Export, glb, MeshFormat::glb)->Unit(benchmark::kMillisecond);
void BM_FitToBytes(benchmark::State& state) {
  static const Session fish = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/fish.jsonl");
  static const ModelParams params;
  static const Model full = build_model(fish, params);
  const auto budget = static_cast<std::size_t>(state.range(0));
  std::size_t bytes = 0, triangles = 0;
  for (auto _ : state) {
    ExportOptions o;
    o.canvas_width = params.canvas.width, o.canvas_height = params.canvas.height;
    const IndexedMesh m = fit_model_to_bytes(fish, params, full.mesh, MeshFormat::glb, budget, o);
    bytes = encode_mesh(m, MeshFormat::glb, o).size();
    triangles = m.triangles.size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_FitToBytes)->Arg(3000000)->Arg(1000000)->Arg(300000)->Unit(benchmark::kMillisecond)->Iterations(2);

BENCHMARK_MAIN();
