// Normal maps that carry a full mesh's detail onto a simplified one (glTF normalTexture):
// both are rasterized over the canvas — the model's UV space (u = x / W, v = 1 − y / H) —
// front and back half each into a map of its own (they share UVs). A texel holds the full
// mesh's interpolated normal in the simplified mesh's tangent frame there, as a renderer
// builds it from the file: interpolated vertex normal N, tangent T (the canvas's x
// direction in the surface) and B = cross(N, T) · w with w = +1, each normalized, the
// texel's vector m solving [T B N] m = n (the frame need not be orthogonal), then m
// normalized and stored as (m + 1) / 2 in 8-bit RGB.
//
// Only for a mesh that kept at least kMapMinShare of the full one's triangles: fewer, and
// its long thin triangles' frames turn steeply within a texel, which filtering blurs into
// streaks; the bytes then buy more geometry instead (measured: docs/take-home.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sketch/indexed_mesh.hpp"

namespace sketch {

constexpr double kMapMinShare = 1.0 / 8;

struct NormalMaps {
  int width = 0, height = 0;
  // Front (side +1) and back (side −1), width × height RGB rows from the top; empty when
  // that half shows no detail the simplified mesh lacks (every texel within 1°).
  std::array<std::vector<std::uint8_t>, 2> rgb;
  std::vector<std::array<float, 4>> tangents;  // per vertex of the simplified mesh (w = +1)
};

// `units_per_pixel`: mesh units per canvas pixel (1, or the mm a pixel is).
NormalMaps bake_normal_maps(const IndexedMesh& simplified, const std::vector<std::array<float, 3>>& simplified_normals,
                            const IndexedMesh& detail, int width, int height, double units_per_pixel);

// Calls f(texel index, barycentrics l0, l1, l2) for every texel centre inside the
// triangle's projection onto a w × h grid over the canvas, `upp` mesh units a texel
// (texel (i, r) is at x = (i + ½)·upp, y = (h − r − ½)·upp: rows from the top, y up).
template <class F>
void for_each_texel(const Vec3& a, const Vec3& b, const Vec3& c, int w, int h, double upp, F&& f) {
  const double ax = a[0] / upp, ay = h - a[1] / upp, bx = b[0] / upp, by = h - b[1] / upp, cx = c[0] / upp, cy = h - c[1] / upp;
  const double area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, int(std::floor(std::min({ax, bx, cx}) - 0.5))), x1 = std::min(w - 1, int(std::ceil(std::max({ax, bx, cx}))));
  const int y0 = std::max(0, int(std::floor(std::min({ay, by, cy}) - 0.5))), y1 = std::min(h - 1, int(std::ceil(std::max({ay, by, cy}))));
  for (int r = y0; r <= y1; ++r)
    for (int i = x0; i <= x1; ++i) {
      const double px = i + 0.5, py = r + 0.5;
      const double l1 = ((px - ax) * (cy - ay) - (cx - ax) * (py - ay)) / area;
      const double l2 = ((bx - ax) * (py - ay) - (px - ax) * (by - ay)) / area;
      const double l0 = 1 - l1 - l2;
      constexpr double e = -1e-9;
      if (l0 >= e && l1 >= e && l2 >= e) f(std::size_t(r) * std::size_t(w) + std::size_t(i), float(l0), float(l1), float(l2));
    }
}

// Which half a triangle lies in: the side of its first vertex off the rim (a triangle of
// three rim vertices by its normal's z): +1 front, −1 back.
int half_of(const IndexedMesh& m, const Triangle& t);

}  // namespace sketch
