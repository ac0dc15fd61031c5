#include "sketch/shading/sfs.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sketch;

namespace {

// A Lambertian sphere of radius r in the middle of a W×H image, lit from `l`: Z from the
// known depth, E = max(0, n·s). Background is a plane facing the viewer.
Image lambertian_sphere(int W, int H, double r, Light l) {
  Image e(W, H, 0.0f);
  const double n = std::sqrt(l.x * l.x + l.y * l.y + l.z * l.z);
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const double x = j - W / 2.0, y = i - H / 2.0, d2 = x * x + y * y;
      double nx = 0, ny = 0, nz = 1;
      if (d2 < r * r) {
        const double z = std::sqrt(r * r - d2);
        nx = x / r, ny = y / r, nz = z / r;
      }
      // The reference's R with p = −∂z/∂x etc. is (1 + p Ps + q Qs)/…; n·s with n ∝ (−p, −q, 1).
      e.at(j, i) = static_cast<float>(std::max(0.0, (-nx * -l.x - ny * -l.y + nz * l.z) / n));
    }
  return e;
}

// The equations of docs/sfs.md, written out plainly, pixel by pixel, in T.
template <class T>
std::vector<T> scalar_reference(const Image& E, Light l, int iterations) {
  const int W = E.width, H = E.height;
  T Sx = static_cast<T>(l.x), Sy = static_cast<T>(l.y), Sz = static_cast<T>(l.z);
  if (Sx == 0 && Sy == 0) Sx = Sy = static_cast<T>(0.01);
  const T Ps = Sx / Sz, Qs = Sy / Sz, Wn = static_cast<T>(1e-8);
  std::vector<T> Z(W * H, 0), S(W * H, 1), Zn(W * H), Sn(W * H);
  for (int it = 0; it < iterations; ++it) {
    for (int i = 0; i < H; ++i)
      for (int j = 0; j < W; ++j) {
        T p = 0, q = 0;
        if (i > 0 && j > 0) {
          p = Z[i * W + j] - Z[i * W + j - 1];
          q = Z[i * W + j] - Z[(i - 1) * W + j];
        }
        const T pq = 1 + p * p + q * q, pqs = 1 + Ps * Ps + Qs * Qs;  // in T throughout
        const T R = (1 + p * Ps + q * Qs) / (std::sqrt(pq) * std::sqrt(pqs));
        const T f = E.pixels[i * W + j] - std::max(T(0), R);
        const T df = -((Ps + Qs) / (std::sqrt(pq) * std::sqrt(pqs)) -
                       (p + q) * (1 + p * Ps + q * Qs) / (std::sqrt(pq * pq * pq) * std::sqrt(pqs)));
        const T K = S[i * W + j] * df / (Wn + S[i * W + j] * df * df);
        Sn[i * W + j] = (1 - K * df) * S[i * W + j];
        Zn[i * W + j] = Z[i * W + j] - K * f;
      }
    std::swap(Z, Zn);
    std::swap(S, Sn);
  }
  return Z;
}

const Light kFrontal{0, 0, 1}, kOblique{1, 0.5, 1};

}  // namespace

class SfsLights : public ::testing::TestWithParam<Light> {};

// Iteration 1 from Z⁰ = 0 (p = q = 0 everywhere) has a closed form:
// Z¹ = (E − R(0,0))·√(1+Ps²+Qs²)/(Ps+Qs), up to the gain's Wn: K = 1/df · S df²/(Wn + S df²),
// a relative error of Wn/df² (2.5e-5 for the nudged frontal light, 1e-8 oblique).
TEST_P(SfsLights, FirstSweepHasTheClosedForm) {
  const Light l = GetParam();
  const Image e = lambertian_sphere(96, 64, 24, l);
  SfsParams p;
  p.light = l;
  p.iterations = 1;
  const Image z = tsai_shah(e, p);
  double sx = l.x, sy = l.y;
  if (sx == 0 && sy == 0) sx = sy = 0.01;
  const double ps = sx / l.z, qs = sy / l.z, pqs = 1 + ps * ps + qs * qs;
  const double r0 = 1 / std::sqrt(pqs), df = -(ps + qs) / std::sqrt(pqs);
  const double rel = 1e-8 / (df * df) + 1e-6;
  for (std::size_t k = 0; k < e.pixels.size(); ++k) {
    const double want = (e.pixels[k] - r0) * std::sqrt(pqs) / (ps + qs);
    ASSERT_NEAR(z.pixels[k], want, rel * std::abs(want) + 1e-5) << "pixel " << k;
  }
}

