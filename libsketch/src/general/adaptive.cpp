#include "adaptive.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace sketch::general {

namespace {

struct Heights {
  const Grid& g;
  const AdaptiveTarget& t;
  double front(std::size_t k) const { return t.front[k]; }
  double back(std::size_t k) const { return t.back[k]; }
};

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Where on the block's perimeter (counter-clockwise from its corner (0, 0), in cells) a
// point of its sides lies.
double perimeter_at(double a, double b, double s) {
  if (b == 0) return a;
  if (a == s) return s + b;
  if (b == s) return 3 * s - a;
  return 4 * s - b;
}

// Whether the block's surface — two triangles, or the fan from its centre over `ring`
// (node ids on its sides, counter-clockwise from its corner) — lies within the tolerance
// of every node it covers, and every node is inside.
bool block_fits(const Heights& h, int i0, int j0, int s, const std::vector<std::size_t>& ring) {
  const Grid& g = h.g;
  const double tol = h.t.tolerance;
  const std::size_t row = std::size_t(g.nx);
  // Outside nodes' z is NaN: no comparison with it holds, so a block over one fails.
  auto local = [&](std::size_t k, double& a, double& b) {
    a = double(int(k % row) - i0), b = double(int(k / row) - j0);
  };
  // The fractions a / s of the block's side, as the interpolation uses them.
  double frac[(1 << kMaxLevel) + 1];
  for (int a = 0; a <= s; ++a) frac[a] = double(a) / s;
  for (int side = 0; side < 2; ++side) {
    auto z = [&](std::size_t k) { return side == 0 ? h.front(k) : h.back(k); };
    if (ring.size() == 4) {
      // Two triangles, split along the diagonal from (0, 0) to (s, s) as a cell is: the
      // one below it (b ≤ a) and the one above, row by row.
      const float* zs = side == 0 ? h.t.front.data() : h.t.back.data();
      const double z0 = z(ring[0]), z1 = z(ring[1]), z2 = z(ring[2]), z3 = z(ring[3]);
      for (int b = 0; b <= s; ++b) {
        const float* row = zs + g.id(i0, j0 + b);
        const double fb = frac[b];
        for (int a = 0; a < b; ++a)
          if (!(std::abs(z0 + (z2 - z3) * frac[a] + (z3 - z0) * fb - double(row[a])) <= tol)) return false;
        for (int a = b; a <= s; ++a)
          if (!(std::abs(z0 + (z1 - z0) * frac[a] + (z2 - z1) * fb - double(row[a])) <= tol)) return false;
      }
      continue;
    }
    const double m = 0.5 * s;
    const double zc = z(g.id(i0 + s / 2, j0 + s / 2));
    const std::size_t n = ring.size();
    double pa[16], pb[16], pt[16], pz[16];
    for (std::size_t q = 0; q < n; ++q) local(ring[q], pa[q], pb[q]), pt[q] = perimeter_at(pa[q], pb[q], s), pz[q] = z(ring[q]);
    for (int b = 0; b <= s; ++b)
      for (int a = 0; a <= s; ++a) {
        const double dx = a - m, dy = b - m;
        const double zk = z(g.id(i0 + a, j0 + b));
        if (dx == 0 && dy == 0) {  // the centre is a vertex
          if (std::isnan(zk)) return false;
          continue;
        }
        const double lam = m / std::max(std::abs(dx), std::abs(dy));
        const double t = perimeter_at(m + dx * lam, m + dy * lam, s);
        std::size_t q = n - 1;
        for (std::size_t r = 0; r + 1 < n; ++r)
          if (t >= pt[r] && t < pt[r + 1]) q = r;
        const std::size_t q1 = (q + 1) % n;
        // The plane through the centre and the segment's two ends.
        const double bx = pa[q] - m, by = pb[q] - m, cx = pa[q1] - m, cy = pb[q1] - m;
        const double area = cross(bx, by, cx, cy);
        const double lb = cross(dx, dy, cx, cy) / area, lc = cross(bx, by, dx, dy) / area;
        const double zi = zc + lb * (pz[q] - zc) + lc * (pz[q1] - zc);
        if (!(std::abs(zi - zk) <= tol)) return false;
      }
  }
  return true;
}

void set_block(BlockLevels& b, int i0, int j0, int s, std::uint8_t level) {
  for (int j = j0; j < j0 + s; ++j) std::fill_n(b.level.begin() + std::ptrdiff_t(std::size_t(j) * b.cols + i0), s, level);
}

// Block (i0, j0) at level k, or its quarters, as far down as the two-triangle surface fits.
void descend(const Heights& h, BlockLevels& b, int i0, int j0, int k, std::vector<std::size_t>& ring) {
  const int s = 1 << k;
  if (i0 >= b.cols || j0 >= b.rows) return;
  if (i0 + s <= b.cols && j0 + s <= b.rows) {
    const Grid& g = h.g;
    ring = {g.id(i0, j0), g.id(i0 + s, j0), g.id(i0 + s, j0 + s), g.id(i0, j0 + s)};
    if (block_fits(h, i0, j0, s, ring)) return set_block(b, i0, j0, s, static_cast<std::uint8_t>(k));
  }
  if (k == 1) return;  // its cells stay cells
  const int half = s / 2;
  for (int q = 0; q < 4; ++q) descend(h, b, i0 + (q & 1) * half, j0 + (q >> 1) * half, k - 1, ring);
}

// Each block (level k ≥ 1, its cells (i0..i0+s, j0..j0+s) all at k) whose first row is
// in [r0, r1), by rows of cells: a row steps over a block's cells in one go.
template <class F>
void for_each_block(const BlockLevels& b, int r0, int r1, F&& f) {
  for (int j = r0; j < r1; ++j)
    for (int i = 0; i < b.cols;) {
      const int k = b.at(i, j);
      if (k == 0) {
        ++i;
        continue;
      }
      const int s = 1 << k;
      if ((j & (s - 1)) == 0) f(i, j, k);  // i is the block's first column: rows step over whole blocks
      i += s;
    }
}

template <class F>
void for_each_block(const BlockLevels& b, F&& f) {
  for_each_block(b, 0, b.rows, f);
}

// The block's quarters in its place; `moved` marks their cells (the blocks around them
// may now carry new points on their sides).
void split(BlockLevels& b, int i0, int j0, int k, std::vector<std::uint8_t>& moved) {
  const int s = 1 << k;
  set_block(b, i0, j0, s, static_cast<std::uint8_t>(k - 1));
  for (int j = j0; j < j0 + s; ++j) std::fill_n(moved.begin() + std::ptrdiff_t(std::size_t(j) * b.cols + i0), s, 1);
}

// Splits blocks until no neighbour across a side is more than one level finer.
void balance(BlockLevels& b, std::vector<std::uint8_t>& moved) {
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::array<int, 3>> to_split;
    for_each_block(b, [&](int i0, int j0, int k) {
      if (k < 2) return;
      const int s = 1 << k;
      auto finer = [&](int i, int j) { return i >= 0 && j >= 0 && i < b.cols && j < b.rows && b.at(i, j) < k - 1; };
      for (int d = 0; d < s; ++d)
        if (finer(i0 - 1, j0 + d) || finer(i0 + s, j0 + d) || finer(i0 + d, j0 - 1) || finer(i0 + d, j0 + s))
          return to_split.push_back({i0, j0, k});
    });
    for (const auto& [i0, j0, k] : to_split) split(b, i0, j0, k, moved);
    changed = !to_split.empty();
  }
}

