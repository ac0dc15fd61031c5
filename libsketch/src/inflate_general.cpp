// The general inflation (issue 8): any silhouette — non-monotone, branching, with holes,
// several objects. Height is the square root of a Poisson solution over the silhouette
// domain, −Δu = 4 with u = 0 on the outline, z = IC·√u: exactly a sphere for a disk
// (u = r² − ρ²), smooth everywhere (u is smooth, so no steps where sweep intervals would
// split or merge). The domain is meshed on a grid of spacing SLS with cut cells along
// the outline, whose points lie exactly on the polygon.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <tuple>

#include "sketch/inflate.hpp"
#include "elapsed.hpp"
#include "internal.hpp"
#include "halves.hpp"

namespace sketch {

namespace {

// The grid's and the solver's arrays are megabytes each and written once per build: huge
// pages (one fault per 2 MiB instead of 512, sketch/huge_pages.hpp), kept for the next
// build in the viewer.
template <class T>
using SolverVector = std::vector<T, HugePageAllocator<T>>;

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr double kSnap = 0.2;  // nodes closer to the outline than this many spacings snap onto it

// Nodes (x0 + i·h, y0 + j·h); inside by the even-odd rule over all loops (holes, islands);
// on each grid edge whose two nodes differ, the outline crossing nearest the inside node.
struct Grid {
  double x0 = 0, y0 = 0, h = 1;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> inside;  // nx*ny
  SolverVector<double> cross_h;      // edge (i,j)-(i+1,j): x of the crossing, NaN if none
  SolverVector<double> cross_v;      // edge (i,j)-(i,j+1): y of the crossing
  // The edges (i,j)-(i+1,j) and (i,j)-(i,j+1) with a crossing, by their first node, in order.
  std::vector<std::size_t> h_edges, v_edges;
  bool find_slits = false;
  std::vector<std::pair<std::size_t, std::size_t>> slits;  // inside neighbours with the outline between
  // Nodes within kSnap·h of the outline, snapped onto it: outside, with one rim vertex at
  // the nearest crossing on their edges (a point of the outline) standing for every
  // crossing on their edges. By node, in order.
  std::vector<std::uint8_t> is_snapped;
  std::vector<std::pair<std::size_t, Vec2>> snaps;

  std::size_t id(int i, int j) const { return std::size_t(j) * nx + i; }
  double x(int i) const { return x0 + i * h; }
  double y(int j) const { return y0 + j * h; }
  bool in(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny && inside[id(i, j)]; }
  bool snapped(std::size_t k) const { return is_snapped[k]; }
  Vec2 snap(std::size_t k) const {
    return std::lower_bound(snaps.begin(), snaps.end(), k, [](const auto& s, std::size_t key) { return s.first < key; })
        ->second;
  }

  Grid(const Domain& loops, double spacing) : h(spacing) {
    double lx = std::numeric_limits<double>::max(), ly = lx, hx = -lx, hy = -lx;
    std::vector<const Region*> all = loops.add;
    all.insert(all.end(), loops.islands.begin(), loops.islands.end());
    for (const Region* r : all)
      for (const auto& l : r->loops)
        for (const Vec2& p : l) lx = std::min(lx, p.x), ly = std::min(ly, p.y), hx = std::max(hx, p.x), hy = std::max(hy, p.y);
    // Nodes off the polygon's own coordinates by a hair, so no vertex lies on a grid line.
    x0 = std::floor(lx / h) * h - h - 1e-7 * h;
    y0 = std::floor(ly / h) * h - h - 1.3e-7 * h;
    nx = static_cast<int>(std::ceil((hx - x0) / h)) + 2;
    ny = static_cast<int>(std::ceil((hy - y0) / h)) + 2;
    scan(loops);
  }
  // A grid with a given origin and size (the coarser levels of the multigrid: every other
  // node of the finer one).
  // A grid with a given origin and size: the coarser levels of the multigrid (every other
  // node of the finer one) and a part's own grid (its bounding box on the drawing's grid).
  // Only solved on, never meshed: its snapping need not keep the topology.
  // `coarse`: a multigrid level, whose thin slits are cut (cut_slits).
  Grid(const Domain& loops, double spacing, double ox, double oy, int cols, int rows, bool coarse = false)
      : x0(ox), y0(oy), h(spacing), nx(cols), ny(rows), find_slits(coarse) {
    scan(loops, false);
    if (coarse) cut_slits();
  }

  // A slit of the outline thinner than the spacing (between a hand's fingers, on a coarse
  // level) passes between two inside nodes with no node in it: the grid would join what
  // it separates, and the coarse correction would carry one side's error to the other.
  // Both nodes leave the domain instead, each edge from them to an inside node ending at
  // them (θ = 1).
  void cut_slits() {
    std::vector<std::size_t> out;
    for (const auto& [a, b] : slits)
      for (std::size_t k : {a, b})
        if (inside[k]) inside[k] = 0, out.push_back(k);
    for (std::size_t k : out) end_edges_at(k);
  }

