// The general inflation: any silhouette — non-monotone, branching, with holes,
// several objects. Height is the square root of a Poisson solution over the silhouette
// domain, −Δu = 4 with u = 0 on the outline, z = IC·√u: exactly a sphere for a disk
// (u = r² − ρ²), smooth everywhere (u is smooth, so no steps where sweep intervals would
// split or merge). The domain is meshed on a grid of spacing SLS with cut cells along
// the outline, whose points lie exactly on the polygon.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <tuple>

#include "sketch/inflate.hpp"
#include "sketch/budget.hpp"
#include "proto/elapsed.hpp"
#include "internal.hpp"
#include "general/grid.hpp"
#include "general/adaptive.hpp"
#include "general/mesher.hpp"
#include "general/poisson.hpp"
#include "halves.hpp"

namespace sketch {

using general::both;
using general::Grid;
using general::kSplitEntries;
using general::mesh_cut_cells;
using general::solve_poisson;

namespace {

// The IC and the thickness the heights are made with (inflate_parts, reheight).
void check_heights(const InflateParams& p) {
  if (!std::isfinite(p.ic) || p.ic < 0) throw ModelError("IC must be a number >= 0");
  if (p.ic == 0 && !(p.thickness_px > 0)) throw ModelError("IC = 0 needs a positive --thickness");
}

// Distance from p to the polyline (segments between consecutive points).
double distance_to_polyline(const std::vector<Vec2>& line, Vec2 p) {
  double best = std::numeric_limits<double>::max();
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2 a = line[k], d = line[k + 1] - a;
    const double len2 = d.x * d.x + d.y * d.y;
    const double t = len2 > 0 ? std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, distance(p, a + t * d));
  }
  if (line.size() == 1) best = distance(p, line[0]);
  return best;
}

// The parts' domain (the union of the solid parts less the holes, with the islands that
// stand in holes), after checking that every part has an outline and every raised part or
// hole names the part it is in.
Domain part_domain(const std::vector<PartShape>& parts) {
  Domain domain;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PartShape& part = parts[i];
    if (part.region.loops.empty()) throw ModelError("a part of the silhouette has no outline");
    for (const auto& l : part.region.loops)
      if (l.size() < 3) throw ModelError("silhouette has fewer than 3 points after resampling");
    if (part.kind != PartShape::Kind::solid &&
        (part.parent < 0 || static_cast<std::size_t>(part.parent) >= parts.size() || part.parent == static_cast<int>(i)))
      throw ModelError("a raised part or hole must name the part it is in");
    const bool island = part.kind == PartShape::Kind::solid && part.parent >= 0 &&
                        static_cast<std::size_t>(part.parent) < parts.size() &&
                        parts[static_cast<std::size_t>(part.parent)].kind == PartShape::Kind::hole;
    (part.kind == PartShape::Kind::hole ? domain.sub : island ? domain.islands : domain.add).push_back(&part.region);
  }
  if (domain.add.empty()) throw ModelError("the silhouette is only holes");

  return domain;
}

// Each grid node's front and back "u" (the height's source, general_height): one part's
// own solve on the whole grid, or every part's on its own box of the grid with the raised
// parts stacked on theirs, the union's taller surface, and the grooves cut in the front.
struct NodeHeights {
  std::vector<double> uf, ub;  // ub empty: the back is the front's (one part, no grooves)
  std::size_t iterations = 0;  // the solves' CG iterations together
  double residual = 0;         // the largest relative residual of the solves
  const std::vector<double>& back() const { return ub.empty() ? uf : ub; }
};

