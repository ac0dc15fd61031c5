// Writing models people can use: OBJ, PLY (binary), STL (binary) and OFF straight from
// the indexed mesh at the speed of the disk, glTF 2.0 / GLB (tinygltf) for phones, the
// web, AR viewers and Blender, 3MF (lib3mf, millimetres) for slicers, and simplification
// for sharing (meshoptimizer). Every
// file is written to a temporary name beside it and renamed: never half a file.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sketch/image.hpp"
#include "sketch/indexed_mesh.hpp"
#include "sketch/model_errors.hpp"

namespace sketch {

enum class MeshFormat { obj, ply, stl, off, glb, gltf, threemf };

// By the file's extension (case-insensitive); nullopt for any other.
std::optional<MeshFormat> mesh_format_of(const std::string& path);
const char* extension_of(MeshFormat format);  // ".obj", ...
// "obj, ply, stl, off, glb, gltf, 3mf" for messages.
std::string mesh_format_list();

struct ExportOptions {
  // glTF/GLB: the ink canvas as the base colour texture (UVs: canvas position of each
  // vertex), when not empty; the canvas size maps the mesh frame to it.
  const Image* canvas_texture = nullptr;
  int canvas_width = 1024, canvas_height = 768;
  // Mesh units per canvas pixel: 1, or the mm a pixel is when the mesh was scaled to its
  // drawn size (sketch mesh --units mm), so that the texture still lands on the ink.
  double units_per_pixel = 1;
  // glTF/GLB: the full mesh this one was simplified from. Its normals go into normal maps
  // over the canvas (glTF normalTexture with TANGENTs; front and back each their own), so
  // the simplified model shows the relief the full one has. Ignored when it is the mesh
  // written itself; fit_to_bytes sets it.
  const IndexedMesh* detail = nullptr;
  bool normal_maps = true;     // fit_to_bytes: carry the relief in normal maps (glTF)
  int normal_map_divisor = 1;  // the maps at the canvas's resolution divided by this
  // glTF/GLB: KHR_mesh_quantization — positions as normalized 16-bit integers (node
  // scale and offset restore them), normals as normalized bytes: about half the size.
  bool quantize = false;
  // glTF/GLB: metres per mesh unit (pixel). 0.25 mm: a 1024-pixel-wide drawing is a
  // 25 cm object in an AR viewer.
  double metres_per_unit = 0.00025;
  // Written into glTF's asset.extras / the model's extras: parameters, source, ...
  std::map<std::string, std::string> extras;
};

// Writes `mesh` by the path's extension. Throws MeshIOError (model_errors.hpp) with the path
// and the reason (unknown extension, cannot create, disk full).
void export_mesh(const IndexedMesh& mesh, const std::string& path, const ExportOptions& options = {});

// Reads what export_mesh writes (GLB and glTF through tinygltf, the others through
// OpenMesh), as an indexed mesh without rim or side information.
IndexedMesh import_mesh(const std::string& path);

// A mesh of about `max_triangles` triangles (meshoptimizer's edge collapse): the band of
// triangles at the silhouette's rim is kept, and the front and the back halves inside it
// are simplified each with its border locked — the rim stays exactly where it was and the
// result stays closed. The band's triangles are a floor (a few thousand for a gallery
// model). Returns the mesh unchanged when it is already small enough.
IndexedMesh simplify(const IndexedMesh& mesh, std::size_t max_triangles);

// The largest mesh (by simplification) whose file in `format` is at most `max_bytes`; in
// glTF/GLB the full mesh's relief goes along as normal maps (ExportOptions::detail), at
// the canvas's resolution or, when the maps alone would not fit, a half or a quarter of
// it. Throws MeshIOError only when no closed mesh fits: the message names the smallest
// file there is.
// `options` is what the file is written with, and comes back as the result must be written
// with (detail and normal_map_divisor set): it points at `mesh`, which must outlive it.
IndexedMesh fit_to_bytes(const IndexedMesh& mesh, MeshFormat format, std::size_t max_bytes, ExportOptions& options);
IndexedMesh fit_to_bytes(const IndexedMesh& mesh, MeshFormat format, std::size_t max_bytes);

// The file's bytes, as export_mesh would write them (for sizes and benchmarks).
std::string encode_mesh(const IndexedMesh& mesh, MeshFormat format, const ExportOptions& options = {});

}  // namespace sketch
