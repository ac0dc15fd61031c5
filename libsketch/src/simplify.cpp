// Smaller meshes for sharing (meshoptimizer, Debian's libmeshoptimizer): the front and the
// back half simplified each inside the band of triangles at the rim, which is kept.
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "sketch/export.hpp"
#include "normal_map.hpp"
#include "sketch/trimesh.hpp"

namespace sketch {

namespace {

IndexedMesh simplify_once(const IndexedMesh& mesh, std::size_t max_triangles);

IndexedMesh simplify_once(const IndexedMesh& mesh, std::size_t max_triangles) {
  std::vector<float> pos(mesh.vertices.size() * 3);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) pos[i * 3 + std::size_t(k)] = static_cast<float>(mesh.vertices[i][k]);
  // The band of triangles at the rim stays as it is: the rest of each half is simplified
  // with its border — the band's inner edge — locked, so no collapse can join two rim
  // vertices across a half (where the front and the back would then touch).
  auto on_rim = [&](std::uint32_t v) { return !mesh.on_rim.empty() && mesh.on_rim[v]; };
  std::vector<std::uint32_t> kept;
  std::size_t band = 0;
  for (const Triangle& t : mesh.triangles)
    if (on_rim(t[0]) || on_rim(t[1]) || on_rim(t[2])) kept.insert(kept.end(), t.begin(), t.end()), ++band;
  const std::size_t budget = max_triangles > band ? max_triangles - band : 0;
  const double ratio = double(budget) / double(std::max<std::size_t>(1, mesh.triangles.size() - band));
  for (int half : {1, -1}) {
    std::vector<std::uint32_t> idx;
    for (const Triangle& t : mesh.triangles)
      if (!on_rim(t[0]) && !on_rim(t[1]) && !on_rim(t[2]) && half_of(mesh, t) == half) idx.insert(idx.end(), t.begin(), t.end());
    if (idx.empty()) continue;
    const std::size_t target = std::max<std::size_t>(3, static_cast<std::size_t>(double(idx.size()) * ratio) / 3 * 3);
    std::vector<std::uint32_t> out(idx.size());
    const std::size_t n = meshopt_simplify(out.data(), idx.data(), idx.size(), pos.data(), mesh.vertices.size(),
                                           sizeof(float) * 3, target, 1.0f, meshopt_SimplifyLockBorder, nullptr);
    kept.insert(kept.end(), out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
  }
  // The triangles, less those collapsed to a line, and less fins: a collapse in a thin
  // place can leave two triangles on the same three vertices facing away from each other,
  // which enclose nothing.
  std::vector<Triangle> tris;
  for (std::size_t k = 0; k + 2 < kept.size(); k += 3) {
    const Triangle t{kept[k], kept[k + 1], kept[k + 2]};
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) tris.push_back(t);
  }
  std::map<std::array<std::uint32_t, 3>, int> count;
  for (const Triangle& t : tris) {
    std::array<std::uint32_t, 3> key = t;
    std::sort(key.begin(), key.end());
    ++count[key];
  }
  // Then only the vertices the triangles still use.
  IndexedMesh r;
  std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
  for (const Triangle& t : tris) {
    std::array<std::uint32_t, 3> key = t;
    std::sort(key.begin(), key.end());
    if (count[key] == 2) continue;
    Triangle out;
    for (int q = 0; q < 3; ++q) {
      const std::uint32_t v = t[static_cast<std::size_t>(q)];
      if (remap[v] == UINT32_MAX)
        remap[v] = r.add_vertex(mesh.vertices[v], mesh.side.empty() ? 0 : mesh.side[v], on_rim(v));
      out[static_cast<std::size_t>(q)] = remap[v];
    }
    r.triangles.push_back(out);
  }
  return r;
}

}  // namespace

IndexedMesh simplify(const IndexedMesh& mesh, std::size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles || max_triangles == 0) return mesh;
  // meshoptimizer does not promise a manifold: a collapse now and then folds two fans onto
  // one edge. Such a result is refused and the budget nudged down until one keeps the
  // input's topology (closed, the same pieces and genus); else the input stays.
  const MeshReport before = analyze(mesh);
  for (int attempt = 0; attempt < 12; ++attempt) {
    const auto budget = static_cast<std::size_t>(double(max_triangles) * (1.0 - 0.03 * attempt));
    IndexedMesh s = simplify_once(mesh, budget);
    const MeshReport r = analyze(s);
    if (r.closed_manifold() && r.components == before.components && r.euler == before.euler) return s;
  }
  throw MeshIOError(fmt::format("could not simplify the model to {} triangles and keep it closed", max_triangles));
}