NodeHeights node_heights(const std::vector<PartShape>& parts, const std::vector<GrooveLine>& grooves,
                         const Domain& domain, const Grid& g, const InflateParams& p, Halves& team,
                         const std::stop_token& stop) {
  NodeHeights out;
  std::vector<double>& uf = out.uf;
  std::vector<double>& ub = out.ub;
  std::size_t& iterations = out.iterations;
  double& residual = out.residual;
  const std::size_t N = g.inside.size();
  // Each part's own inflation, on the nodes of the grid inside its outline (less the
  // holes in it): u_p with −Δu_p = 4. One part alone (the usual case, and every caller
  // before drawings had parts) is solved on the whole grid, exactly as before.
  if (parts.size() == 1 && grooves.empty()) {
    uf = solve_poisson(domain, g, p.solver_tolerance, team, iterations, residual, stop);
  } else {
    // Heights here are for IC = 1 (z/IC): the parts' u, and so each vertex's, do not
    // depend on the IC, which scales every height alike (reheight).
    auto height_of = [&](double u) { return p.ic > 0 ? std::sqrt(std::max(u, 0.0)) : std::max(u, 0.0); };
    // T_p: a part's height with its raised parts stacked on it (children first: deeper
    // parts later in `order`, processed from the back).
    std::vector<int> depth(parts.size(), 0);
    for (std::size_t i = 0; i < parts.size(); ++i)
      for (int q = parts[i].kind == PartShape::Kind::solid ? -1 : parts[i].parent, guard = 0; q >= 0 && guard < 64;
           q = parts[q].kind == PartShape::Kind::solid ? -1 : parts[q].parent, ++guard)
        ++depth[i];
    std::vector<std::size_t> order(parts.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
    struct Sub {
      int i0 = 0, j0 = 0, nx = 0, ny = 0;
      std::vector<double> t;  // T on the sub-grid's nodes
    };
    std::vector<Sub> sub(parts.size());
    std::vector<Region const*> holes_of;
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const std::size_t i = *it;
      const PartShape& part = parts[i];
      if (part.kind == PartShape::Kind::hole) continue;
      Domain own;
      own.add.push_back(&part.region);
      for (const PartShape& h : parts)
        if (h.kind == PartShape::Kind::hole && h.parent == static_cast<int>(i)) own.sub.push_back(&h.region);
      double lx = std::numeric_limits<double>::max(), ly = lx, hx = -lx, hy = -lx;
      for (const auto& l : part.region.loops)
        for (const Vec2& q : l) lx = std::min(lx, q.x), ly = std::min(ly, q.y), hx = std::max(hx, q.x), hy = std::max(hy, q.y);
      Sub& s = sub[i];
      s.i0 = std::clamp(static_cast<int>(std::floor((lx - g.x0) / g.h)) - 1, 0, g.nx - 1);
      s.j0 = std::clamp(static_cast<int>(std::floor((ly - g.y0) / g.h)) - 1, 0, g.ny - 1);
      const int i1 = std::clamp(static_cast<int>(std::ceil((hx - g.x0) / g.h)) + 1, s.i0, g.nx - 1);
      const int j1 = std::clamp(static_cast<int>(std::ceil((hy - g.y0) / g.h)) + 1, s.j0, g.ny - 1);
      s.nx = i1 - s.i0 + 1, s.ny = j1 - s.j0 + 1;
      const Grid pg(own, g.h, g.x(s.i0), g.y(s.j0), s.nx, s.ny);
      std::size_t its = 0;
      double res = 0;
      const std::vector<double> u = solve_poisson(own, pg, p.solver_tolerance, team, its, res, stop);
      iterations += its;
      residual = std::max(residual, res);
      s.t.resize(u.size());
      for (std::size_t k = 0; k < u.size(); ++k) s.t[k] = height_of(u[k]);
      // Raised parts on this one: their stacked height, scaled, on top.
      for (std::size_t c = 0; c < parts.size(); ++c) {
        if (parts[c].kind != PartShape::Kind::raised || parts[c].parent != static_cast<int>(i)) continue;
        const Sub& cs = sub[c];
        for (int j = 0; j < cs.ny; ++j)
          for (int ii = 0; ii < cs.nx; ++ii) {
            const int gi = cs.i0 + ii - s.i0, gj = cs.j0 + j - s.j0;
            if (gi < 0 || gj < 0 || gi >= s.nx || gj >= s.ny) continue;
            s.t[std::size_t(gj) * s.nx + gi] += p.raised * cs.t[std::size_t(j) * cs.nx + ii];
          }
      }
    }
    // The drawing: where parts overlap, the union keeps the taller surface.
    std::vector<double> z(N, 0.0);
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].kind != PartShape::Kind::solid) continue;
      const Sub& s = sub[i];
      for (int j = 0; j < s.ny; ++j)
        for (int ii = 0; ii < s.nx; ++ii) {
          const std::size_t k = g.id(s.i0 + ii, s.j0 + j);
          z[k] = std::max(z[k], s.t[std::size_t(j) * s.nx + ii]);
        }
    }
    // IC > 0: u = z²; IC = 0: the slab's u, the largest of the parts'.
    auto u_of = [&](double h) { return p.ic > 0 ? h * h : h; };
    if (grooves.empty()) {  // the back's u is the front's (ub stays empty)
      for (double& v : z) v = u_of(v);
      uf = std::move(z);
      return out;
    }
    // Grooves cut the front: the height lowered by `depth` of itself at the line, with a
    // raised-cosine profile out to the groove's half-width.
    std::vector<double> zf = z;
    for (const GrooveLine& gr : grooves) {
      if (gr.points.empty() || !(gr.width_px > 0)) continue;
      double lx = std::numeric_limits<double>::max(), ly = lx, hx = -lx, hy = -lx;
      for (const Vec2& q : gr.points) lx = std::min(lx, q.x), ly = std::min(ly, q.y), hx = std::max(hx, q.x), hy = std::max(hy, q.y);
      const double w = 0.5 * gr.width_px;
      const int i0 = std::max(0, static_cast<int>(std::floor((lx - w - g.x0) / g.h)));
      const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((hx + w - g.x0) / g.h)));
      const int j0 = std::max(0, static_cast<int>(std::floor((ly - w - g.y0) / g.h)));
      const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((hy + w - g.y0) / g.h)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const std::size_t k = g.id(i, j);
          if (!g.inside[k]) continue;
          const double d = distance_to_polyline(gr.points, {g.x(i), g.y(j)});
          if (d >= w) continue;
          const double profile = 0.5 * (1 + std::cos(M_PI * d / w));
          zf[k] = std::min(zf[k], z[k] * (1 - std::clamp(gr.depth, 0.0, 0.9) * profile));
        }
    }
    uf.resize(N), ub.resize(N);
    for (std::size_t k = 0; k < N; ++k) uf[k] = u_of(zf[k]), ub[k] = u_of(z[k]);
  }
  return out;
}

}  // namespace

