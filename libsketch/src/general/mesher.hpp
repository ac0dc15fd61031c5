// The general inflation's mesh (inflate_general.cpp): the cut cells of a grid whose nodes
// have their front and back u, closed along the outline's crossings (one rim vertex each,
// shared by the front and the back), by halves of the rows on two threads.
#pragma once

#include <vector>

#include "adaptive.hpp"
#include "grid.hpp"
#include "sketch/indexed_mesh.hpp"
#include "sketch/inflate.hpp"

namespace sketch {
class Halves;
}

namespace sketch::general {

// The closed mesh over the inside nodes of `g` and the cut cells along the outline of
// `domain`: a node's front vertex at general_height(uf), its back one at −general_height(ub),
// the rim vertices at z = 0. `vertex_u`, when given, gets each vertex's u (0 on the rim).
// With `blocks` (adaptive.hpp), the cells of each block are meshed as one, and only the
// nodes that blocks and cells use have vertices.
IndexedMesh mesh_cut_cells(const Grid& g, const Domain& domain, const std::vector<double>& uf,
                           const std::vector<double>& ub, const InflateParams& p, Halves& team,
                           std::vector<double>* vertex_u, const BlockLevels* blocks = nullptr);

}  // namespace sketch::general
