#include "sketch/shading/sfs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace sketch {

namespace {

struct Consts {
  double ps, qs, sqs, wn;  // sqs = √(1 + Ps² + Qs²)
};

// One row of one sweep, p and q from the previous sweep (Jacobi). `left` and `up` are
// the previous sweep's Z at (i, j−1) and (i−1, j); null for p = 0 or q = 0 (row 0,
// column 0). Branch-free so the compiler vectorizes it (SSE2 baseline); cloned for AVX2
// and AVX-512.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(SKETCH_NO_CLONES)
// Feature names, not x86-64-v3/v4: virtual machines often hide LZCNT, which the arch levels
// require, and the resolver would then pick the baseline clone.
#define SKETCH_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SKETCH_CLONES
#endif

// The equations exactly as written in docs/sfs.md (same operations in the same order as
// a plain scalar transcription, so float32 — where the frontal light's df ≈ −0.02 turns
// rounding differences into visible ones — agrees with it too).
#define SKETCH_SFS_ROW(T, NAME)                                                                  \
  SKETCH_CLONES void NAME(int n, const float* __restrict e, const T* __restrict zc,              \
                          const T* __restrict zl, const T* __restrict zu, const T* __restrict s, \
                          T* __restrict z_out, T* __restrict s_out, T ps, T qs, T sqs, T wn) {   \
    for (int j = 0; j < n; ++j) {                                                                \
      const T p = zc[j] - zl[j], q = zc[j] - zu[j];                                              \
      const T pq = T(1) + p * p + q * q;                                                         \
      const T sq = std::sqrt(pq);                                                                \
      const T num = T(1) + p * ps + q * qs;                                                      \
      const T r = num / (sq * sqs);                                                              \
      const T f = T(e[j]) - (r + std::abs(r)) * T(0.5); /* = max(0, r) exactly, branch-free */  \
      const T df = -((ps + qs) / (sq * sqs) - (p + q) * num / (std::sqrt(pq * pq * pq) * sqs));  \
      const T k = s[j] * df / (wn + s[j] * df * df);                                             \
      s_out[j] = (T(1) - k * df) * s[j];                                                         \
      z_out[j] = zc[j] - k * f;                                                                  \
    }                                                                                            \
  }

SKETCH_SFS_ROW(float, sfs_row_f32)
SKETCH_SFS_ROW(double, sfs_row_f64)

void sfs_row(int n, const float* e, const float* zc, const float* zl, const float* zu, const float* s, float* z,
             float* so, const Consts& c) {
  sfs_row_f32(n, e, zc, zl, zu, s, z, so, static_cast<float>(c.ps), static_cast<float>(c.qs),
              std::sqrt(1.0f + static_cast<float>(c.ps) * static_cast<float>(c.ps) +
                        static_cast<float>(c.qs) * static_cast<float>(c.qs)),
              static_cast<float>(c.wn));
}
void sfs_row(int n, const float* e, const double* zc, const double* zl, const double* zu, const double* s,
             double* z, double* so, const Consts& c) {
  sfs_row_f64(n, e, zc, zl, zu, s, z, so, c.ps, c.qs, c.sqs, c.wn);
}

template <class T>
void sweeps(const Image& E, const Consts& c, int iterations, std::vector<T>& z0, std::vector<T>& z1,
            std::vector<T>& s0, std::vector<T>& s1, Image& out) {
  const int W = E.width, H = E.height;
  const std::size_t N = std::size_t(W) * H;
  z0.assign(N, T(0));  // Z⁰ = 0
  s0.assign(N, T(1));  // S⁰ = 1
  z1.resize(N);
  s1.resize(N);
  for (int it = 0; it < iterations; ++it) {
    for (int i = 0; i < H; ++i) {
      const std::size_t row = std::size_t(i) * W;
      const T* zc = &z0[row];
      if (i == 0) {  // row 0: p = q = 0 (each pixel its own neighbour)
        sfs_row(W, &E.pixels[row], zc, zc, zc, &s0[row], &z1[row], &s1[row], c);
        continue;
      }
      const T* zu = &z0[row - W];
      // Column 0: p = q = 0; columns 1..W−1 read their left and upper neighbours.
      sfs_row(1, &E.pixels[row], zc, zc, zc, &s0[row], &z1[row], &s1[row], c);
      if (W > 1)
        sfs_row(W - 1, &E.pixels[row + 1], zc + 1, zc, zu + 1, &s0[row + 1], &z1[row + 1], &s1[row + 1], c);
    }
    std::swap(z0, z1);
    std::swap(s0, s1);
  }
  if (out.width != W || out.height != H) out = Image(W, H, 0.0f);
  for (std::size_t k = 0; k < N; ++k) out.pixels[k] = static_cast<float>(z0[k]);
}

}  // namespace

namespace {

Consts consts_of(const SfsParams& p) {
  double sx = p.light.x, sy = p.light.y;
  if (sx == 0 && sy == 0) sx = sy = 0.01;  // the reference's nudge for a frontal light
  Consts c;
  c.ps = sx / p.light.z;
  c.qs = sy / p.light.z;
  c.sqs = std::sqrt(1.0 + c.ps * c.ps + c.qs * c.qs);
  c.wn = p.wn;
  return c;
}

}  // namespace