  // The four edges at node s, now outside: a crossing at s where the other end is inside,
  // else none.
  void end_edges_at(std::size_t s) {
    const std::size_t row = std::size_t(nx);
    const int i = static_cast<int>(s % row), j = static_cast<int>(s / row);
    if (i + 1 < nx) cross_h[s] = inside[s + 1] ? x(i) : kNone;
    if (i > 0) cross_h[s - 1] = inside[s - 1] ? x(i) : kNone;
    if (j + 1 < ny) cross_v[s] = inside[s + row] ? y(j) : kNone;
    if (j > 0) cross_v[s - row] = inside[s - row] ? y(j) : kNone;
  }

  void scan(const Domain& loops, bool keep_topology = true) {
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

  void scan_raw(const Domain& loops) {
    const std::size_t n = std::size_t(nx) * ny;
    inside.assign(n, 0);
    cross_h.assign(n, kNone);
    cross_v.assign(n, kNone);
    h_edges.clear(), v_edges.clear(), slits.clear();
    std::vector<double> xs;
    for (int j = 0; j < ny; ++j) {  // rows: crossings with y = y(j)
      loops.crossings(y(j), false, xs);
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
    }
    // Columns: every column's crossings with x = x(i) (sorted), then the vertical edges
    // row by row, where the two rows' nodes differ.
    std::vector<std::size_t> start(std::size_t(nx) + 1, 0);
    std::vector<double> ys, all;
    for (int i = 0; i < nx; ++i) {
      loops.crossings(x(i), true, ys);
      all.insert(all.end(), ys.begin(), ys.end());
      start[std::size_t(i) + 1] = all.size();
      if (find_slits)
        for (double cy : ys) {
          const int j = static_cast<int>(std::floor((cy - y0) / h));
          if (j >= 0 && j + 1 < ny && inside[id(i, j)] && inside[id(i, j + 1)]) slits.push_back({id(i, j), id(i, j + 1)});
        }
    }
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

  // Pieces of the inside nodes (4-connected, and diagonally through a saddle cell whose
  // centre is inside, as the mesher joins them) and of the outside ones (the other way).
  // By runs: each row's nodes of equal value are one run; runs join where they touch a run
  // of the row above, and across each saddle cell the way its centre says (one point test
  // per saddle).
  std::pair<std::size_t, std::size_t> topology(const Domain& loops) const {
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

  // Where the outline passes within kSnap·h of a node, a cut cell would have two points
  // that close — the slivers of a plain cut-cell mesh (angles down to 0°) and a badly
  // conditioned 1/θ in the operator. Such a node moves onto the outline instead: it leaves
  // the domain, and its edges to inside nodes end at it (θ = 1) through one shared rim
  // vertex placed at its nearest crossing, which lies on the outline. Only where the rim
  // stays one arc through it: a node between two parts of the domain (a slit thinner than
  // the grid passing through it, a pinhole) keeps its crossings, or the parts would touch.
  // Returns whether the strict snapping would have decided some node otherwise (a node
  // taken out that is the only link to a diagonal neighbour).
  bool snap_to_outline(const Domain& loops, bool strict) {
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

  // Distance fraction θ ∈ (0,1] from inside node (i,j) to the outline toward a neighbour.
  double theta_h(int i, int j, int di) const {
    const double c = cross_h[id(di > 0 ? i : i - 1, j)];
    return std::clamp(std::abs(c - x(i)) / h, 1e-3, 1.0);
  }
  double theta_v(int i, int j, int dj) const {
    const double c = cross_v[id(i, dj > 0 ? j : j - 1)];
    return std::clamp(std::abs(c - y(j)) / h, 1e-3, 1.0);
  }
};

// The discrete operator on a grid's inside nodes: −Δ (scaled by h²) with u = 0 on the
// outline, the symmetric second-order cut-cell discretization of Gibou et al. (2002) — an
// outside neighbour at fraction θ of the spacing contributes 1/θ to the diagonal, every
// inside neighbour −1. It is kept on the whole grid with 0 for every outside node (its
// inverse diagonal is 0, so its value stays 0): the 5-point stencil then needs no
// neighbour lists and no branches. The nodes are stored by colour, red ((i + j) even)
// then black, each colour's rows padded by a ring of zeros: a red node's four neighbours
// are black, so each half-sweep of red-black Gauss–Seidel reads one array and writes the
// other, row by contiguous row, and the compiler vectorizes it.
//
// Node (i, j) is entry m = i / 2 of row j of its colour. In a row whose nodes of colour c
// have odd i (q = 1), the other colour's nodes beside entry m are entries m and m + 1;
// where they have even i (q = 0), entries m − 1 and m. Above and below: entry m.
struct Level {
  const Grid* g = nullptr;
  int nx = 0, ny = 0;
  int w = 0;           // a colour's padded row: (nx + 1) / 2 entries and one zero each side
  std::size_t S = 0;   // one colour's padded size, w · (ny + 2)
  double h = 1;
  std::size_t unknowns = 0;
  SolverVector<float> diag, inv_diag, mask;  // 0 outside
  SolverVector<float> x, b, r;               // the V-cycle's solution, right-hand side, residual
  SolverVector<double> exact_diag;           // the finest level's, for the CG

  explicit Level(const Grid& grid, bool finest = false)
      : g(&grid), nx(grid.nx), ny(grid.ny), w((grid.nx + 1) / 2 + 2),
        S(std::size_t(w) * std::size_t(grid.ny + 2)), h(grid.h) {
    diag.assign(size(), 0.0f), inv_diag.assign(size(), 0.0f), mask.assign(size(), 0.0f);
    x.assign(size(), 0.0f), b.assign(size(), 0.0f), r.assign(size(), 0.0f);
    if (finest) exact_diag.assign(size(), 0.0);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (!grid.inside[grid.id(i, j)]) continue;
        const double d = diagonal(i, j);
        if (finest) exact_diag[at(i, j)] = d;
        diag[at(i, j)] = static_cast<float>(d);
        inv_diag[at(i, j)] = static_cast<float>(1.0 / d);
        mask[at(i, j)] = 1.0f;
        ++unknowns;
      }
  }
  std::size_t size() const { return 2 * S; }
  int row_length() const { return (nx + 1) / 2; }
  // Entry 0 of row j (−1 … ny: the padding rows too) of colour c.
  std::size_t row(int c, int j) const { return std::size_t(c) * S + std::size_t(j + 1) * std::size_t(w) + 1; }
  std::size_t at(int i, int j) const { return row((i + j) & 1, j) + std::size_t(i >> 1); }
  double diagonal(int i, int j) const {
    double d = 0;
    d += g->in(i + 1, j) ? 1.0 : 1.0 / g->theta_h(i, j, +1);
    d += g->in(i - 1, j) ? 1.0 : 1.0 / g->theta_h(i, j, -1);
    d += g->in(i, j + 1) ? 1.0 : 1.0 / g->theta_v(i, j, +1);
    d += g->in(i, j - 1) ? 1.0 : 1.0 / g->theta_v(i, j, -1);
    return d;
  }
};

// Rows [j0, j1) of a level's work, or entries [k0, k1) of a vector, for one half
// (half_of). Levels smaller than this are not worth a hand-over: both halves run here,
// in order.
constexpr std::size_t kSplitEntries = 1 << 15;

// job(half) for both halves: on the two threads when the level is large enough.
template <class F>
void both(Halves& team, std::size_t entries, F&& job) {
  run_halves(team, entries >= kSplitEntries, job);
}

// One colour of red-black Gauss–Seidel, rows [j0, j1).
void half_sweep(const Level& L, const float* b, float* x, int c, int j0, int j1) {
  const int n = L.row_length(), w = L.w;
  for (int j = j0; j < j1; ++j) {
    const int q = (c + j) & 1;
    float* __restrict xc = x + L.row(c, j);
    const float* __restrict xo = x + L.row(1 - c, j);
    const float* __restrict bc = b + L.row(c, j);
    const float* __restrict id = L.inv_diag.data() + L.row(c, j);
    const float *left = xo + q - 1, *right = xo + q;
    for (int m = 0; m < n; ++m) xc[m] = id[m] * (bc[m] + left[m] + right[m] + xo[m - w] + xo[m + w]);
  }
}

// out = mask · (b − A x), or with b = nullptr out = mask · (A x), rows [j0, j1): one
// pattern for the multigrid's residual (float) and the CG's operator (double).
template <class T, class D>
void stencil(const Level& L, const D* diag, const T* b, const T* x, T* out, int j0, int j1) {
  const int n = L.row_length(), w = L.w;
  for (int c = 0; c < 2; ++c)
    for (int j = j0; j < j1; ++j) {
      const int q = (c + j) & 1;
      const std::size_t at = L.row(c, j);
      const T* __restrict xc = x + at;
      const T* __restrict xo = x + L.row(1 - c, j);
      const D* __restrict d = diag + at;
      const float* __restrict m = L.mask.data() + at;
      T* __restrict o = out + at;
      const T *left = xo + q - 1, *right = xo + q;
      if (b) {
        const T* __restrict bc = b + at;
        for (int k = 0; k < n; ++k) o[k] = m[k] * (bc[k] - d[k] * xc[k] + (left[k] + right[k] + xo[k - w] + xo[k + w]));
      } else {
        for (int k = 0; k < n; ++k) o[k] = m[k] * (d[k] * xc[k] - (left[k] + right[k] + xo[k - w] + xo[k + w]));
      }
    }
}

// Geometric multigrid on nested grids (every other node; each level's operator built from
// the outline itself), bilinear prolongation P and restriction Pᵀ (which also carries the
// h² scaling: 4·full weighting), symmetric Gauss–Seidel: a symmetric V-cycle, used as the
// preconditioner of conjugate gradients, and nested (full multigrid) for its first guess.
// Single precision: the CG around it carries the accuracy. Each step of the larger
// levels runs on two threads, by halves of the rows; the result does not depend on it.
class Multigrid {
 public:
  Multigrid(const Domain& loops, const Grid& fine, Halves& team) : team_(team) {
    levels_.push_back(std::make_unique<Level>(fine, true));
    const Grid* f = &fine;
    while (levels_.back()->unknowns > 256 && f->nx > 8 && f->ny > 8) {
      auto c = std::make_unique<Grid>(loops, 2 * f->h, f->x0, f->y0, f->nx / 2 + 2, f->ny / 2 + 2, true);
      auto level = std::make_unique<Level>(*c);
      if (level->unknowns == 0) break;
      f = c.get();
      grids_.push_back(std::move(c));
      levels_.push_back(std::move(level));
    }
    // Scratch rows for each half: as long as the longest any level needs.
    std::size_t longest = 0;
    for (const auto& l : levels_) longest = std::max(longest, std::size_t(l->nx) + 2);
    for (auto& s : scratch_) s.even.resize(longest), s.odd.resize(longest), s.row.resize(longest);
  }
  Level& fine() { return *levels_.front(); }

  // z ≈ A⁻¹ r by one V-cycle from zero: r in the finest level's b (in single precision),
  // z in its x.
  void precondition() { cycle(0, true); }

  // Full multigrid for −Δu = 4: each level's own equation, solved on the coarsest, its
  // solution interpolated to the next finer level as the start of one V-cycle there.
  void first_guess(double* u) {
    for (std::size_t l = levels_.size(); l-- > 0;) {
      Level& L = *levels_[l];
      const float rhs = static_cast<float>(4.0 * L.h * L.h);
      const bool coarsest = l + 1 == levels_.size();
      auto start = [&](int half) {
        const auto [k0, k1] = half_of(L.size(), half);
        for (std::size_t k = k0; k < k1; ++k) L.b[k] = rhs * L.mask[k];
        std::fill(L.x.begin() + std::ptrdiff_t(k0), L.x.begin() + std::ptrdiff_t(k1), 0.0f);
      };
      both(team_, L.size(), start);
      if (!coarsest) prolong(l, levels_[l + 1]->x.data(), L.x.data());
      cycle(l, false);
    }
    const Level& L = fine();
    auto out = [&](int half) {
      const auto [k0, k1] = half_of(L.size(), half);
      for (std::size_t k = k0; k < k1; ++k) u[k] = L.x[k];
    };
    both(team_, L.size(), out);
  }

 private:
  void sweeps(Level& L, int count, bool reverse) {
    for (int s = 0; s < 2 * count; ++s) {
      const int colour = (s & 1) ^ (reverse ? 1 : 0);
      auto job = [&](int half) {
        const auto [j0, j1] = half_of(L.ny, half);
        half_sweep(L, L.b.data(), L.x.data(), colour, j0, j1);
      };
      both(team_, L.size(), job);
    }
  }

  // One V-cycle on level l for its b, from x = 0 or from its x.
  void cycle(std::size_t l, bool from_zero) {
    Level& L = *levels_[l];
    if (from_zero) {
      auto zero = [&](int half) {
        const auto [k0, k1] = half_of(L.size(), half);
        std::fill(L.x.begin() + std::ptrdiff_t(k0), L.x.begin() + std::ptrdiff_t(k1), 0.0f);
      };
      both(team_, L.size(), zero);
    }
    if (l + 1 == levels_.size()) {
      sweeps(L, 40, false);
      sweeps(L, 40, true);
      return;
    }
    sweeps(L, 2, false);
    auto residual = [&](int half) {
      const auto [j0, j1] = half_of(L.ny, half);
      stencil(L, L.diag.data(), L.b.data(), L.x.data(), L.r.data(), j0, j1);
    };
    both(team_, L.size(), residual);
    restrict_to(l);
    cycle(l + 1, true);
    prolong(l, levels_[l + 1]->x.data(), L.x.data());
    sweeps(L, 2, true);
  }

  // Pᵀ: each coarse node gathers its fine node (weight 1), the four beside it (½) and the
  // four diagonal ones (¼) — the transpose of the bilinear prolongation. By fine rows:
  // the even-i and odd-i nodes of row j are entries of its two colours. (Only the coarse
  // inside nodes are written: elsewhere b is never read.)
  void restrict_to(std::size_t l) {
    const Level& F = *levels_[l];
    Level& C = *levels_[l + 1];
    const float* r = F.r.data();
    const int w = F.w;
    const int rows = std::min(C.ny, (F.ny - 1) / 2 + 1);  // 2J + 1 ≤ F.ny
    auto job = [&](int half) {
      float* __restrict even = scratch_[half].even.data();
      float* __restrict odd = scratch_[half].odd.data();
      const auto [J0, J1] = half_of(rows, half);
      for (int J = J0; J < J1; ++J) {
        // Rows 2J − 1, 2J, 2J + 1 (the first and last may be padding), from entry −1.
        for (int s = 0; s < 2; ++s) {  // s = 0: even i; 1: odd i
          float* __restrict out = s == 0 ? even : odd;
          const float* __restrict r0 = r + F.row((2 * J - 1 + s) & 1, 2 * J - 1) - 1;
          const float* __restrict r1 = r + F.row((2 * J + s) & 1, 2 * J) - 1;
          const float* __restrict r2 = r + F.row((2 * J + 1 + s) & 1, 2 * J + 1) - 1;
          for (int k = 0; k < w; ++k) out[k] = 0.5f * r0[k] + r1[k] + 0.5f * r2[k];
        }
        // Coarse node I is fine i = 2I: even entry I, odd entries I − 1 and I (+1: padding).
        for (int I = 0; I < C.nx && I + 2 < w; ++I)
          C.b[C.at(I, J)] = C.mask[C.at(I, J)] * (even[I + 1] + 0.5f * (odd[I] + odd[I + 1]));
      }
    };
    both(team_, F.size(), job);
  }

  // P, added into x on the finer level's inside nodes: bilinear from the coarse nodes
  // (0 outside). The coarse rows in natural order first, then each fine row's colours.
  void prolong(std::size_t l, const float* xc, float* x) {
    const Level &F = *levels_[l], &C = *levels_[l + 1];
    const std::size_t cw = std::size_t(C.nx) + 1;
    natural_.resize(cw * std::size_t(C.ny));
    auto gather = [&](int half) {
      const auto [J0, J1] = half_of(C.ny, half);
      for (int J = J0; J < J1; ++J) {
        float* row = natural_.data() + std::size_t(J) * cw;
        for (int I = 0; I < C.nx; ++I) row[I] = xc[C.at(I, J)];
        row[C.nx] = 0.0f;
      }
    };
    both(team_, F.size(), gather);
    const int n = F.row_length();
    auto job = [&](int half) {
      float* __restrict t = scratch_[half].row.data();
      const auto [j0, j1] = half_of(F.ny, half);
      for (int j = j0; j < j1; ++j) {
        const float* __restrict c0 = natural_.data() + std::size_t(j >> 1) * cw;
        const float* __restrict c1 = natural_.data() + std::size_t((j + 1) >> 1) * cw;
        for (std::size_t I = 0; I < cw; ++I) t[I] = 0.5f * (c0[I] + c1[I]);
        for (int c = 0; c < 2; ++c) {
          const std::size_t at = F.row(c, j);
          float* __restrict o = x + at;
          const float* __restrict m = F.mask.data() + at;
          if (((c + j) & 1) == 0)  // even i = 2k: coarse node k
            for (int k = 0; k < n; ++k) o[k] += m[k] * t[k];
          else  // odd i = 2k + 1: between coarse nodes k and k + 1
            for (int k = 0; k < n && std::size_t(k) + 1 < cw; ++k) o[k] += m[k] * (0.5f * (t[k] + t[k + 1]));
        }
      }
    };
    both(team_, F.size(), job);
  }

  Halves& team_;
  std::vector<std::unique_ptr<Grid>> grids_;  // the coarser levels (the finest is the caller's)
  std::vector<std::unique_ptr<Level>> levels_;
  struct Scratch {
    std::vector<float> even, odd, row;
  };
  Scratch scratch_[2];
  std::vector<float> natural_;
};

// Deterministic sums of products over entries [k0, k1): in four lanes, always added in
// the same order, whether the halves ran on one thread or two. b in double or in single
// precision (the multigrid's z); a second vector c against the same b in the same pass.
template <class B>
std::pair<double, double> dot_range(const double* a, const double* c, const B* b, std::size_t k0, std::size_t k1) {
  double s[4] = {0, 0, 0, 0}, t[4] = {0, 0, 0, 0};
  std::size_t k = k0;
  for (; k + 4 <= k1; k += 4)
    for (int q = 0; q < 4; ++q) {
      s[q] += a[k + q] * double(b[k + q]);
      if (c) t[q] += c[k + q] * double(b[k + q]);
    }
  for (; k < k1; ++k) {
    s[0] += a[k] * double(b[k]);
    if (c) t[0] += c[k] * double(b[k]);
  }
  return {(s[0] + s[1]) + (s[2] + s[3]), (t[0] + t[1]) + (t[2] + t[3])};
}
template <class B>
double dot_range(const double* a, const B* b, std::size_t k0, std::size_t k1) {
  return dot_range<B>(a, nullptr, b, k0, k1).first;
}

// −Δu = 4 by multigrid-preconditioned conjugate gradients (flexible: the single-precision
// preconditioner is symmetric only to its rounding), from the full-multigrid guess, to the
// given relative residual. At the default 1e−5 the vertices lie within 5·10⁻⁵ px of the
// exact discrete solution's (the gallery at SLS 1 and 2; 1e−8 before, at twice the cost).
std::vector<double> solve_poisson(const Domain& loops, const Grid& g, double tolerance, Halves& team,
                                  std::size_t& iterations, double& relative_residual, const std::stop_token& cancel) {
  iterations = 0;
  relative_residual = 0;
  std::vector<double> u(g.inside.size(), 0.0);
  std::size_t inside_nodes = 0;
  for (std::uint8_t v : g.inside) inside_nodes += v;
  if (inside_nodes == 0) return u;
  if (cancel.stop_requested()) throw ModelCancelled();
  Multigrid mg(loops, g, team);
  Level& L = mg.fine();
  const std::size_t n = L.size();
  const SolverVector<double>& diag = L.exact_diag;
  const double rhs = 4.0 * g.h * g.h;
  // The CG's vectors in double; the preconditioned residual z is the multigrid's own x
  // (single precision), and r goes to its b in the same pass that updates r.
  SolverVector<double> x(n, 0.0), r(n, 0.0), p(n, 0.0), ap(n, 0.0);
  const float* z = L.x.data();
  float* r_single = L.b.data();
  double sums[2][2];  // per half: two sums of products
  auto apply = [&](const SolverVector<double>& v) {  // ap = A·v
    auto job = [&](int half) {
      const auto [j0, j1] = half_of(L.ny, half);
      stencil<double, double>(L, diag.data(), nullptr, v.data(), ap.data(), j0, j1);
    };
    both(team, n, job);
  };
  auto total = [&](int which) { return sums[0][which] + sums[1][which]; };
  mg.first_guess(x.data());
  apply(x);
  auto start = [&](int half) {
    const auto [k0, k1] = half_of(n, half);
    for (std::size_t k = k0; k < k1; ++k) r[k] = L.mask[k] * rhs - ap[k], r_single[k] = static_cast<float>(r[k]);
    sums[half][0] = dot_range(r.data(), r.data(), k0, k1);
  };
  both(team, n, start);
  const double b2 = rhs * rhs * double(L.unknowns);
  const double stop = tolerance * tolerance * b2;
  double rr = total(0);
  if (rr > stop) {
    mg.precondition();
    auto first = [&](int half) {  // p = z, and r·z
      const auto [k0, k1] = half_of(n, half);
      std::copy(z + k0, z + k1, p.begin() + std::ptrdiff_t(k0));
      sums[half][0] = dot_range(r.data(), z, k0, k1);
    };
    both(team, n, first);
    double rz = total(0);
    for (std::size_t it = 0; it < 500; ++it) {
      if (cancel.stop_requested()) throw ModelCancelled();
      apply(p);
      auto curvature = [&](int half) {
        const auto [k0, k1] = half_of(n, half);
        sums[half][0] = dot_range(p.data(), ap.data(), k0, k1);
      };
      both(team, n, curvature);
      const double pap = total(0);
      if (!(pap > 0) || !(rz > 0)) break;
      const double alpha = rz / pap;
      auto step = [&](int half) {  // x, r, r·r, and r for the preconditioner
        const auto [k0, k1] = half_of(n, half);
        for (std::size_t k = k0; k < k1; ++k) {
          x[k] += alpha * p[k], r[k] -= alpha * ap[k];
          r_single[k] = static_cast<float>(r[k]);
        }
        sums[half][0] = dot_range(r.data(), r.data(), k0, k1);
      };
      both(team, n, step);
      ++iterations;
      rr = total(0);
      if (rr <= stop) break;
      mg.precondition();
      auto products = [&](int half) {  // r·z and Ap·z
        const auto [k0, k1] = half_of(n, half);
        std::tie(sums[half][0], sums[half][1]) = dot_range(r.data(), ap.data(), z, k0, k1);
      };
      both(team, n, products);
      const double rz_new = total(0), apz = total(1);
      // Polak–Ribière: β = z'·(r' − r) / (z·r), and r' − r = −α·Ap.
      const double beta = -alpha * apz / rz;
      rz = rz_new;
      auto direction = [&](int half) {
        const auto [k0, k1] = half_of(n, half);
        for (std::size_t k = k0; k < k1; ++k) p[k] = z[k] + beta * p[k];
      };
      both(team, n, direction);
    }
  }
  relative_residual = std::sqrt(rr / b2);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      if (g.inside[g.id(i, j)]) u[g.id(i, j)] = x[L.at(i, j)];
  return u;
}

// The IC and the thickness the heights are made with (inflate_parts, reheight).
void check_heights(const InflateParams& p) {
  if (!std::isfinite(p.ic) || p.ic < 0) throw ModelError("IC must be a number >= 0");
  if (p.ic == 0 && !(p.thickness_px > 0)) throw ModelError("IC = 0 needs a positive --thickness");
}

// Distance from p to the polyline (segments between consecutive points).
double distance_to_polyline(const std::vector<Vec2>& line, Vec2 p) {
  double best = std::numeric_limits<double>::max();
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2 a = line[k], d = line[k + 1] - a;
    const double len2 = d.x * d.x + d.y * d.y;
    const double t = len2 > 0 ? std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, distance(p, a + t * d));
  }
  if (line.size() == 1) best = distance(p, line[0]);
  return best;
}

}  // namespace

double general_height(double u, const InflateParams& p) {
  if (p.ic > 0) return std::max(p.ic * std::sqrt(std::max(u, 0.0)), 1e-3 * p.sls_px);
  // IC = 0: a slab of the given thickness, its rim rounded with radius thickness/2; the
  // distance to the outline is ≈ u/(2·R) near it — use the exact-for-a-strip √u/√2 bound.
  const double r_slab = 0.5 * p.thickness_px;
  const double d = std::sqrt(std::max(u, 0.0) / 2.0);
  const double inset = std::max(0.0, r_slab - d);
  return std::max(std::sqrt(std::max(0.0, r_slab * r_slab - inset * inset)), 1e-3 * p.sls_px);
}

bool reheight(IndexedMesh& mesh, const std::vector<double>& vertex_u, const InflateParams& from,
              const InflateParams& to) {
  if (vertex_u.size() != mesh.vertices.size() || (from.ic > 0) != (to.ic > 0) || from.sls_px != to.sls_px ||
      from.raised != to.raised || from.solver_tolerance != to.solver_tolerance)
    return false;
  check_heights(to);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!mesh.on_rim[v]) mesh.vertices[v][2] = mesh.side[v] * general_height(vertex_u[v], to);
  return true;
}

IndexedMesh inflate_general(const std::vector<Polygon>& loops, const InflateParams& p, GeneralReport* report) {
  if (loops.empty()) throw ModelError("no silhouette to inflate");
  PartShape all;
  all.region.loops = loops;
  all.region.even_odd = true;  // an outline inside another is a hole, one inside that an island
  return inflate_parts({all}, {}, p, report);
}

IndexedMesh inflate_parts(const std::vector<PartShape>& parts, const std::vector<GrooveLine>& grooves,
                          const InflateParams& p, GeneralReport* report, std::stop_token stop) {
  return inflate_parts(parts, grooves, p, report, std::move(stop), nullptr);
}

IndexedMesh inflate_parts(const std::vector<PartShape>& parts, const std::vector<GrooveLine>& grooves,
                          const InflateParams& p, GeneralReport* report, std::stop_token stop, Halves* given) {
  if (!std::isfinite(p.sls_px) || p.sls_px <= 0) throw ModelError("SLS must be a positive number of pixels");
  check_heights(p);
  if (!std::isfinite(p.raised) || p.raised < 0) throw ModelError("the raised parts' relief must be a number >= 0");
  if (!(p.solver_tolerance > 0 && p.solver_tolerance < 1)) throw ModelError("the solver tolerance must lie in (0, 1)");
  if (parts.empty()) throw ModelError("no silhouette to inflate");
  Domain domain;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PartShape& part = parts[i];
    if (part.region.loops.empty()) throw ModelError("a part of the silhouette has no outline");
    for (const auto& l : part.region.loops)
      if (l.size() < 3) throw ModelError("silhouette has fewer than 3 points after resampling");
    if (part.kind != PartShape::Kind::solid &&
        (part.parent < 0 || static_cast<std::size_t>(part.parent) >= parts.size() || part.parent == static_cast<int>(i)))
      throw ModelError("a raised part or hole must name the part it is in");
    const bool island = part.kind == PartShape::Kind::solid && part.parent >= 0 &&
                        static_cast<std::size_t>(part.parent) < parts.size() &&
                        parts[static_cast<std::size_t>(part.parent)].kind == PartShape::Kind::hole;
    (part.kind == PartShape::Kind::hole ? domain.sub : island ? domain.islands : domain.add).push_back(&part.region);
  }
  if (domain.add.empty()) throw ModelError("the silhouette is only holes");

