// The OpenMesh structure the model lives in, and export/import through OpenMesh IO.
#pragma once

#include <OpenMesh/Core/IO/MeshIO.hh>  // must precede the mesh kernel headers
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <stdexcept>
#include <string>

#include "sketch/indexed_mesh.hpp"

namespace sketch {

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;

class MeshIOError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Builds the OpenMesh structure with vertex and face normals. OpenMesh refuses
// non-manifold faces quietly; any refusal throws (it would be a sketchd bug).
TriMesh to_trimesh(const IndexedMesh& mesh);
IndexedMesh to_indexed(const TriMesh& mesh);

// Writes by extension: .obj, .ply (binary), .stl (binary), .off. Throws MeshIOError with
// OpenMesh's own messages (omerr) when the write fails.
void write_mesh(const TriMesh& mesh, const std::string& path);
TriMesh read_mesh(const std::string& path);

bool is_supported_mesh_extension(const std::string& path);

}  // namespace sketch