TEST_P(SfsLights, SweepsAreFiniteAndDeterministic) {
  const Image e = lambertian_sphere(64, 48, 18, GetParam());
  for (Precision prec : {Precision::f64, Precision::f32})
    for (int n : {1, 2, 200}) {
      SfsParams p;
      p.light = GetParam();
      p.iterations = n;
      p.precision = prec;
      const Image a = tsai_shah(e, p), b = tsai_shah(e, p);
      for (std::size_t k = 0; k < a.pixels.size(); ++k) {
        ASSERT_TRUE(std::isfinite(a.pixels[k])) << n << " sweeps";
        ASSERT_EQ(a.pixels[k], b.pixels[k]);
      }
    }
}

// Both precisions match the plain scalar transcription of the equations to 1e-4
// (relative to |Z| where Z is large: the frontal light's Z reaches ~50).
TEST_P(SfsLights, MatchesThePlainScalarEquations) {
  const Image e = lambertian_sphere(64, 48, 18, GetParam());
  for (int n : {1, 2, 10}) {
    SfsParams p;
    p.light = GetParam();
    p.iterations = n;
    p.precision = Precision::f64;
    const Image z64 = tsai_shah(e, p);
    const auto r64 = scalar_reference<double>(e, GetParam(), n);
    p.precision = Precision::f32;
    const Image z32 = tsai_shah(e, p);
    const auto r32 = scalar_reference<float>(e, GetParam(), n);
    for (std::size_t k = 0; k < r64.size(); ++k) {
      ASSERT_NEAR(z64.pixels[k], r64[k], 1e-4 * std::max(1.0, std::abs(r64[k]))) << n << " sweeps, pixel " << k;
      ASSERT_NEAR(z32.pixels[k], r32[k], 1e-4 * std::max(1.0f, std::abs(r32[k]))) << n << " sweeps, pixel " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(FrontalAndOblique, SfsLights, ::testing::Values(kFrontal, kOblique),
                         [](const auto& info) { return info.index == 0 ? "frontal" : "oblique"; });

// Why float64 is the default: with an oblique light, 1 − K·df rounds to exactly 0 in
// float32 after one sweep, S freezes and so does Z (row 0, where p = q = 0, shows it
// cleanly); float64 keeps moving.
TEST(Sfs, Float32FreezesWhereFloat64KeepsMoving) {
  const Image e = lambertian_sphere(64, 48, 18, kOblique);
  SfsParams p;
  p.light = kOblique;
  auto run = [&](Precision prec, int n) {
    p.precision = prec;
    p.iterations = n;
    return tsai_shah(e, p);
  };
  const Image f1 = run(Precision::f32, 1), f2 = run(Precision::f32, 2);
  const Image d1 = run(Precision::f64, 1), d2 = run(Precision::f64, 2);
  int frozen = 0, moving = 0;
  for (int j = 0; j < e.width; ++j) {
    frozen += f1.at(j, 0) == f2.at(j, 0);
    moving += d1.at(j, 0) != d2.at(j, 0);
  }
  EXPECT_EQ(frozen, e.width);
  EXPECT_EQ(moving, e.width);
}

TEST(Sfs, RejectsBadInput) {
  SfsParams p;
  EXPECT_THROW(tsai_shah(Image(), p), SfsError);
  Image e(4, 4, 0.5f);
  e.at(1, 1) = std::nanf("");
  EXPECT_THROW(tsai_shah(e, p), SfsError);
  e.at(1, 1) = 1.5f;
  EXPECT_THROW(tsai_shah(e, p), SfsError);
  p.light.z = 0;
  EXPECT_THROW(tsai_shah(Image(4, 4, 0.5f), p), SfsError);
}

TEST(Sfs, SolverReuseGivesTheSameResult) {
  const Image a = lambertian_sphere(40, 30, 10, kOblique), b = lambertian_sphere(30, 20, 8, kFrontal);
  SfsParams p;
  p.iterations = 5;
  SfsSolver s;
  const Image first = s.solve(a, p);
  (void)s.solve(b, p);  // a different size in between
  const Image again = s.solve(a, p);
  EXPECT_EQ(first.pixels, again.pixels);
  EXPECT_EQ(first.pixels, tsai_shah(a, p).pixels);
}
