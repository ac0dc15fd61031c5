// Any bytes as a drawing: strokes of points in a 0–255 square (each stroke: a count byte,
// then that many x, y byte pairs), as a Quick, Draw! drawing would give them — scribbles,
// self-touching and overlapping outlines, dots, retraced lines. Every input must give a
// closed, oriented 2-manifold that OpenMesh takes whole, or a one-line ModelError: never
// a crash, a hang, a non-manifold mesh or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sketch/model.hpp"
#include "sketch/quickdraw.hpp"
#include "sketch/trimesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketch;
  if (size < 3 || size > 4096) return 0;
  std::string json = "{\"word\":\"fuzz\",\"drawing\":[";
  std::size_t pos = 0, strokes = 0;
  while (pos < size && strokes < 24) {
    const std::size_t count = data[pos] % 64 + 1;
    ++pos;
    const std::size_t n = std::min<std::size_t>(count, (size - pos) / 2);
    if (n == 0) break;
    std::string xs, ys;
    for (std::size_t k = 0; k < n; ++k, pos += 2) {
      xs += (k ? "," : "") + std::to_string(data[pos]);
      ys += (k ? "," : "") + std::to_string(data[pos + 1]);
    }
    json += (strokes++ ? ",[[" : "[[") + xs + "],[" + ys + "]]";
  }
  json += "]}";
  if (strokes == 0) return 0;
  QuickDrawing d;
  try {
    d = read_quickdraw(json);
  } catch (const InputError&) {
    return 0;
  }
  ModelParams p;
  p.canvas = {256, 192};  // small grids: many inputs a second; the drawing still spans ~160 px
  p.silhouette.irc_px = 3;
  p.inflate.sls_px = p.inflate.tec_px = 1.5;
  p.shading.enabled = false;
  Model m;
  try {
    m = build_model(d.session, p);
  } catch (const ModelError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) __builtin_trap();
    return 0;
  }
  if (!analyze(m.mesh).closed_manifold()) __builtin_trap();
  try {
    (void)to_trimesh(m.mesh);
  } catch (const std::exception&) {
    __builtin_trap();  // OpenMesh refused a face: not a manifold after all
  }
  return 0;
}
