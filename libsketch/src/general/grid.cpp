#include "grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <utility>

namespace sketch::general {

Grid::Grid(const Domain& loops, double spacing) : h(spacing) {
  const Box b = loops.bounds();
  // Nodes off the polygon's own coordinates by a hair, so no vertex lies on a grid line.
  x0 = std::floor(b.lx / h) * h - h - 1e-7 * h;
  y0 = std::floor(b.ly / h) * h - h - 1.3e-7 * h;
  nx = static_cast<int>(std::ceil((b.hx - x0) / h)) + 2;
  ny = static_cast<int>(std::ceil((b.hy - y0) / h)) + 2;
  scan(loops);
}

Grid::Grid(const Domain& loops, double spacing, double ox, double oy, int cols, int rows, bool coarse)
    : x0(ox), y0(oy), h(spacing), nx(cols), ny(rows), find_slits(coarse) {
  scan(loops, false);
  if (coarse) cut_slits();
}

void Grid::cut_slits() {
  std::vector<std::size_t> out;
  for (const auto& [a, b] : slits)
    for (std::size_t k : {a, b})
      if (inside[k]) inside[k] = 0, out.push_back(k);
  for (std::size_t k : out) end_edges_at(k);
}

void Grid::end_edges_at(std::size_t s) {
  const std::size_t row = std::size_t(nx);
  const int i = static_cast<int>(s % row), j = static_cast<int>(s / row);
  if (i + 1 < nx) cross_h[s] = inside[s + 1] ? x(i) : kNone;
  if (i > 0) cross_h[s - 1] = inside[s - 1] ? x(i) : kNone;
  if (j + 1 < ny) cross_v[s] = inside[s + row] ? y(j) : kNone;
  if (j > 0) cross_v[s - row] = inside[s - row] ? y(j) : kNone;
}

void Grid::scan(const Domain& loops, bool keep_topology) {
  scan_raw(loops);
  if (!keep_topology) return void(snap_to_outline(loops, false));
  // Snapping keeps the domain's pieces and holes — except where a node is the only link
  // to a diagonal neighbour through a saddle cell. Rare (thin diagonal necks); when it
  // happens, snap again without taking such nodes out. Where no snapped node is such a
  // link (the usual case), the strict snapping would decide every node the same way, so
  // the result is the same whatever the topology says: the two whole-grid counts are
  // made only when it may differ.
  if (!snap_to_outline(loops, false)) return;
  scan_raw(loops);
  const auto before = topology(loops);
  snap_to_outline(loops, false);
  if (topology(loops) != before) {
    scan_raw(loops);
    snap_to_outline(loops, true);
  }
}

void Grid::scan_raw(const Domain& loops) {
  const std::size_t n = std::size_t(nx) * ny;
  inside.assign(n, 0);
  cross_h.assign(n, kNone);
  cross_v.assign(n, kNone);
  h_edges.clear(), v_edges.clear(), slits.clear();
  // The rows' and the columns' lines, each scanned in one pass over the outline's edges.
  std::vector<double> at(std::size_t(std::max(nx, ny)));
  for (int j = 0; j < ny; ++j) at[std::size_t(j)] = y(j);
  const std::span<const double> rows(at.data(), std::size_t(ny)), columns(at.data(), std::size_t(nx));
  loops.crossings(rows, false, [&](std::size_t line, const std::vector<double>& xs) {
    const int j = static_cast<int>(line);  // rows: crossings with y = y(j)
    std::uint8_t* row = &inside[id(0, j)];
    std::size_t c = 0;
    for (int i = 0; i < nx; ++i) {
      while (c < xs.size() && xs[c] < x(i)) ++c;
      row[i] = c % 2;
    }
    // Edge crossings: nodes differ ⇒ an odd number of crossings in between (none: the
    // row scan and the column scan disagree at a vertex — split the edge).
    c = 0;
    for (int i = 0; i + 1 < nx; ++i) {
      while (c < xs.size() && xs[c] < x(i)) ++c;
      if (row[i] == row[i + 1]) {
        if (find_slits && row[i] && c < xs.size() && xs[c] < x(i + 1)) slits.push_back({id(i, j), id(i + 1, j)});
        continue;
      }
      std::size_t e = c;
      while (e < xs.size() && xs[e] < x(i + 1)) ++e;
      cross_h[id(i, j)] = e > c ? (row[i] ? xs[c] : xs[e - 1]) : 0.5 * (x(i) + x(i + 1));
      h_edges.push_back(id(i, j));
    }
  });
  // Columns: every column's crossings with x = x(i) (sorted), then the vertical edges
  // row by row, where the two rows' nodes differ.
  std::vector<std::size_t> start(std::size_t(nx) + 1, 0);
  std::vector<double> all;
  for (int i = 0; i < nx; ++i) at[std::size_t(i)] = x(i);
  loops.crossings(columns, true, [&](std::size_t column, const std::vector<double>& ys) {
    const int i = static_cast<int>(column);
    all.insert(all.end(), ys.begin(), ys.end());
    start[std::size_t(i) + 1] = all.size();
    if (find_slits)
      for (double cy : ys) {
        const int j = static_cast<int>(std::floor((cy - y0) / h));
        if (j >= 0 && j + 1 < ny && inside[id(i, j)] && inside[id(i, j + 1)]) slits.push_back({id(i, j), id(i, j + 1)});
      }
  });
  for (int j = 0; j + 1 < ny; ++j) {
    const std::uint8_t *lo = &inside[id(0, j)], *hi = lo + nx;
    for (int i = 0; i < nx; ++i) {
      if (i + 8 <= nx) {  // eight equal pairs at once: most of the grid
        std::uint64_t a, b;
        std::memcpy(&a, lo + i, 8), std::memcpy(&b, hi + i, 8);
        if (a == b) {
          i += 7;
          continue;
        }
      }
      if (lo[i] == hi[i]) continue;
      const double *b = all.data() + start[std::size_t(i)], *end = all.data() + start[std::size_t(i) + 1];
      const double* c = std::lower_bound(b, end, y(j));
      const double* e = std::lower_bound(c, end, y(j + 1));
      cross_v[id(i, j)] = e > c ? (lo[i] ? *c : *(e - 1)) : 0.5 * (y(j) + y(j + 1));
      v_edges.push_back(id(i, j));
    }
  }
}

std::pair<std::size_t, std::size_t> Grid::topology(const Domain& loops) const {
  std::vector<std::uint32_t> run(inside.size()), parent;
  std::vector<std::uint8_t> value;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = id(i, j);
      if (i == 0 || inside[k] != inside[k - 1]) {
        parent.push_back(static_cast<std::uint32_t>(parent.size()));
        value.push_back(inside[k]);
      }
      run[k] = static_cast<std::uint32_t>(parent.size() - 1);
    }
  auto find = [&](std::uint32_t r) {
    while (parent[r] != r) r = parent[r] = parent[parent[r]];
    return r;
  };
  auto join = [&](std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = id(i, j), up = id(i, j + 1);
      if (inside[k] == inside[up] && (i == 0 || run[k - 1] != run[k] || run[up - 1] != run[up])) join(run[k], run[up]);
      if (i + 1 == nx) continue;
      // A saddle: diagonal corners equal, the other two the other value.
      if (inside[k] == inside[up + 1] && inside[k + 1] == inside[up] && inside[k] != inside[k + 1]) {
        const bool centre = loops.contains({x(i) + 0.5 * h, y(j) + 0.5 * h});
        if (centre == bool(inside[k]))
          join(run[k], run[up + 1]);
        else
          join(run[k + 1], run[up]);
      }
    }
  std::size_t pieces = 0, gaps = 0;
  for (std::uint32_t r = 0; r < parent.size(); ++r)
    if (find(r) == r) ++(value[r] ? pieces : gaps);
  return {pieces, gaps};
}

