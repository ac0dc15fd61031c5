// A plain indexed triangle mesh and the checks every produced mesh must pass.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include "sketch/huge_pages.hpp"

namespace sketch {

using Vec3 = OpenMesh::Vec3d;
using Triangle = std::array<std::uint32_t, 3>;

// Mesh buffers are written once and can be large: huge pages (sketch/huge_pages.hpp).
template <class T>
using MeshVector = std::vector<T, HugePageAllocator<T>>;

struct IndexedMesh {
  MeshVector<Vec3> vertices;
  MeshVector<Triangle> triangles;
  // Which vertices lie on the silhouette rim (z = 0 seam shared by both halves).
  std::vector<std::uint8_t> on_rim;
  // +1 front half (z >= 0), -1 back half, 0 rim; one entry per vertex.
  std::vector<std::int8_t> side;

  std::uint32_t add_vertex(const Vec3& p, std::int8_t side_of_vertex, bool rim);
  void append(const IndexedMesh& other);
  void reserve(std::size_t n_vertices, std::size_t n_triangles);
};

struct MeshReport {
  std::size_t vertices = 0, triangles = 0;
  std::size_t boundary_edges = 0;      // edges with one face
  std::size_t nonmanifold_edges = 0;   // edges with more than two faces
  std::size_t misoriented_edges = 0;   // edges whose two faces run them the same way
  std::size_t degenerate_triangles = 0;  // zero area (or repeated vertex)
  std::size_t components = 0;
  long euler = 0;                      // V - E + F
  double volume = 0;                   // signed; positive when normals point outward
  double area = 0;
  double min_angle_deg = 0;
  bool closed_manifold() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 &&
           degenerate_triangles == 0;
  }
};

MeshReport analyze(const IndexedMesh& mesh);

}  // namespace sketch