IndexedMesh fit_to_bytes(const IndexedMesh& mesh, MeshFormat format, std::size_t max_bytes) {
  ExportOptions o;
  return fit_to_bytes(mesh, format, max_bytes, o);
}

IndexedMesh fit_to_bytes(const IndexedMesh& mesh, MeshFormat format, std::size_t max_bytes, ExportOptions& o) {
  const std::size_t full = encode_mesh(mesh, format, o).size();
  if (full <= max_bytes) return mesh;
  const bool gltf = format == MeshFormat::glb || format == MeshFormat::gltf;
  o.detail = gltf && o.normal_maps ? &mesh : nullptr;
  o.normal_map_divisor = 1;
  // The size is nearly proportional to the triangles, above a fixed part (the header, the
  // texture, the normal maps): aim by proportion with 3 % to spare, then step down until
  // it fits. The maps go to half and a quarter of the canvas's resolution when they would
  // leave too little for the geometry (a tenth of the budget).
  const std::size_t bare = encode_mesh(IndexedMesh{}, format, o).size();
  if (bare >= max_bytes) throw MeshIOError(fmt::format("cannot fit the model into {} bytes: the file alone takes {}", max_bytes, bare));
  std::size_t smallest = full;
  // Each count's simplification once, whatever the maps' size (they recur).
  std::map<std::size_t, IndexedMesh> simplified;
  auto simplified_to = [&](std::size_t n) -> const IndexedMesh& {
    auto it = simplified.find(n);
    if (it == simplified.end()) it = simplified.emplace(n, simplify(mesh, n)).first;
    return it->second;
  };
  for (int divisor : o.detail ? std::vector<int>{1, 2, 4, 0} : std::vector<int>{1}) {
    // divisor 0: no maps at all (the last resort before giving up).
    if (divisor == 0) o.detail = nullptr;
    o.normal_map_divisor = std::max(1, divisor);
    double want = double(mesh.triangles.size()) * double(max_bytes - bare) / double(full - bare) * 0.97;
    std::size_t fixed = bare, previous = SIZE_MAX;
    // With maps, no fewer triangles than they need (normal_map.hpp): below that the bytes
    // go to geometry, in the pass without maps.
    const double floor = o.detail ? kMapMinShare * double(mesh.triangles.size()) : 4;
    for (int attempt = 0; attempt < 24 && want >= floor; ++attempt) {
      const IndexedMesh* sp = nullptr;
      try {
        sp = &simplified_to(static_cast<std::size_t>(want));
      } catch (const MeshIOError&) {
        // No closed simplification at this count: a smaller one may well be (each
        // attempt collapses differently).
        want *= 0.85;
        continue;
      }
      const IndexedMesh& s = *sp;
      const std::size_t bytes = encode_mesh(s, format, o).size();
      smallest = std::min(smallest, bytes);
      if (bytes <= max_bytes) return s;
      if (s.triangles.size() >= previous) break;  // the rim band's floor: no fewer to be had
      previous = s.triangles.size();
      // What this attempt says the fixed part (maps included) is: aim again with it.
      if (s.triangles.size() > 0) {
        const double per_triangle = double(full - bare) / double(mesh.triangles.size());
        fixed = bytes > std::size_t(per_triangle * double(s.triangles.size())) ? bytes - std::size_t(per_triangle * double(s.triangles.size())) : bare;
        if (fixed + max_bytes / 10 > max_bytes) break;  // the maps leave no room: smaller maps
        const double next = double(max_bytes - fixed) / per_triangle * 0.97;
        want = std::min(want * 0.9, next);
      } else {
        want *= 0.85;
      }
    }
  }
  throw MeshIOError(fmt::format("cannot fit the model into {} bytes and keep it closed: the smallest closed file is {} bytes",
                                max_bytes, smallest));
}

}  // namespace sketch
