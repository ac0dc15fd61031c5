// SFS depth → height field h ∈ [0,1], and its application to the mesh (thesis §3.2.4,
// Eq. 3.4).
#pragma once

#include <memory>
#include <vector>

#include "sketch/image.hpp"
#include "sketch/indexed_mesh.hpp"
#include "sketch/polygon.hpp"
#include "sketch/shading/canvas.hpp"
#include "sketch/shading/sfs.hpp"
#include "sketch/silhouette.hpp"

namespace sketch {

// Inside mask of the silhouette loops (mesh frame) on the canvas: 1 where a pixel centre is
// inside, 0 outside (even-odd, so holes work).
Image silhouette_mask(const std::vector<Polygon>& loops, CanvasSize canvas);
// The same for a drawing's parts: the union of the solid parts less the holes.
Image silhouette_mask(const std::vector<DrawingPart>& parts, CanvasSize canvas);

// The same over a window of the canvas only (inclusive, clipped to it): pixel (x, y) of the
// result is canvas pixel (window.x0 + x, window.y0 + y).
Image silhouette_mask(const std::vector<DrawingPart>& parts, CanvasSize canvas, PixelBox window);

// Euclidean distance (px) from each inside pixel centre to the nearest outside one; 0
// outside (Felzenszwalb–Huttenlocher exact distance transform).
Image distance_to_outside(const Image& mask);

// h from the SFS response: Z of the shading canvas minus Z of blank paper under the same
// light and sweeps, signed so that ink responds positively, divided by its maximum and
// clamped to [0,1]. Blank paper gives 0, the strongest response of the ink 1. An empty
// or blank canvas gives h = 0 everywhere.
Image height_field(const Image& shading_canvas, const SfsParams& sfs);

// The same held over the window where it can differ from 0 (h's pixel (x, y) is canvas
// pixel (x0 + x, y0 + y); 0 beyond it), for a canvas that is blank paper (1) outside `ink`
// (inclusive): only that box is read. The values are height_field's, bit for bit; a
// canvas with no ink there gives an empty h.
struct FieldWindow {
  Image h;
  int x0 = 0, y0 = 0;
  ImageView view() const { return {h, x0, y0}; }
  Image whole(CanvasSize canvas) const;  // as height_field gives it
};
FieldWindow height_field_window(const Image& shading_canvas, const SfsParams& sfs, PixelBox ink);

// The depth of blank paper that height_field subtracts: it depends on the canvas size and
// the SFS parameters only, so it is computed once per process for each (the last four
// kept) — the viewer builds a model for every stroke. (A solver continues from it where
// ink is first laid on blank paper: SfsSolver::continue_from.)
std::shared_ptr<const Image> blank_depth(CanvasSize canvas, const SfsParams& sfs);

enum class Displace { z, normal };

struct ApplyParams {
  double depth_px = 6.0;  // D of Eq. 3.4's scaling
  bool emboss = false;    // default: ink carves grooves; emboss raises ridges
  bool both_sides = false;
  Displace displace = Displace::z;
  // Displacement fades in over this distance from the silhouette (smoothstep), so the
  // rim seam never moves and triangles near it never fold.
  double fade_px = 6.0;
};

struct ApplyReport {
  std::size_t moved = 0;
  double max_displacement = 0;
  std::size_t limited = 0;  // offsets reduced so that no triangle turned over
};

// Eq. 3.4: Δ = D · mean of the 3×3 height-field neighbourhood at (⌊x⌋, ⌊y⌋) (canvas
// pixels; outside the canvas counts as 0), times the fade. h and the rim's distance are
// canvas-sized, whole or held over the window that matters (ImageView). Front vertices
// move (back ones too with both_sides); rim vertices never. Carving along z never takes a
// vertex past 10 % of its height, so front and back never cross; offsets that would turn
// a triangle over are reduced until none does.
ApplyReport apply_height_field(IndexedMesh& mesh, const ImageView& h, const ImageView& rim_distance, CanvasSize canvas,
                               const ApplyParams& params);

// Area-weighted vertex normals of an indexed mesh (outward for our orientation).
std::vector<Vec3> vertex_normals(const IndexedMesh& mesh);

}  // namespace sketch
