// Shared mesh assertions for the modeling tests.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>

#include "sketch/indexed_mesh.hpp"
#include "sketch/trimesh.hpp"

namespace sketch::test {

// A closed, consistently oriented, outward-facing 2-manifold of `parts` components whose
// genera sum to `genus_total` (Euler characteristic 2·parts − 2·genus), with no degenerate
// triangle, that OpenMesh takes whole: it refuses non-manifold vertices, which the edge
// counts cannot see, and must find no boundary vertex. Returns the report for further checks.
inline MeshReport expect_closed_manifold(const IndexedMesh& mesh, std::size_t parts = 1, long genus_total = 0) {
  const MeshReport r = analyze(mesh);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.misoriented_edges, 0u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_EQ(r.components, parts);
  EXPECT_EQ(r.euler, 2 * static_cast<long>(parts) - 2 * genus_total);
  EXPECT_GT(r.volume, 0.0);  // outward normals
  TriMesh tm = to_trimesh(mesh);
  EXPECT_EQ(tm.n_faces(), mesh.triangles.size());
  for (auto vh : tm.vertices()) EXPECT_FALSE(tm.is_boundary(vh));
  return r;
}

// The same without a topology to expect: closed, oriented, outward, no degenerate
// triangle, taken whole by OpenMesh. Returns the report (components, Euler characteristic).
inline MeshReport expect_closed_manifold_any(const IndexedMesh& mesh) {
  const MeshReport r = analyze(mesh);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.misoriented_edges, 0u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_GT(r.volume, 0.0);
  TriMesh tm = to_trimesh(mesh);
  EXPECT_EQ(tm.n_faces(), mesh.triangles.size());
  for (auto vh : tm.vertices()) EXPECT_FALSE(tm.is_boundary(vh));
  return r;
}

}  // namespace sketch::test
