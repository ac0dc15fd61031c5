#include "sketch/indexed_mesh.hpp"

#include <algorithm>
#include <new>
#include <cmath>
#include <numeric>

namespace sketch {

std::uint32_t IndexedMesh::add_vertex(const Vec3& p, std::int8_t side_of_vertex, bool rim) {
  vertices.push_back(p);
  side.push_back(side_of_vertex);
  on_rim.push_back(rim ? 1 : 0);
  return static_cast<std::uint32_t>(vertices.size() - 1);
}

void IndexedMesh::reserve(std::size_t n_vertices, std::size_t n_triangles) {
  vertices.reserve(n_vertices);
  side.reserve(n_vertices);
  on_rim.reserve(n_vertices);
  triangles.reserve(n_triangles);
}

void IndexedMesh::append(const IndexedMesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  side.insert(side.end(), other.side.begin(), other.side.end());
  on_rim.insert(on_rim.end(), other.on_rim.begin(), other.on_rim.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

namespace {

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

MeshReport analyze(const IndexedMesh& mesh) {
  MeshReport r;
  r.vertices = mesh.vertices.size();
  r.triangles = mesh.triangles.size();

  // Each undirected edge of a closed, consistently oriented manifold is the side of
  // exactly two triangles, once in each direction. The half-edges are bucketed by their
  // lower vertex (a counting sort, linear in the triangles) and each small bucket sorted
  // by the higher one, so every edge's half-edges lie side by side.
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++start[std::size_t(std::min(t[k], t[(k + 1) % 3])) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  struct HalfEdge {
    std::uint32_t hi;
    std::uint32_t forward;  // 1 when it runs from the lower vertex to the higher
  };
  std::vector<HalfEdge> half(3 * mesh.triangles.size());
  std::vector<std::uint32_t> next(start.begin(), start.end() - 1);  // each bucket's next free slot
  std::vector<std::uint32_t> parent(nv);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<std::uint8_t> used(nv, 0);

  // The smallest angle is the one with the largest cosine.
  double max_cos = -1;
  bool degenerate = false;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      half[next[std::min(a, b)]++] = {std::max(a, b), a < b ? 1u : 0u};
      used[a] = 1;
      std::uint32_t ra = find_root(parent, a), rb = find_root(parent, b);
      if (ra != rb) parent[ra] = rb;
    }
    const Vec3& p0 = mesh.vertices[t[0]];
    const Vec3& p1 = mesh.vertices[t[1]];
    const Vec3& p2 = mesh.vertices[t[2]];
    const Vec3 a = p1 - p0, b = p2 - p0, c = p2 - p1;
    const Vec3 n = OpenMesh::cross(a, b);
    const double twice_area = n.norm();
    // Squared sides: |a| from p0 to p1, |b| from p0 to p2, |c| from p1 to p2.
    const double la = a.sqrnorm(), lb = b.sqrnorm(), lc = c.sqrnorm();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || twice_area <= 1e-12 * std::max({la, lb, lc})) {
      ++r.degenerate_triangles;
      degenerate = true;
    } else {
      // A triangle's smallest angle faces its shortest side (its cosine the largest): only
      // that one, or those, when sides tie.
      const double shortest = std::min({la, lb, lc});
      if (lc == shortest) max_cos = std::max(max_cos, OpenMesh::dot(a, b) / (std::sqrt(la) * std::sqrt(lb)));  // at p0
      if (lb == shortest) max_cos = std::max(max_cos, -OpenMesh::dot(a, c) / (std::sqrt(la) * std::sqrt(lc)));  // at p1
      if (la == shortest) max_cos = std::max(max_cos, OpenMesh::dot(b, c) / (std::sqrt(lb) * std::sqrt(lc)));  // at p2
    }
    r.area += 0.5 * twice_area;
    r.volume += OpenMesh::dot(p0, OpenMesh::cross(p1, p2)) / 6.0;
  }
  const double min_angle = degenerate ? 0.0 : std::acos(std::clamp(max_cos, -1.0, 1.0));
  std::size_t edges = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    HalfEdge* first = half.data() + start[v];
    HalfEdge* last = half.data() + start[v + 1];
    std::sort(first, last, [](const HalfEdge& x, const HalfEdge& y) { return x.hi < y.hi; });
    for (HalfEdge* i = first; i != last;) {
      HalfEdge* j = i;
      std::uint32_t fwd = 0;
      while (j != last && j->hi == i->hi) fwd += (j++)->forward;
      const std::ptrdiff_t count = j - i;
      ++edges;
      if (count == 1)
        ++r.boundary_edges;
      else if (count > 2)
        ++r.nonmanifold_edges;
      else if (fwd != 1)
        ++r.misoriented_edges;
      i = j;
    }
  }
  std::size_t used_vertices = 0;
  for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v]) continue;
    ++used_vertices;
    if (find_root(parent, v) == v) ++r.components;
  }
  r.euler = static_cast<long>(used_vertices) - static_cast<long>(edges) +
            static_cast<long>(mesh.triangles.size());
  r.min_angle_deg = mesh.triangles.empty() ? 0 : min_angle * 180.0 / M_PI;
  return r;
}

}  // namespace sketch