void mark_corners(const Grid& g, BlockLevels& b) {
  std::fill(b.corner.begin(), b.corner.end(), 0);
  for (int j = 0; j < b.rows; ++j)
    for (int i = 0; i < b.cols;) {
      const int s = 1 << b.at(i, j);
      if ((j & (s - 1)) == 0)
        b.corner[g.id(i, j)] = b.corner[g.id(i + s, j)] = b.corner[g.id(i + s, j + s)] = b.corner[g.id(i, j + s)] = 1;
      i += s;
    }
}

}  // namespace

void block_boundary(const Grid& g, const BlockLevels& b, int i0, int j0, int s, std::vector<std::size_t>& out) {
  out.clear();
  for (int a = 0; a < s; ++a)
    if (b.corner[g.id(i0 + a, j0)]) out.push_back(g.id(i0 + a, j0));
  for (int d = 0; d < s; ++d)
    if (b.corner[g.id(i0 + s, j0 + d)]) out.push_back(g.id(i0 + s, j0 + d));
  for (int a = s; a > 0; --a)
    if (b.corner[g.id(i0 + a, j0 + s)]) out.push_back(g.id(i0 + a, j0 + s));
  for (int d = s; d > 0; --d)
    if (b.corner[g.id(i0, j0 + d)]) out.push_back(g.id(i0, j0 + d));
}