double general_height(double u, const InflateParams& p) {
  if (p.ic > 0) return std::max(p.ic * std::sqrt(std::max(u, 0.0)), 1e-3 * p.sls_px);
  // IC = 0: a slab of the given thickness, its rim rounded with radius thickness/2; the
  // distance to the outline is ≈ u/(2·R) near it — use the exact-for-a-strip √u/√2 bound.
  const double r_slab = 0.5 * p.thickness_px;
  const double d = std::sqrt(std::max(u, 0.0) / 2.0);
  const double inset = std::max(0.0, r_slab - d);
  return std::max(std::sqrt(std::max(0.0, r_slab * r_slab - inset * inset)), 1e-3 * p.sls_px);
}

bool reheight(IndexedMesh& mesh, const std::vector<double>& vertex_u, const InflateParams& from,
              const InflateParams& to) {
  if (vertex_u.size() != mesh.vertices.size() || (from.ic > 0) != (to.ic > 0) || from.sls_px != to.sls_px ||
      from.raised != to.raised || from.solver_tolerance != to.solver_tolerance ||
      from.adaptive_error_px != to.adaptive_error_px)
    return false;
  // An adaptive mesh's blocks were chosen for the heights they had: a taller surface
  // could miss its nodes by more than the error allowed.
  if (from.adaptive_error_px > 0 && (to.ic > from.ic || to.thickness_px > from.thickness_px)) return false;
  check_heights(to);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!mesh.on_rim[v]) mesh.vertices[v][2] = mesh.side[v] * general_height(vertex_u[v], to);
  return true;
}

IndexedMesh inflate_general(const std::vector<Polygon>& loops, const InflateParams& p, GeneralReport* report) {
  if (loops.empty()) throw ModelError("no silhouette to inflate");
  PartShape all;
  all.region.loops = loops;
  all.region.even_odd = true;  // an outline inside another is a hole, one inside that an island
  return inflate_parts({all}, {}, p, report);
}

IndexedMesh inflate_parts(const std::vector<PartShape>& parts, const std::vector<GrooveLine>& grooves,
                          const InflateParams& p, GeneralReport* report, std::stop_token stop) {
  return inflate_parts(parts, grooves, p, report, std::move(stop), nullptr);
}

