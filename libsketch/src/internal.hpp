// What the library's parts share beyond the installed API (sketch/*.hpp): the calls that
// run on a caller's kept second thread (halves.hpp) — the live model keeps one, so a pen
// lift starts no thread — and the pieces of apply_height_field that the live model applies
// to the vertices a new brush stamp reaches.
#pragma once

#include <cstdint>
#include <functional>
#include <stop_token>
#include <vector>

#include "sketch/image.hpp"
#include "sketch/indexed_mesh.hpp"
#include "sketch/inflate.hpp"
#include "sketch/model.hpp"
#include "sketch/shading/heightfield.hpp"

namespace sketch {

class Halves;  // halves.hpp

// build_model and inflate_parts with the inflation's two threads on `team` (or, when
// null, a helper of their own for a large grid).
Model build_model(const Session& session, const ModelParams& params,
                  const std::function<void(const Silhouette&)>& on_silhouette, std::stop_token stop, Halves* team);
IndexedMesh inflate_parts(const std::vector<PartShape>& parts, const std::vector<GrooveLine>& grooves,
                          const InflateParams& params, GeneralReport* report, std::stop_token stop, Halves* team,
                          const SurfaceDetailSource* detail = nullptr);

// vertex_normals into `into`'s buffer, on `team`'s two threads (or a helper of its own for
// a large mesh).
void vertex_normals(const IndexedMesh& mesh, std::vector<Vec3>& into, Halves* team = nullptr);

// The pieces of apply_height_field, for the live model (live.cpp), which applies
// them to the vertices a new stamp reaches: one vertex's offset (before limiting;
// `normals` only for Displace::normal), and the limiting of the offsets of `moved` so
// that none of the `candidates` triangles turns over (halving culprits' offsets, six
// rounds, then zero). `original` are the undisplaced positions. Returns the offsets limited.
Vec3 height_offset(const IndexedMesh& mesh, std::size_t vertex, const Image& h, const Image& rim_distance,
                   CanvasSize canvas, const ApplyParams& params, const std::vector<Vec3>* normals);
Vec3 height_offset(const IndexedMesh& mesh, std::size_t vertex, const ImageView& h, const ImageView& rim_distance,
                   CanvasSize canvas, const ApplyParams& params, const std::vector<Vec3>* normals);
// The z of that offset for a vertex at (x, y, z) on `side` (the adaptive mesh's target,
// before there is a mesh; along the normal, ±Δ).
double height_offset_z(double x, double y, double z, int side, const ImageView& h, const ImageView& rim_distance,
                       CanvasSize canvas, const ApplyParams& params);
std::size_t limit_turning(MeshVector<Vec3>& vertices, const MeshVector<Vec3>& original, std::vector<Vec3>& offset,
                          const MeshVector<Triangle>& triangles, const std::vector<std::uint32_t>& candidates,
                          const std::vector<std::uint32_t>& moved);
// limit_turning's working memory, kept by a long-running caller between calls: a fresh
// buffer of a few MB is first-touch page faults, which cost more than the check on
// virtual machines (docs/performance.md).
struct TurningBuffers {
  std::vector<Vec3> before;
  std::vector<std::uint32_t> culprits, slot, start, around, seen, changed, stamp_of;
};
std::size_t limit_turning(MeshVector<Vec3>& vertices, const MeshVector<Vec3>& original, std::vector<Vec3>& offset,
                          const MeshVector<Triangle>& triangles, const std::vector<std::uint32_t>& candidates,
                          const std::vector<std::uint32_t>& moved, TurningBuffers& buffers);

}  // namespace sketch
