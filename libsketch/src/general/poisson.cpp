#include "poisson.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <tuple>

#include "sketch/model_errors.hpp"

namespace sketch::general {

namespace {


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

  explicit Level(const Grid& grid)
      : g(&grid), nx(grid.nx), ny(grid.ny), w((grid.nx + 1) / 2 + 2),
        S(std::size_t(w) * std::size_t(grid.ny + 2)), h(grid.h) {
    diag.assign(size(), 0.0f), inv_diag.assign(size(), 0.0f), mask.assign(size(), 0.0f);
    x.assign(size(), 0.0f), b.assign(size(), 0.0f), r.assign(size(), 0.0f);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (!grid.inside[grid.id(i, j)]) continue;
        const double d = diagonal(i, j);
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
    levels_.push_back(std::make_unique<Level>(fine));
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

}  // namespace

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
  // The operator's diagonal as the multigrid has it, in single precision: only the rim's
  // nodes (1/θ terms) round, by 6·10⁻⁸ of themselves, far below the tolerance — and a
  // double copy would be 8 bytes more for every node of the grid.
  const SolverVector<float>& diag = L.diag;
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
      stencil<double, float>(L, diag.data(), nullptr, v.data(), ap.data(), j0, j1);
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

}  // namespace sketch::general
