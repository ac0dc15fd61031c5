// The OpenMesh structure for analysis, and reading mesh files through OpenMesh IO.
#pragma once

#include <OpenMesh/Core/IO/MeshIO.hh>  // must precede the mesh kernel headers
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <stdexcept>
#include <string>

#include "sketch/indexed_mesh.hpp"
#include "sketch/model_errors.hpp"

namespace sketch {

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;

// Builds the OpenMesh structure with vertex and face normals. OpenMesh refuses
// non-manifold faces quietly; any refusal throws (it would be a sketchd bug).
TriMesh to_trimesh(const IndexedMesh& mesh);
IndexedMesh to_indexed(const TriMesh& mesh);

// Reads .obj, .ply, .stl, .off through OpenMesh IO (writing is sketch/export.hpp's, straight
// from the indexed mesh). Throws MeshIOError with OpenMesh's own messages (omerr).
TriMesh read_mesh(const std::string& path);

}  // namespace sketch