IndexedMesh inflate_parts(const std::vector<PartShape>& parts, const std::vector<GrooveLine>& grooves,
                          const InflateParams& p, GeneralReport* report, std::stop_token stop, Halves* given,
                          const SurfaceDetailSource* detail_source) {
  if (!std::isfinite(p.sls_px) || p.sls_px <= 0) throw ModelError("SLS must be a positive number of pixels");
  check_heights(p);
  if (!std::isfinite(p.raised) || p.raised < 0) throw ModelError("the raised parts' relief must be a number >= 0");
  if (!(p.solver_tolerance > 0 && p.solver_tolerance < 1)) throw ModelError("the solver tolerance must lie in (0, 1)");
  if (!std::isfinite(p.adaptive_error_px) || p.adaptive_error_px < 0)
    throw ModelError("the adaptive mesh's error must be a number of pixels >= 0");
  if (parts.empty()) throw ModelError("no silhouette to inflate");
  const Domain domain = part_domain(parts);
  // The grid over the drawing's bounding box, refused up front when it would not fit
  // (sketch/budget.hpp) — before its arrays are allocated.
  if (const Box b = domain.bounds(); !b.empty())
    check_grid_budget(b.width(), b.height(), p.sls_px, p.sls_px, p.memory_budget);
  auto t0 = StageClock::now();
  const Grid g(domain, p.sls_px);
  const double grid_ms = ms_since(t0);
  t0 = StageClock::now();
  std::optional<Halves> own;  // the solve's and the mesher's second thread, unless given
  Halves& team = given ? *given : own.emplace(g.inside.size() >= kSplitEntries);
  const NodeHeights u = node_heights(parts, grooves, domain, g, p, team, stop);
  const double solve_ms = ms_since(t0);
  if (stop.stop_requested()) throw ModelCancelled();
  t0 = StageClock::now();
  std::vector<double> vertex_u;
  std::optional<general::BlockLevels> blocks;
  double blocks_ms = 0;
  if (p.adaptive_error_px > 0) {
    // Each node's z as it will be meshed, the shading's offset included, for the blocks
    // to follow; NaN outside.
    general::AdaptiveTarget target;
    target.tolerance = p.adaptive_error_px;
    target.front.resize(g.inside.size()), target.back.resize(g.inside.size());
    const SurfaceDetail made = detail_source && *detail_source ? (*detail_source)() : SurfaceDetail{};
    const SurfaceDetail* detail = &made;
    const bool shaded = static_cast<bool>(made);
    const std::vector<double>& ub = u.back();
    const bool same_u = u.ub.empty();  // the back's z is the front's, negated
    auto node_z = [&](int half) {
      const auto [j0, j1] = half_of(g.ny, half);
      for (int j = j0; j < j1; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const std::size_t k = g.id(i, j);
          if (!g.inside[k]) {
            target.front[k] = target.back[k] = std::numeric_limits<float>::quiet_NaN();
            continue;
          }
          const double zf = general_height(u.uf[k], p), zb = same_u ? -zf : -general_height(ub[k], p);
          target.front[k] = static_cast<float>(zf + (shaded ? (*detail)(g.x(i), g.y(j), zf, +1) : 0.0));
          target.back[k] = static_cast<float>(zb + (shaded ? (*detail)(g.x(i), g.y(j), zb, -1) : 0.0));
        }
    };
    both(team, g.inside.size(), node_z);
    blocks = general::adaptive_blocks(g, target, team);
    blocks_ms = ms_since(t0);  // with the detail's own making (build_model times it too)
    t0 = StageClock::now();
  }
  IndexedMesh mesh = mesh_cut_cells(g, domain, u.uf, u.back(), p, team, report ? &vertex_u : nullptr, blocks ? &*blocks : nullptr);
  if (report) {
    report->solver_iterations = u.iterations, report->relative_residual = u.residual;
    report->grid_ms = grid_ms, report->solve_ms = solve_ms, report->blocks_ms = blocks_ms, report->mesh_ms = ms_since(t0);
    report->vertex_u = std::move(vertex_u);
  }
  return mesh;
}

}  // namespace sketch