bool Grid::snap_to_outline(const Domain& loops, bool strict) {
  const double lim = kSnap * h;
  const std::size_t n = inside.size();
  // The nodes at an edge with a crossing (the only ones that can snap), in order, and
  // the nearest crossing on their edges when it is within the limit.
  std::vector<std::size_t> near;
  near.reserve(2 * (h_edges.size() + v_edges.size()));
  for (std::size_t k : h_edges) near.push_back(k), near.push_back(k + 1);
  for (std::size_t k : v_edges) near.push_back(k), near.push_back(k + std::size_t(nx));
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  std::vector<std::pair<std::size_t, Vec2>> nearest;
  for (std::size_t k : near) {
    const int i = static_cast<int>(k % std::size_t(nx)), j = static_cast<int>(k / std::size_t(nx));
    double best = lim;
    Vec2 at{kNone, kNone};
    auto consider = [&](double c, bool horizontal) {
      if (std::isnan(c)) return;
      const double d = std::abs(c - (horizontal ? x(i) : y(j)));
      if (d < best) best = d, at = horizontal ? Vec2{c, y(j)} : Vec2{x(i), c};
    };
    consider(cross_h[k], true);
    if (i > 0) consider(cross_h[k - 1], true);
    consider(cross_v[k], false);
    if (j > 0) consider(cross_v[k - std::size_t(nx)], false);
    if (!std::isnan(at.x)) nearest.push_back({k, at});
  }
  // A snapped node's inside neighbours (E, N, W, S) must be none or one contiguous arc of
  // one to three, and a cell between two of them whose far corner is outside (a saddle
  // once the node is out) must have its centre inside, so the mesher makes it one polygon.
  bool strict_hit = false, differs = false;
  auto one_arc = [&, strict](int i, int j) {
    static constexpr int di[4] = {1, 0, -1, 0}, dj[4] = {0, 1, 0, -1};
    bool nb[4];
    int count = 0, starts = 0;
    for (int q = 0; q < 4; ++q) count += nb[q] = in(i + di[q], j + dj[q]);
    for (int q = 0; q < 4; ++q) starts += nb[q] && !nb[(q + 3) % 4];
    // A diagonal neighbour inside, the two nodes beside us toward it outside, and the cell
    // between us a saddle whose centre is inside: the mesher joins it to us through that
    // cell, and taking this node out would cut that link.
    for (int q = 0; q < 4; ++q) {
      const int a = di[q] + di[(q + 1) % 4], b = dj[q] + dj[(q + 1) % 4];
      if (in(i + a, j + b) && !nb[q] && !nb[(q + 1) % 4] && loops.contains({x(i) + 0.5 * h * a, y(j) + 0.5 * h * b})) {
        if (strict) return false;
        strict_hit = true;
      }
    }
    if (count == 0) return true;  // an inside node alone (a tip finer than the grid): it goes
    if (count == 4 || starts != 1) return false;
    for (int q = 0; q < 4; ++q)
      if (nb[q] && nb[(q + 1) % 4] && !in(i + di[q] + di[(q + 1) % 4], j + dj[q] + dj[(q + 1) % 4])) {
        const Vec2 centre{x(i) + 0.5 * h * (di[q] + di[(q + 1) % 4]), y(j) + 0.5 * h * (dj[q] + dj[(q + 1) % 4])};
        if (!loops.contains(centre)) return false;
      }
    return true;
  };
  is_snapped.assign(n, 0);
  snaps.clear();
  for (const auto& [k, at] : nearest) {
    const int i = static_cast<int>(k % std::size_t(nx)), j = static_cast<int>(k / std::size_t(nx));
    const std::uint8_t was = inside[k];
    inside[k] = 0, is_snapped[k] = 1;
    strict_hit = false;
    bool good = one_arc(i, j);  // and the snapped nodes around still have one arc each
    for (int b = -1; b <= 1 && good; ++b)
      for (int a = -1; a <= 1 && good; ++a)
        if ((a || b) && i + a >= 0 && j + b >= 0 && i + a < nx && j + b < ny && snapped(id(i + a, j + b)))
          good = one_arc(i + a, j + b);
    // Two snapped neighbours make their edge a rim edge of both cells beside it: when
    // both cells have an inside corner (the outline is a slit there, retraced by the
    // pen), that edge would join four triangles. Keep the crossings then.
    static constexpr int ei[4] = {1, 0, -1, 0}, ej[4] = {0, 1, 0, -1};
    for (int q = 0; q < 4 && good; ++q) {
      const int m_i = i + ei[q], m_j = j + ej[q];
      if (m_i < 0 || m_j < 0 || m_i >= nx || m_j >= ny || !snapped(id(m_i, m_j))) continue;
      const int si = ej[q] != 0 ? 1 : 0, sj = ei[q] != 0 ? 1 : 0;  // across the edge
      const bool side_a = in(i + si, j + sj) || in(m_i + si, m_j + sj);
      const bool side_b = in(i - si, j - sj) || in(m_i - si, m_j - sj);
      good = !(side_a && side_b);
    }
    if (good)
      snaps.push_back({k, at});
    else
      inside[k] = was, is_snapped[k] = 0;
    differs = differs || (good && strict_hit);
  }
  // Edges at a snapped node (outside now): a crossing at the node if the other end is
  // inside, else none.
  const std::size_t row = std::size_t(nx);
  for (const auto& [s, at] : snaps) end_edges_at(s);
  // The edge lists as they now are (the snapped nodes' edges changed).
  auto refresh = [&](std::vector<std::size_t>& edges, const SolverVector<double>& cross, std::size_t step) {
    for (const auto& [s, at] : snaps) {
      edges.push_back(s);
      if (s >= step) edges.push_back(s - step);
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    edges.erase(std::remove_if(edges.begin(), edges.end(), [&](std::size_t k) { return std::isnan(cross[k]); }),
                edges.end());
  };
  refresh(h_edges, cross_h, 1);
  refresh(v_edges, cross_v, row);
  return differs;
}

}  // namespace sketch::general