BlockLevels adaptive_blocks(const Grid& g, const AdaptiveTarget& target, Halves& team) {
  BlockLevels b;
  b.cols = std::max(0, g.nx - 1), b.rows = std::max(0, g.ny - 1);
  b.level.assign(std::size_t(b.cols) * b.rows, 0);
  b.corner.assign(g.inside.size(), 0), b.centre.assign(g.inside.size(), 0);
  if (!(target.tolerance > 0) || b.cols < 2 || b.rows < 2) {
    mark_corners(g, b);
    return b;
  }
  const Heights h{g, target};
  const int top = 1 << kMaxLevel;
  const int top_rows = (b.rows + top - 1) / top;
  // Each row of top blocks writes its own cells' levels only.
  auto rows_of_tops = [&](int half) {
    const int r0 = half == 0 ? 0 : top_rows / 2, r1 = half == 0 ? top_rows / 2 : top_rows;
    std::vector<std::size_t> ring;
    for (int r = r0; r < r1; ++r)
      for (int i0 = 0; i0 < b.cols; i0 += top) descend(h, b, i0, r * top, kMaxLevel, ring);
  };
  run_halves(team, std::size_t(b.cols) * b.rows >= (1u << 15), rows_of_tops);
  // The fans as meshed: a block with a finer neighbour has that neighbour's corner on its
  // side, which moves its surface; one that no longer fits is split, until all fit. After
  // the first round only the blocks in or beside what was split can have changed.
  std::vector<std::uint8_t> moved(b.level.size(), 0);
  for (bool first = true;; first = false) {
    balance(b, moved);
    mark_corners(g, b);
    auto near_moved = [&](int i0, int j0, int s) {
      if (moved[std::size_t(j0) * b.cols + i0]) return true;
      auto at = [&](int i, int j) { return i >= 0 && j >= 0 && i < b.cols && j < b.rows && moved[std::size_t(j) * b.cols + i]; };
      for (int d = 0; d < s; ++d)
        if (at(i0 - 1, j0 + d) || at(i0 + s, j0 + d) || at(i0 + d, j0 - 1) || at(i0 + d, j0 + s)) return true;
      return false;
    };
    // By halves of the rows on the two threads; each half's splits in its order.
    std::vector<std::array<int, 3>> to_split[2];
    auto check = [&](int half) {
      const auto [r0, r1] = half_of(b.rows, half);
      std::vector<std::size_t> own;
      for_each_block(b, r0, r1, [&](int i0, int j0, int k) {
        const int s = 1 << k;
        if (!first && !near_moved(i0, j0, s)) return;
        block_boundary(g, b, i0, j0, s, own);
        if (own.size() > 4 && !block_fits(h, i0, j0, s, own)) to_split[half].push_back({i0, j0, k});
      });
    };
    run_halves(team, std::size_t(b.cols) * b.rows >= (1u << 15), check);
    if (to_split[0].empty() && to_split[1].empty()) break;
    std::fill(moved.begin(), moved.end(), 0);
    for (const auto& half : to_split)
      for (const auto& [i0, j0, k] : half) split(b, i0, j0, k, moved);
  }
  std::vector<std::size_t> ring;
  for_each_block(b, [&](int i0, int j0, int k) {
    const int s = 1 << k;
    block_boundary(g, b, i0, j0, s, ring);
    if (ring.size() > 4) b.centre[g.id(i0 + s / 2, j0 + s / 2)] = 1;
  });
  return b;
}

}  // namespace sketch::general
