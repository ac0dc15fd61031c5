// The general inflation's grid (inflate_general.cpp): nodes of spacing SLS over a domain
// of loops, which are inside by the even-odd rule, the outline's crossing on each edge
// between an inside and an outside node, and the nodes snapped onto the outline. The
// Poisson solve (poisson.hpp) runs on it; the cut-cell mesher (inflate_general.cpp)
// meshes it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "sketch/huge_pages.hpp"
#include "sketch/polygon.hpp"

namespace sketch::general {

// The grid's and the solver's arrays are megabytes each and written once per build: huge
// pages (one fault per 2 MiB instead of 512, sketch/huge_pages.hpp), kept for the next
// build in the viewer.
template <class T>
using SolverVector = std::vector<T, HugePageAllocator<T>>;

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr double kSnap = 0.2;  // nodes closer to the outline than this many spacings snap onto it

// Nodes (x0 + i·h, y0 + j·h); inside by the even-odd rule over all loops (holes, islands);
// on each grid edge whose two nodes differ, the outline crossing nearest the inside node.
struct Grid {
  double x0 = 0, y0 = 0, h = 1;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> inside;  // nx*ny
  SolverVector<double> cross_h;      // edge (i,j)-(i+1,j): x of the crossing, NaN if none
  SolverVector<double> cross_v;      // edge (i,j)-(i,j+1): y of the crossing
  // The edges (i,j)-(i+1,j) and (i,j)-(i,j+1) with a crossing, by their first node, in order.
  std::vector<std::size_t> h_edges, v_edges;
  bool find_slits = false;
  std::vector<std::pair<std::size_t, std::size_t>> slits;  // inside neighbours with the outline between
  // Nodes within kSnap·h of the outline, snapped onto it: outside, with one rim vertex at
  // the nearest crossing on their edges (a point of the outline) standing for every
  // crossing on their edges. By node, in order.
  std::vector<std::uint8_t> is_snapped;
  std::vector<std::pair<std::size_t, Vec2>> snaps;

  std::size_t id(int i, int j) const { return std::size_t(j) * nx + i; }
  double x(int i) const { return x0 + i * h; }
  double y(int j) const { return y0 + j * h; }
  bool in(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny && inside[id(i, j)]; }
  bool snapped(std::size_t k) const { return is_snapped[k]; }
  Vec2 snap(std::size_t k) const {
    return std::lower_bound(snaps.begin(), snaps.end(), k, [](const auto& s, std::size_t key) { return s.first < key; })
        ->second;
  }

  Grid(const Domain& loops, double spacing);
  // A grid with a given origin and size (the coarser levels of the multigrid: every other
  // node of the finer one).
  // A grid with a given origin and size: the coarser levels of the multigrid (every other
  // node of the finer one) and a part's own grid (its bounding box on the drawing's grid).
  // Only solved on, never meshed: its snapping need not keep the topology.
  // `coarse`: a multigrid level, whose thin slits are cut (cut_slits).
  Grid(const Domain& loops, double spacing, double ox, double oy, int cols, int rows, bool coarse = false);

  // A slit of the outline thinner than the spacing (between a hand's fingers, on a coarse
  // level) passes between two inside nodes with no node in it: the grid would join what
  // it separates, and the coarse correction would carry one side's error to the other.
  // Both nodes leave the domain instead, each edge from them to an inside node ending at
  // them (θ = 1).
  void cut_slits();

  // The four edges at node s, now outside: a crossing at s where the other end is inside,
  // else none.
  void end_edges_at(std::size_t s);

  void scan(const Domain& loops, bool keep_topology = true);

  void scan_raw(const Domain& loops);

  // Pieces of the inside nodes (4-connected, and diagonally through a saddle cell whose
  // centre is inside, as the mesher joins them) and of the outside ones (the other way).
  // By runs: each row's nodes of equal value are one run; runs join where they touch a run
  // of the row above, and across each saddle cell the way its centre says (one point test
  // per saddle).
  std::pair<std::size_t, std::size_t> topology(const Domain& loops) const;

  // Where the outline passes within kSnap·h of a node, a cut cell would have two points
  // that close — the slivers of a plain cut-cell mesh (angles down to 0°) and a badly
  // conditioned 1/θ in the operator. Such a node moves onto the outline instead: it leaves
  // the domain, and its edges to inside nodes end at it (θ = 1) through one shared rim
  // vertex placed at its nearest crossing, which lies on the outline. Only where the rim
  // stays one arc through it: a node between two parts of the domain (a slit thinner than
  // the grid passing through it, a pinhole) keeps its crossings, or the parts would touch.
  // Returns whether the strict snapping would have decided some node otherwise (a node
  // taken out that is the only link to a diagonal neighbour).
  bool snap_to_outline(const Domain& loops, bool strict);

  // Distance fraction θ ∈ (0,1] from inside node (i,j) to the outline toward a neighbour.
  double theta_h(int i, int j, int di) const {
    const double c = cross_h[id(di > 0 ? i : i - 1, j)];
    return std::clamp(std::abs(c - x(i)) / h, 1e-3, 1.0);
  }
  double theta_v(int i, int j, int dj) const {
    const double c = cross_v[id(i, dj > 0 ? j : j - 1)];
    return std::clamp(std::abs(c - y(j)) / h, 1e-3, 1.0);
  }
};

}  // namespace sketch::general
