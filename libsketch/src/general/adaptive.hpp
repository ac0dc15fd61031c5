// Adaptive meshing for the general inflation (mesher.hpp): which whole cells of the grid
// are merged into larger square blocks. A block is 2^k × 2^k cells, aligned to multiples
// of its size, every node in it inside; it is meshed with its corners, the centre node
// and the corners of the neighbouring blocks that lie on its sides (so the mesh has no
// T-junctions), and kept only where that surface lies within a tolerance of every grid
// node it covers, front and back, the shading's displacement included. Neighbouring
// blocks differ by one level at most (a 2:1 balanced quadtree), so a block has at most
// one extra point a side and its fan has no triangle thinner than a half-square's.
#pragma once

#include <cstdint>
#include <vector>

#include "grid.hpp"
#include "../halves.hpp"
#include "sketch/inflate.hpp"

namespace sketch::general {

// The largest block: 2^kMaxLevel cells a side.
constexpr int kMaxLevel = 6;

// What the blocks must follow: each node's front and back z, the shading's offsets
// included (NaN outside), and the largest |z| a block may miss a covered node by (px).
struct AdaptiveTarget {
  double tolerance = 0;
  std::vector<float> front, back;
};

// Per cell (i, j) at (j·(nx−1) + i): the level of the block it is in (0: meshed as a cell
// of its own by the cut-cell mesher).
struct BlockLevels {
  int cols = 0, rows = 0;  // cells: nx − 1, ny − 1
  std::vector<std::uint8_t> level;
  // Nodes that are a corner of some block or cell (the points a block's sides carry), or
  // the centre of a block meshed as a fan: the nodes the mesh uses.
  std::vector<std::uint8_t> corner, centre;  // per node
  std::uint8_t at(int i, int j) const { return level[std::size_t(j) * cols + i]; }
};

// The blocks, the top ones (2^kMaxLevel cells) by halves of their rows on `team`.
BlockLevels adaptive_blocks(const Grid& g, const AdaptiveTarget& target, Halves& team);

// The points on the sides of block (i0, j0) of `size` cells that a mesh uses (corners and
// the neighbours' corners), counter-clockwise from (i0, j0), as node ids.
void block_boundary(const Grid& g, const BlockLevels& b, int i0, int j0, int size, std::vector<std::size_t>& out);

}  // namespace sketch::general
