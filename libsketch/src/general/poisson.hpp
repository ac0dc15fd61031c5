// −Δu = 4 on a grid's inside nodes with u = 0 on the outline (the general inflation's
// height, inflate_general.cpp): the cut-cell operator, a geometric multigrid and the
// conjugate gradients it preconditions, each large step on two threads (halves.hpp).
#pragma once

#include <cstddef>
#include <stop_token>
#include <vector>

#include "grid.hpp"
#include "../halves.hpp"

namespace sketch::general {

// Rows [j0, j1) of a level's work, or entries [k0, k1) of a vector, for one half
// (half_of). Levels smaller than this are not worth a hand-over: both halves run here,
// in order.
constexpr std::size_t kSplitEntries = 1 << 15;

// job(half) for both halves: on the two threads when the level is large enough.
template <class F>
void both(Halves& team, std::size_t entries, F&& job) {
  run_halves(team, entries >= kSplitEntries, job);
}

// −Δu = 4 by multigrid-preconditioned conjugate gradients (flexible: the single-precision
// preconditioner is symmetric only to its rounding), from the full-multigrid guess, to the
// given relative residual. At the default 1e−5 the vertices lie within 5·10⁻⁵ px of the
// exact discrete solution's (the gallery at SLS 1 and 2; 1e−8 before, at twice the cost).
std::vector<double> solve_poisson(const Domain& loops, const Grid& g, double tolerance, Halves& team,
                                  std::size_t& iterations, double& relative_residual, const std::stop_token& cancel);

}  // namespace sketch::general
