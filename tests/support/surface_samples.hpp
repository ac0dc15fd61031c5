// A mesh's front and back as height samples on a lattice, for comparing two meshes of the
// same outline point by point (the adaptive mesh against the uniform one): each sample
// takes the z of the triangle over it, found by rasterizing every triangle, so nothing
// of the mesher's own structure is assumed.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sketch/indexed_mesh.hpp"

namespace sketch::test {

struct SurfaceSamples {
  double x0 = 0, y0 = 0, step = 1;
  int nx = 0, ny = 0;
  std::vector<double> front, back;  // NaN where no triangle covers the sample

  // Samples every `step` px from (x0, y0), over [x0, x0 + nx·step) × [y0, y0 + ny·step).
  SurfaceSamples(const IndexedMesh& m, double x0_, double y0_, double step_, int nx_, int ny_)
      : x0(x0_), y0(y0_), step(step_), nx(nx_), ny(ny_) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    front.assign(std::size_t(nx) * ny, nan), back.assign(std::size_t(nx) * ny, nan);
    for (const Triangle& t : m.triangles) {
      const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      int side = 0;
      for (auto v : t) side += m.side[v];
      if (side == 0) continue;  // all on the rim (a vertical cap): no graph over the plane
      const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
      if (area == 0) continue;
      const double lx = std::min({a[0], b[0], c[0]}), hx = std::max({a[0], b[0], c[0]});
      const double ly = std::min({a[1], b[1], c[1]}), hy = std::max({a[1], b[1], c[1]});
      const int i0 = std::max(0, int(std::ceil((lx - x0) / step))), i1 = std::min(nx - 1, int(std::floor((hx - x0) / step)));
      const int j0 = std::max(0, int(std::ceil((ly - y0) / step))), j1 = std::min(ny - 1, int(std::floor((hy - y0) / step)));
      std::vector<double>& out = side > 0 ? front : back;
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const double x = x0 + i * step, y = y0 + j * step;
          const double la = ((b[0] - x) * (c[1] - y) - (b[1] - y) * (c[0] - x)) / area;
          const double lb = ((c[0] - x) * (a[1] - y) - (c[1] - y) * (a[0] - x)) / area;
          const double lc = 1 - la - lb;
          const double eps = -1e-9;
          if (la < eps || lb < eps || lc < eps) continue;
          out[std::size_t(j) * nx + i] = la * a[2] + lb * b[2] + lc * c[2];
        }
    }
  }
};

// The largest |z| difference where both cover a sample, and how many samples both cover.
struct SurfaceDeviation {
  double largest = 0;
  std::size_t compared = 0, only_one = 0;
};

inline SurfaceDeviation deviation(const SurfaceSamples& a, const SurfaceSamples& b) {
  SurfaceDeviation d;
  for (const auto* pair : {&a.front, &a.back}) {
    const std::vector<double>& other = pair == &a.front ? b.front : b.back;
    for (std::size_t k = 0; k < pair->size(); ++k) {
      const double p = (*pair)[k], q = other[k];
      if (std::isnan(p) != std::isnan(q)) ++d.only_one;
      if (std::isnan(p) || std::isnan(q)) continue;
      ++d.compared;
      d.largest = std::max(d.largest, std::abs(p - q));
    }
  }
  return d;
}

// Samples at a quarter of `spacing`, offset by an eighth so none falls on a grid line,
// over the mesh's extent.
inline SurfaceSamples samples_between_nodes(const IndexedMesh& m, double spacing) {
  double lx = std::numeric_limits<double>::max(), ly = lx, hx = -lx, hy = -lx;
  for (const Vec3& v : m.vertices) lx = std::min(lx, v[0]), ly = std::min(ly, v[1]), hx = std::max(hx, v[0]), hy = std::max(hy, v[1]);
  const double step = spacing / 4;
  const double x0 = std::floor(lx) + spacing / 8, y0 = std::floor(ly) + spacing / 8;
  return SurfaceSamples(m, x0, y0, step, int((hx - x0) / step) + 1, int((hy - y0) / step) + 1);
}

}  // namespace sketch::test
