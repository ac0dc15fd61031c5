// Silhouette → closed inflated mesh by the thesis's sweep-line slabs (§3.2.2,
// Eq. 3.1–3.3, Fig. 3.7–3.12), made watertight.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <vector>

#include "sketch/indexed_mesh.hpp"
#include "sketch/model_errors.hpp"
#include "sketch/polygon.hpp"

namespace sketch {

enum class SweepAxis { x, y };  // the axis the sweep advances along

struct InflateParams {
  double sls_px = 1.0;        // Sweep Line Spacing (Eq. 3.1/3.2)
  double tec_px = 1.0;        // Triangulation Edge Constant (Fig. 3.9)
  double ic = 0.6;            // Inflation Constant (Eq. 3.3): 0 flat, 1 round sections (the thesis's objects, Ch. 4)
  double thickness_px = 2.0;  // slab thickness used when ic == 0
  double raised = 0.5;        // a raised part's height over its parent, relative to its own inflation
  // The general method's Poisson solve stops at this relative residual: its vertices then
  // lie within 10⁻⁴ px of the exact discrete solution's (tested on the gallery).
  double solver_tolerance = 1e-5;
  // The memory a build may use, bytes (sketch/budget.hpp; 0: 80 % of what is available).
  // Not a parameter of the model: two builds that differ only in it give the same mesh.
  std::size_t memory_budget = 0;
  // Adaptive meshing (general method): whole cells are merged into square blocks up to
  // 64 cells a side wherever the blocks' surface stays within this many px (in z) of every
  // grid node it covers, the shading's relief included; 0: every cell on its own.
  double adaptive_error_px = 0;
  bool operator==(const InflateParams&) const = default;
};

// Polygons are in the mesh frame (x right, y up). Lines perpendicular to the axis of
// larger extent (thesis: d_max,x ≥ d_max,y sweeps along x with lines parallel to y).
SweepAxis choose_sweep_axis(const std::vector<Polygon>& loops);

// Meshes each simple loop along `axis`. Every loop must be monotone along it; the loops
// must not overlap. Throws ModelError otherwise.
IndexedMesh inflate_sweep(const std::vector<Polygon>& loops, SweepAxis axis,
                          const InflateParams& params);

struct GeneralReport {
  std::size_t solver_iterations = 0;  // multigrid-preconditioned CG iterations after the full-multigrid guess
  double relative_residual = 0;       // the largest of the solves' (one per part)
  double grid_ms = 0, solve_ms = 0, blocks_ms = 0, mesh_ms = 0;  // where the time went (blocks: adaptive meshing's)
  std::vector<double> vertex_u;  // each vertex's u (0 on the rim): what reheight needs
};

// Any silhouette: the loops by the even-odd rule (an outline inside another is a
// hole, one inside a hole an island), several objects at once. Height z = IC·√u with
// −Δu = 4, u = 0 on the outline (a sphere for a disk); grid spacing SLS, cut cells on the
// outline (TEC is not used). docs/mesh.md explains the method and its choice.
IndexedMesh inflate_general(const std::vector<Polygon>& loops, const InflateParams& params,
                            GeneralReport* report = nullptr);

// One part of a drawing for the general inflation (silhouette.hpp makes them from the
// strokes): a solid part (an outline, an attached part, a tube) is inflated by its own
// outline and joined to the others by the union of their solids (each symmetric about the
// drawing plane, so the union keeps the taller surface); a raised part sits on the part it
// is in, its height `raised` × its own inflation added; a hole is cut from the part it is
// in and from the drawing.
struct PartShape {
  enum class Kind { solid, raised, hole };
  Region region;
  Kind kind = Kind::solid;
  int parent = -1;  // raised, hole: the index of the part it is in; solid: a hole it stands in (an island), or -1
};

// An open stroke inside a part: a groove along `points` (mesh frame) on the front, its
// depth a fraction of the local height at the line, raised-cosine across `width_px`.
struct GrooveLine {
  std::vector<Vec2> points;
  double width_px = 8;
  double depth = 0.3;
};

// The parts as one closed, oriented 2-manifold (one connected piece per group of parts
// that touch): one grid of spacing SLS over the domain (the union of the solid parts less
// the holes), each part's −Δu = 4 on its own outline, heights combined as above. Throws
// ModelError for bad parameters or parts, ModelCancelled once `stop` is requested (looked
// at before each solve, each of its iterations and the mesh). The solve and the mesher
// run on two threads for a large grid.
IndexedMesh inflate_parts(const std::vector<PartShape>& parts, const std::vector<GrooveLine>& grooves,
                          const InflateParams& params, GeneralReport* report = nullptr, std::stop_token stop = {});

// What an adaptive mesh (InflateParams::adaptive_error_px) must follow besides the height
// from u: the z offset (px) the shading will add to a vertex at (x, y) (mesh frame) with
// height z on `side` (+1 front, −1 back).
using SurfaceDetail = std::function<double(double x, double y, double z, int side)>;
// Asked for the SurfaceDetail once the solve is done, so what it needs (the shading's
// canvas-sized images) is made after the solver's buffers are gone, not beside them.
using SurfaceDetailSource = std::function<SurfaceDetail()>;

// The general method's height of a vertex from its u: IC·√u, or the rounded slab of
// `thickness_px` at IC = 0; never below 10⁻³ SLS.
double general_height(double u, const InflateParams& params);

// A change of IC (both > 0) or of the thickness (at IC = 0) moves only the general
// method's vertices' z: each part's u, and so each vertex's, does not depend on them.
// Gives `mesh` (inflate_parts's with `from`) the heights inflate_parts makes with `to`,
// from GeneralReport::vertex_u; false (the mesh untouched) when `to` changes more than
// that. Throws ModelError for a bad IC or thickness.
bool reheight(IndexedMesh& mesh, const std::vector<double>& vertex_u, const InflateParams& from,
              const InflateParams& to);

// Why the sweep method cannot mesh these loops with these parameters (a loop not monotone
// along `axis`, a pinch, nested or overlapping loops, a bad parameter), or nullopt when
// inflate_sweep will succeed: the question `--inflate auto` asks.
std::optional<std::string> sweep_refusal(const std::vector<Polygon>& loops, SweepAxis axis,
                                         const InflateParams& params);

// The cross-section height of Eq. 3.3 at offset d from the midpoint of a slab edge of
// half-length l, or the rounded slab of `thickness_px` when ic == 0.
double section_height(double l, double d, const InflateParams& params);

}  // namespace sketch
