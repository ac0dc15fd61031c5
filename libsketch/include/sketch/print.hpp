// Printing a model at the size it was drawn: a flat back to stand on, and a check of the
// thinnest wall the printer would have to make.
#pragma once

#include <cstddef>
#include <string>

#include "sketch/indexed_mesh.hpp"
#include "sketch/silhouette.hpp"

namespace sketch {

// The front half on a plinth: every back vertex moved to z = −base (the rim stays at z = 0,
// so the sides rise straight from the base's edge). The mesh stays closed, its front — the
// relief — untouched; it stands on the plane z = −base. `mesh` in mm.
IndexedMesh flatten_for_print(const IndexedMesh& mesh, double base_mm);

struct WallCheck {
  double min_wall_mm = 0;
  bool ok = true;
  std::size_t thin_pixels = 0;  // canvas pixels of the silhouette narrower than min_wall
  double thinnest_mm = 0;       // the width at the middle of the narrowest place
  double x_mm = 0, y_mm = 0;    // there, in the mesh's frame (mm, y up)
  std::string describe() const;
};

// Where the silhouette (the front half's projection, rasterized over the canvas at
// `mm_per_px`) is narrower than `min_wall_mm`: what a morphological opening with a disc of
// that diameter removes. The height is the plinth's at least, so the outline's width is
// the wall that can be too thin. `mesh` in mm.
WallCheck check_walls(const IndexedMesh& mesh, double mm_per_px, CanvasSize canvas, double min_wall_mm);

}  // namespace sketch