  auto t0 = StageClock::now();
  const Grid g(domain, p.sls_px);
  const double grid_ms = ms_since(t0);
  t0 = StageClock::now();
  const std::size_t N = g.inside.size();
  std::optional<Halves> own;  // the solve's and the mesher's second thread, unless given
  Halves& team = given ? *given : own.emplace(N >= kSplitEntries);
  std::size_t iterations = 0;
  double residual = 0;

  // Each part's own inflation, on the nodes of the grid inside its outline (less the
  // holes in it): u_p with −Δu_p = 4. One part alone (the usual case, and every caller
  // before drawings had parts) is solved on the whole grid, exactly as before.
  std::vector<double> uf, ub;  // per node, the front and back "u" the height comes from
  if (parts.size() == 1 && grooves.empty()) {
    uf = solve_poisson(domain, g, p.solver_tolerance, team, iterations, residual, stop);
    ub = uf;
  } else {
    // Heights here are for IC = 1 (z/IC): the parts' u, and so each vertex's, do not
    // depend on the IC, which scales every height alike (reheight).
    auto height_of = [&](double u) { return p.ic > 0 ? std::sqrt(std::max(u, 0.0)) : std::max(u, 0.0); };
    // T_p: a part's height with its raised parts stacked on it (children first: deeper
    // parts later in `order`, processed from the back).
    std::vector<int> depth(parts.size(), 0);
    for (std::size_t i = 0; i < parts.size(); ++i)
      for (int q = parts[i].kind == PartShape::Kind::solid ? -1 : parts[i].parent, guard = 0; q >= 0 && guard < 64;
           q = parts[q].kind == PartShape::Kind::solid ? -1 : parts[q].parent, ++guard)
        ++depth[i];
    std::vector<std::size_t> order(parts.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
    struct Sub {
      int i0 = 0, j0 = 0, nx = 0, ny = 0;
      std::vector<double> t;  // T on the sub-grid's nodes
    };
    std::vector<Sub> sub(parts.size());
    std::vector<Region const*> holes_of;
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const std::size_t i = *it;
      const PartShape& part = parts[i];
      if (part.kind == PartShape::Kind::hole) continue;
      Domain own;
      own.add.push_back(&part.region);
      for (const PartShape& h : parts)
        if (h.kind == PartShape::Kind::hole && h.parent == static_cast<int>(i)) own.sub.push_back(&h.region);
      double lx = std::numeric_limits<double>::max(), ly = lx, hx = -lx, hy = -lx;
      for (const auto& l : part.region.loops)
        for (const Vec2& q : l) lx = std::min(lx, q.x), ly = std::min(ly, q.y), hx = std::max(hx, q.x), hy = std::max(hy, q.y);
      Sub& s = sub[i];
      s.i0 = std::clamp(static_cast<int>(std::floor((lx - g.x0) / g.h)) - 1, 0, g.nx - 1);
      s.j0 = std::clamp(static_cast<int>(std::floor((ly - g.y0) / g.h)) - 1, 0, g.ny - 1);
      const int i1 = std::clamp(static_cast<int>(std::ceil((hx - g.x0) / g.h)) + 1, s.i0, g.nx - 1);
      const int j1 = std::clamp(static_cast<int>(std::ceil((hy - g.y0) / g.h)) + 1, s.j0, g.ny - 1);
      s.nx = i1 - s.i0 + 1, s.ny = j1 - s.j0 + 1;
      const Grid pg(own, g.h, g.x(s.i0), g.y(s.j0), s.nx, s.ny);
      std::size_t its = 0;
      double res = 0;
      const std::vector<double> u = solve_poisson(own, pg, p.solver_tolerance, team, its, res, stop);
      iterations += its;
      residual = std::max(residual, res);
      s.t.resize(u.size());
      for (std::size_t k = 0; k < u.size(); ++k) s.t[k] = height_of(u[k]);
      // Raised parts on this one: their stacked height, scaled, on top.
      for (std::size_t c = 0; c < parts.size(); ++c) {
        if (parts[c].kind != PartShape::Kind::raised || parts[c].parent != static_cast<int>(i)) continue;
        const Sub& cs = sub[c];
        for (int j = 0; j < cs.ny; ++j)
          for (int ii = 0; ii < cs.nx; ++ii) {
            const int gi = cs.i0 + ii - s.i0, gj = cs.j0 + j - s.j0;
            if (gi < 0 || gj < 0 || gi >= s.nx || gj >= s.ny) continue;
            s.t[std::size_t(gj) * s.nx + gi] += p.raised * cs.t[std::size_t(j) * cs.nx + ii];
          }
      }
    }
    // The drawing: where parts overlap, the union keeps the taller surface.
    std::vector<double> z(N, 0.0);
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].kind != PartShape::Kind::solid) continue;
      const Sub& s = sub[i];
      for (int j = 0; j < s.ny; ++j)
        for (int ii = 0; ii < s.nx; ++ii) {
          const std::size_t k = g.id(s.i0 + ii, s.j0 + j);
          z[k] = std::max(z[k], s.t[std::size_t(j) * s.nx + ii]);
        }
    }
    // Grooves cut the front: the height lowered by `depth` of itself at the line, with a
    // raised-cosine profile out to the groove's half-width.
    std::vector<double> zf = z;
    for (const GrooveLine& gr : grooves) {
      if (gr.points.empty() || !(gr.width_px > 0)) continue;
      double lx = std::numeric_limits<double>::max(), ly = lx, hx = -lx, hy = -lx;
      for (const Vec2& q : gr.points) lx = std::min(lx, q.x), ly = std::min(ly, q.y), hx = std::max(hx, q.x), hy = std::max(hy, q.y);
      const double w = 0.5 * gr.width_px;
      const int i0 = std::max(0, static_cast<int>(std::floor((lx - w - g.x0) / g.h)));
      const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((hx + w - g.x0) / g.h)));
      const int j0 = std::max(0, static_cast<int>(std::floor((ly - w - g.y0) / g.h)));
      const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((hy + w - g.y0) / g.h)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const std::size_t k = g.id(i, j);
          if (!g.inside[k]) continue;
          const double d = distance_to_polyline(gr.points, {g.x(i), g.y(j)});
          if (d >= w) continue;
          const double profile = 0.5 * (1 + std::cos(M_PI * d / w));
          zf[k] = std::min(zf[k], z[k] * (1 - std::clamp(gr.depth, 0.0, 0.9) * profile));
        }
    }
    uf.resize(N), ub.resize(N);
    for (std::size_t k = 0; k < N; ++k) {
      if (p.ic > 0) {
        uf[k] = zf[k] * zf[k];
        ub[k] = z[k] * z[k];
      } else {
        uf[k] = ub[k] = z[k];  // IC = 0: the slab's u, the largest of the parts'
      }
    }
  }

  const double solve_ms = ms_since(t0);
  if (stop.stop_requested()) throw ModelCancelled();
  t0 = StageClock::now();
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
  auto count_inside = [&](int half) {
    const auto [j0, j1] = node_rows(half);
    const std::size_t k0 = std::size_t(j0) * row, k1 = std::size_t(j1) * row;
    std::size_t n = 0;
    for (std::size_t k = k0; k < k1; ++k) n += g.inside[k];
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

  // Pass 1: each cell row's triangles and new vertices. Beside it, the inside nodes'
  // vertices (their ids known from the halves' counts).
  mesh.vertices.resize(cell_base), mesh.side.resize(cell_base), mesh.on_rim.resize(cell_base);
  // Each vertex's u (0 on the rim), for reheight: asked for with a report.
  std::vector<double> u_of;
  if (report) u_of.reserve(2 * inside_nodes + 5 * crossings), u_of.resize(cell_base, 0.0);
  double* const vertex_u = report ? u_of.data() : nullptr;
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
        if (!g.inside[k]) {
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
    for (int j = c0; j < c1; ++j) {
      Count n;
      for (int i = 0; i + 1 < g.nx; ++i) cell(i, j, n, poly);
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
  if (report) u_of.resize(total_vertices);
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
    for (int j = j0; j < j1; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) cell(i, j, out, poly);
  };
  both(team, N, second_pass);
  if (report) {
    report->solver_iterations = iterations, report->relative_residual = residual;
    report->grid_ms = grid_ms, report->solve_ms = solve_ms, report->mesh_ms = ms_since(t0);
    report->vertex_u = std::move(u_of);
  }
  return mesh;
}

}  // namespace sketch
