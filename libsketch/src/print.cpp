#include "sketch/print.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "normal_map.hpp"
#include "sketch/shading/heightfield.hpp"

namespace sketch {

IndexedMesh flatten_for_print(const IndexedMesh& mesh, double base_mm) {
  IndexedMesh out = mesh;
  for (std::size_t i = 0; i < out.vertices.size(); ++i) {
    const bool back = out.side.size() == out.vertices.size() ? out.side[i] < 0 : out.vertices[i][2] < 0;
    if (back && !(out.on_rim.size() == out.vertices.size() && out.on_rim[i])) out.vertices[i][2] = -base_mm;
  }
  return out;
}

std::string WallCheck::describe() const {
  if (ok) return fmt::format("no wall thinner than {:g} mm", min_wall_mm);
  return fmt::format("{:.1f} mm² of the outline is narrower than {:g} mm; the narrowest, {:.2f} mm, is at x {:.1f} mm, "
                     "y {:.1f} mm — draw it wider there, or print it larger (--size-mm)",
                     double(thin_pixels), min_wall_mm, thinnest_mm, x_mm, y_mm);
}

WallCheck check_walls(const IndexedMesh& mesh, double mm_per_px, CanvasSize canvas, double min_wall_mm) {
  WallCheck c;
  c.min_wall_mm = min_wall_mm;
  const int w = canvas.width, h = canvas.height;
  Image mask(w, h, 0.0f);
  for (const Triangle& t : mesh.triangles)
    if (half_of(mesh, t) > 0)
      for_each_texel(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], w, h, mm_per_px,
                     [&](std::size_t k, float, float, float) { mask.pixels[k] = 1; });
  // Opening with a disc of radius r: the pixels deeper than r inside (eroded), and those
  // within r of them; what is left of the mask is narrower than 2r.
  const double r = 0.5 * min_wall_mm / mm_per_px;
  const Image depth = distance_to_outside(mask);
  Image not_eroded(w, h, 0.0f);
  for (std::size_t k = 0; k < mask.pixels.size(); ++k) not_eroded.pixels[k] = depth.pixels[k] > r ? 0.0f : 1.0f;
  const Image to_eroded = distance_to_outside(not_eroded);  // from each pixel to the eroded set
  double deepest = -1;
  for (std::size_t k = 0; k < mask.pixels.size(); ++k) {
    if (mask.pixels[k] == 0 || depth.pixels[k] > r || to_eroded.pixels[k] <= r) continue;
    ++c.thin_pixels;
    if (depth.pixels[k] > deepest) {
      deepest = depth.pixels[k];
      const int i = int(k % std::size_t(w)), row = int(k / std::size_t(w));
      c.x_mm = (i + 0.5) * mm_per_px, c.y_mm = (h - row - 0.5) * mm_per_px;
    }
  }
  c.ok = c.thin_pixels == 0;
  // A strip 2d wide has its middle d from the outside (less half a pixel of sampling).
  if (!c.ok) c.thinnest_mm = 2 * deepest * mm_per_px;
  // The area in mm².
  c.thin_pixels = static_cast<std::size_t>(std::lround(double(c.thin_pixels) * mm_per_px * mm_per_px));
  return c;
}

}  // namespace sketch
