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

#include <array>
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

// Which half a triangle lies in: the side of its first vertex off the rim (a triangle of
// three rim vertices by its normal's z): +1 front, −1 back.
int half_of(const IndexedMesh& m, const Triangle& t);

}  // namespace sketch
