// What a build needs in memory, told before it starts: parameters whose grid, mesh or
// canvas would need more than the budget are refused up front, with the figures and the
// finest setting that fits, instead of a build that runs for minutes and is killed.
#pragma once

#include <cstddef>

#include "sketch/silhouette.hpp"

namespace sketch {

// The bytes a build may use: `configured` when not 0, else 80 % of what the machine has
// available now (/proc/meminfo MemAvailable), or no limit where that cannot be read.
std::size_t memory_budget(std::size_t configured);

// Upper bounds, measured (docs/performance.md, "What a build needs"): a node of the
// inflation's grid — its grid arrays, the solve's vectors, the mesh's two vertices
// (front and back) with their triangles, the shading's pass over them — counting every
// node of the drawing's bounding box as inside; a pixel of the canvas and its images.
inline constexpr double kBytesPerGridNode = 360;
inline constexpr double kBytesPerCanvasPixel = 48;

// Throws ModelError when a grid of spacing `sls` px over a drawing of `width` × `height`
// px (and `tec` px along the lines: the sweep; the grid's own spacing otherwise) needs
// more than the budget (memory_budget(configured)), naming the nodes, the bytes, the
// budget and the finest SLS that fits (with TEC = SLS).
void check_grid_budget(double width, double height, double sls, double tec, std::size_t configured);
// The same for a canvas (the shading's images), naming the largest canvas of its shape
// that fits.
void check_canvas_budget(const CanvasSize& canvas, std::size_t configured);
// The finest SLS (px, as TEC too) whose grid over `width` × `height` px fits `budget`.
double finest_sls(double width, double height, std::size_t budget);

}  // namespace sketch
