#include "mesher.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>

#include "poisson.hpp"

namespace sketch::general {

IndexedMesh mesh_cut_cells(const Grid& g, const Domain& domain, const std::vector<double>& uf,
                           const std::vector<double>& ub, const InflateParams& p, Halves& team,
                           std::vector<double>* vertex_u_out, const BlockLevels* blocks) {
  const std::size_t N = g.inside.size();
  IndexedMesh mesh;
  auto height = [&p](double uu) { return general_height(uu, p); };
  // The mesh, made by halves of the rows on the two threads: a first pass counts each
  // cell row's triangles and new vertices, a second writes them where the counts put them,
  // so the vertex ids and the triangles' order are those of one pass in row order. Vertex
  // ids: front and back (the next one) per inside node in order, then one rim vertex per
  // crossing (or per snapped node), then the cells' own.
  const std::size_t row = std::size_t(g.nx);
  auto node_rows = [&](int half) { return half_of(g.ny, half); };
  auto cell_rows = [&](int half) {
    const auto [j0, j1] = node_rows(half);
    return std::pair(j0, std::min(j1, g.ny - 1));
  };
  std::unique_ptr<std::uint32_t[]> front(new std::uint32_t[N]), rim_h(new std::uint32_t[N]),
      rim_v(new std::uint32_t[N]), snap_v(new std::uint32_t[N]);
  std::size_t half_inside[2] = {0, 0};
  // The nodes with vertices: every inside one, or with blocks those a block or a cell uses.
  auto used = [&](std::size_t k) -> bool {
    return g.inside[k] && (!blocks || blocks->corner[k] || blocks->centre[k]);
  };
  auto count_inside = [&](int half) {
    const auto [j0, j1] = node_rows(half);
    const std::size_t k0 = std::size_t(j0) * row, k1 = std::size_t(j1) * row;
    std::size_t n = 0;
    for (std::size_t k = k0; k < k1; ++k) n += used(k);
    half_inside[half] = n;
    std::fill(rim_h.get() + k0, rim_h.get() + k1, UINT32_MAX);
    std::fill(rim_v.get() + k0, rim_v.get() + k1, UINT32_MAX);
    std::fill(snap_v.get() + k0, snap_v.get() + k1, UINT32_MAX);
  };
  both(team, N, count_inside);
  const std::size_t inside_nodes = half_inside[0] + half_inside[1];
  // Reserved for the most a mesh of this grid can have (a partial cell has two crossings
  // or more and at most two fans of eight triangles a side), so the buffers never move.
  const std::size_t crossings = g.h_edges.size() + g.v_edges.size();
  mesh.reserve(2 * inside_nodes + 5 * crossings, 4 * inside_nodes + 16 * crossings);

  // Rim vertices: one per crossing, or the snapped node's one for every edge at it (made
  // when first used: a snapped node with no inside neighbour has none).
  const auto rim_base = static_cast<std::uint32_t>(2 * inside_nodes);
  std::vector<Vec2> rim_at;  // by id − rim_base
  rim_at.reserve(crossings);
  auto rim_vertex = [&](Vec2 at) {
    rim_at.push_back(at);
    return static_cast<std::uint32_t>(rim_base + rim_at.size() - 1);
  };
  auto make_rim = [&](std::size_t k, std::size_t other, Vec2 crossing, std::uint32_t& vertex) {
    const std::size_t s = g.snapped(k) ? k : g.snapped(other) ? other : N;
    if (s == N) return void(vertex = rim_vertex(crossing));
    if (snap_v[s] == UINT32_MAX) snap_v[s] = rim_vertex(g.snap(s));
    vertex = snap_v[s];
  };
  // The edges with a crossing in order, the horizontal one of a node before its vertical.
  const std::size_t H = g.h_edges.size(), V = g.v_edges.size();
  for (std::size_t a = 0, b = 0; a < H || b < V;) {
    const std::size_t k = std::min(a < H ? g.h_edges[a] : SIZE_MAX, b < V ? g.v_edges[b] : SIZE_MAX);
    const int i = static_cast<int>(k % row), j = static_cast<int>(k / row);
    if (a < H && g.h_edges[a] == k) make_rim(k, k + 1, {g.cross_h[k], g.y(j)}, rim_h[k]), ++a;
    if (b < V && g.v_edges[b] == k) make_rim(k, k + row, {g.x(i), g.cross_v[k]}, rim_v[k]), ++b;
  }
  const auto cell_base = static_cast<std::uint32_t>(rim_base + rim_at.size());

  // One cell (i, j): its triangles and its own vertices, through `out` (counted or written).
  struct Item {
    std::uint32_t f, b;  // front and back vertex (equal for rim vertices)
    bool rim;
    double x, y, uf, ub;
  };
  auto cell = [&](int i, int j, auto& out, std::vector<Item>& poly) {
    const std::size_t k0 = g.id(i, j);
    // Corners counter-clockwise (x right, y up), with the crossings of the edges between.
    const std::size_t corner[4] = {k0, k0 + 1, k0 + row + 1, k0 + row};
    const int n_in = g.inside[corner[0]] + g.inside[corner[1]] + g.inside[corner[2]] + g.inside[corner[3]];
    if (n_in == 0) return;
    if (n_in == 4) {  // a whole cell: two triangles a side
      const std::uint32_t f0 = front[corner[0]], f1 = front[corner[1]], f2 = front[corner[2]], f3 = front[corner[3]];
      out.triangle({f0, f1, f2}), out.triangle({f0 + 1, f2 + 1, f1 + 1});
      out.triangle({f0, f2, f3}), out.triangle({f0 + 1, f3 + 1, f2 + 1});
      return;
    }
    auto add_tri = [&](const Item& a, const Item& b, const Item& c) {
      out.triangle({a.f, b.f, c.f});  // counter-clockwise in the plane: normal +z
      out.triangle({a.b, c.b, b.b});  // mirrored
    };
    const int ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
    poly.clear();
    for (int q = 0; q < 4; ++q) {
      const std::size_t k = corner[q];
      if (g.inside[k]) poly.push_back({front[k], front[k] + 1, false, g.x(ci[q]), g.y(cj[q]), uf[k], ub[k]});
      std::uint32_t rv = UINT32_MAX;
      switch (q) {
        case 0: rv = rim_h[k0]; break;
        case 1: rv = rim_v[k0 + 1]; break;
        case 2: rv = rim_h[k0 + row]; break;
        case 3: rv = rim_v[k0]; break;
      }
      // The two edges at a snapped corner bring its one rim vertex twice: keep it once.
      if (rv != UINT32_MAX && (poly.empty() || !poly.back().rim || poly.back().f != rv)) {
        const Vec2 at = rim_at[rv - rim_base];  // where the crossing (or the snapped node) is
        poly.push_back({rv, rv, true, at.x, at.y, 0.0, 0.0});
      }
    }
    if (poly.size() > 1 && poly.front().rim && poly.back().rim && poly.front().f == poly.back().f) poly.pop_back();
    auto fan = [&](const Item* pg, std::size_t n) {
      // A convex polygon (points on the cell's boundary, in order), fanned from its
      // centroid so no triangle is degenerate when points are collinear on one side.
      Item c{0, 0, false, 0, 0, 0, 0};
      for (std::size_t q = 0; q < n; ++q) c.x += pg[q].x, c.y += pg[q].y, c.uf += pg[q].uf, c.ub += pg[q].ub;
      const double dn = double(n);
      c.x /= dn, c.y /= dn, c.uf /= dn, c.ub /= dn;
      c.f = out.vertex(Vec3(c.x, c.y, height(c.uf)), +1, c.uf);
      c.b = out.vertex(Vec3(c.x, c.y, -height(c.ub)), -1, c.ub);
      for (std::size_t q = 0; q < n; ++q) add_tri(c, pg[q], pg[(q + 1) % n]);
    };
    const bool saddle = n_in == 2 && g.inside[corner[0]] == g.inside[corner[2]];
    if (saddle && !domain.contains({g.x(i) + 0.5 * g.h, g.y(j) + 0.5 * g.h})) {
      // Two separate corners: two triangles around them, each inside corner with the two
      // crossings beside it, in the cell's order.
      Item two[2][3];
      int m = 0;
      for (std::size_t q = 0; q < poly.size(); ++q) {
        if (poly[q].rim) continue;
        if (m == 2) break;
        two[m][0] = poly[(q + poly.size() - 1) % poly.size()], two[m][1] = poly[q], two[m][2] = poly[(q + 1) % poly.size()];
        ++m;
      }
      fan(two[0], 3);
      fan(two[1], 3);
      return;
    }
    fan(poly.data(), poly.size());
  };

  // A block of cells (adaptive.hpp): two triangles a side over its corners, or a fan from
  // its centre node over the points on its sides.
  auto block = [&](int i, int j, int s, auto& out, std::vector<std::size_t>& ring) {
    block_boundary(g, *blocks, i, j, s, ring);
    const std::size_t n = ring.size();
    if (n == 4) {
      const std::uint32_t f0 = front[ring[0]], f1 = front[ring[1]], f2 = front[ring[2]], f3 = front[ring[3]];
      out.triangle({f0, f1, f2}), out.triangle({f0 + 1, f2 + 1, f1 + 1});
      out.triangle({f0, f2, f3}), out.triangle({f0 + 1, f3 + 1, f2 + 1});
      return;
    }
    const std::uint32_t c = front[g.id(i + s / 2, j + s / 2)];
    for (std::size_t q = 0; q < n; ++q) {
      const std::uint32_t a = front[ring[q]], b = front[ring[(q + 1) % n]];
      out.triangle({c, a, b}), out.triangle({c + 1, b + 1, a + 1});
    }
  };
  // Cell (i, j): its own mesh, its block's when it is a block's first cell, or nothing.
  auto any = [&](int i, int j, auto& out, std::vector<Item>& poly, std::vector<std::size_t>& ring) {
    if (blocks) {
      if (const int k = blocks->at(i, j)) {
        const int s = 1 << k;
        if ((i & (s - 1)) == 0 && (j & (s - 1)) == 0) block(i, j, s, out, ring);
        return;
      }
    }
    cell(i, j, out, poly);
  };

  // Pass 1: each cell row's triangles and new vertices. Beside it, the inside nodes'
  // vertices (their ids known from the halves' counts).
  mesh.vertices.resize(cell_base), mesh.side.resize(cell_base), mesh.on_rim.resize(cell_base);
  // Each vertex's u (0 on the rim), for reheight, when asked for.
  std::vector<double> u_of;
  if (vertex_u_out) u_of.reserve(2 * inside_nodes + 5 * crossings), u_of.resize(cell_base, 0.0);
  double* const vertex_u = vertex_u_out ? u_of.data() : nullptr;
  std::vector<std::size_t> row_tris(std::size_t(g.ny) + 1, 0), row_verts(std::size_t(g.ny) + 1, 0);
  struct Count {
    std::size_t triangles = 0, vertices = 0;
    std::uint32_t vertex(const Vec3&, std::int8_t, double) { return static_cast<std::uint32_t>(vertices++); }
    void triangle(const Triangle&) { ++triangles; }
  };
  auto first_pass = [&](int half) {
    const auto [j0, j1] = node_rows(half);
    auto id = static_cast<std::uint32_t>(half == 0 ? 0 : 2 * half_inside[0]);
    for (int j = j0; j < j1; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t k = g.id(i, j);
        if (!used(k)) {
          front[k] = UINT32_MAX;
          continue;
        }
        front[k] = id;
        mesh.vertices[id] = Vec3(g.x(i), g.y(j), height(uf[k])), mesh.side[id] = +1, mesh.on_rim[id] = 0;
        mesh.vertices[id + 1] = Vec3(g.x(i), g.y(j), -height(ub[k])), mesh.side[id + 1] = -1, mesh.on_rim[id + 1] = 0;
        if (vertex_u) vertex_u[id] = uf[k], vertex_u[id + 1] = ub[k];
        id += 2;
      }
    const auto [c0, c1] = cell_rows(half);
    std::vector<Item> poly;
    std::vector<std::size_t> ring;
    for (int j = c0; j < c1; ++j) {
      Count n;
      for (int i = 0; i + 1 < g.nx; ++i) any(i, j, n, poly, ring);
      row_tris[std::size_t(j) + 1] = n.triangles, row_verts[std::size_t(j) + 1] = n.vertices;
    }
  };
  both(team, N, first_pass);
  for (std::size_t r = 0; r < rim_at.size(); ++r) {
    const std::size_t v = rim_base + r;
    mesh.vertices[v] = Vec3(rim_at[r].x, rim_at[r].y, 0), mesh.side[v] = 0, mesh.on_rim[v] = 1;
  }
  for (std::size_t j = 0; j < std::size_t(g.ny); ++j) row_tris[j + 1] += row_tris[j], row_verts[j + 1] += row_verts[j];
  const std::size_t total_vertices = cell_base + row_verts.back();
  mesh.vertices.resize(total_vertices), mesh.side.resize(total_vertices), mesh.on_rim.resize(total_vertices);
  if (vertex_u_out) u_of.resize(total_vertices);
  mesh.triangles.resize(row_tris.back());

  // Pass 2: the cells, the rows split where half the triangles are.
  struct Write {
    IndexedMesh& mesh;
    std::uint32_t next;  // vertex
    std::size_t at;      // triangle
    double* vertex_u;
    std::uint32_t vertex(const Vec3& p, std::int8_t side, double u) {
      mesh.vertices[next] = p, mesh.side[next] = side, mesh.on_rim[next] = 0;
      if (vertex_u) vertex_u[next] = u;
      return next++;
    }
    void triangle(const Triangle& t) { mesh.triangles[at++] = t; }
  };
  const int split = static_cast<int>(std::lower_bound(row_tris.begin(), row_tris.end(), row_tris.back() / 2) - row_tris.begin());
  auto second_pass = [&](int half) {
    const int j0 = half == 0 ? 0 : std::min(split, g.ny - 1), j1 = half == 0 ? std::min(split, g.ny - 1) : g.ny - 1;
    Write out{mesh, static_cast<std::uint32_t>(cell_base + row_verts[std::size_t(j0)]), row_tris[std::size_t(j0)], vertex_u};
    std::vector<Item> poly;
    std::vector<std::size_t> ring;
    for (int j = j0; j < j1; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) any(i, j, out, poly, ring);
  };
  both(team, N, second_pass);
  if (vertex_u_out) *vertex_u_out = std::move(u_of);
  return mesh;
}

}  // namespace sketch::general