template <class T>
void SfsSolver::window(const Image& E, int iterations, Rect t) {
  const Consts c = consts_of(last_);
  const int W = E.width, N = iterations;
  // The region of Z⁰: the target grown N to the left and up (clipped).
  const int rx0 = std::max(0, t.x0 - N), ry0 = std::max(0, t.y0 - N);
  const int rw = t.x1 - rx0 + 1, rh = t.y1 - ry0 + 1;
  const std::size_t n = std::size_t(rw) * rh;
  std::vector<T> z0(n, T(0)), z1(n, T(0)), s0(n, T(1)), s1(n, T(1));
  auto at = [&](int i, int j) { return std::size_t(i - ry0) * rw + (j - rx0); };
  for (int k = 1; k <= N; ++k) {
    // Sweep k is needed on the target grown N − k to the left and up.
    const int cx0 = std::max(0, t.x0 - (N - k)), cy0 = std::max(0, t.y0 - (N - k));
    for (int i = cy0; i <= t.y1; ++i) {
      const std::size_t row = std::size_t(i) * W;
      const T* zc = &z0[at(i, cx0)];
      const int len = t.x1 - cx0 + 1;
      if (i == 0) {  // row 0: p = q = 0
        sfs_row(len, &E.pixels[row + cx0], zc, zc, zc, &s0[at(i, cx0)], &z1[at(i, cx0)], &s1[at(i, cx0)], c);
        continue;
      }
      int j = cx0;
      if (j == 0) {  // column 0: p = q = 0
        sfs_row(1, &E.pixels[row], zc, zc, zc, &s0[at(i, 0)], &z1[at(i, 0)], &s1[at(i, 0)], c);
        ++j;
      }
      if (j <= t.x1)
        sfs_row(t.x1 - j + 1, &E.pixels[row + j], &z0[at(i, j)], &z0[at(i, j - 1)], &z0[at(i - 1, j)], &s0[at(i, j)],
                &z1[at(i, j)], &s1[at(i, j)], c);
    }
    std::swap(z0, z1);
    std::swap(s0, s1);
  }
  for (int i = t.y0; i <= t.y1; ++i)
    for (int j = t.x0; j <= t.x1; ++j) out_.pixels[std::size_t(i) * W + j] = static_cast<float>(z0[at(i, j)]);
}

const Image& SfsSolver::solve_window(const Image& E, const SfsParams& p, Rect d, Rect* rewritten) {
  const bool same = solved_ && out_.width == E.width && out_.height == E.height && p.iterations == last_.iterations &&
                    p.precision == last_.precision && p.light.x == last_.light.x && p.light.y == last_.light.y &&
                    p.light.z == last_.light.z && p.wn == last_.wn;
  if (!same) {
    if (rewritten) *rewritten = {0, 0, E.width - 1, E.height - 1};
    return solve(E, p);
  }
  // What can change: the changed pixels, N − 1 right and down.
  Rect t{std::max(0, d.x0), std::max(0, d.y0), std::min(E.width - 1, d.x1 + std::max(0, p.iterations - 1)),
         std::min(E.height - 1, d.y1 + std::max(0, p.iterations - 1))};
  if (rewritten) *rewritten = t;
  if (t.x1 < t.x0 || t.y1 < t.y0 || p.iterations == 0) return out_;
  for (int i = std::max(0, t.y0 - p.iterations); i <= t.y1; ++i)
    for (int j = std::max(0, t.x0 - p.iterations); j <= t.x1; ++j) {
      const float v = E.pixels[std::size_t(i) * E.width + j];
      if (!(v >= 0.0f && v <= 1.0f)) throw SfsError("brightness must be in [0, 1] (NaN or out of range found)");
    }
  if (p.precision == Precision::f32)
    window<float>(E, p.iterations, t);
  else
    window<double>(E, p.iterations, t);
  return out_;
}

void SfsSolver::continue_from(const Image& depth, const SfsParams& p) {
  out_ = depth;
  last_ = p;
  solved_ = true;
}

const Image& SfsSolver::solve(const Image& E, const SfsParams& p) {
  if (E.width <= 0 || E.height <= 0 || E.pixels.size() != std::size_t(E.width) * E.height)
    throw SfsError("shape from shading needs a non-empty image");
  if (p.iterations < 0 || p.iterations > 100000) throw SfsError("iterations must be in [0, 100000]");
  if (!(p.light.z > 0) || !std::isfinite(p.light.x) || !std::isfinite(p.light.y))
    throw SfsError("light must be finite with Z > 0");
  for (float v : E.pixels)
    if (!(v >= 0.0f && v <= 1.0f)) throw SfsError("brightness must be in [0, 1] (NaN or out of range found)");
  const Consts c = consts_of(p);
  last_ = p;
  solved_ = true;
  if (p.precision == Precision::f32)
    sweeps<float>(E, c, p.iterations, fz0_, fz1_, fs0_, fs1_, out_);
  else
    sweeps<double>(E, c, p.iterations, z0_, z1_, s0_, s1_, out_);
  return out_;
}

Image tsai_shah(const Image& E, const SfsParams& p) {
  SfsSolver solver;
  return solver.solve(E, p);
}

}  // namespace sketch
