#include "sketch/trimesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace sketch {

namespace {

// Captures OpenMesh's omerr (and drops omlog's "write file" chatter) for the duration of
// one call, so its messages end up in our one-line errors instead of on the terminal.
// OpenMesh's streams write to std::cerr / std::clog; connecting and disconnecting targets
// of its multiplexer leaks the target objects (mostream.hh never deletes them), so the
// capture swaps the stream buffers of those two standard streams instead. Not thread-safe,
// like OpenMesh's IO itself.
class OpenMeshMessages {
 public:
  OpenMeshMessages()
      : old_cerr_(std::cerr.rdbuf(errors_.rdbuf())), old_clog_(std::clog.rdbuf(chatter_.rdbuf())) {}
  ~OpenMeshMessages() {
    omerr().flush();
    omlog().flush();
    std::cerr.rdbuf(old_cerr_);
    std::clog.rdbuf(old_clog_);
  }
  OpenMeshMessages(const OpenMeshMessages&) = delete;
  OpenMeshMessages& operator=(const OpenMeshMessages&) = delete;

  std::string text() {
    omerr().flush();
    std::string s = errors_.str();
    std::replace(s.begin(), s.end(), '\n', ' ');
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
  }

 private:
  std::ostringstream errors_, chatter_;
  std::streambuf* old_cerr_;
  std::streambuf* old_clog_;
};

}  // namespace

TriMesh to_trimesh(const IndexedMesh& in) {
  OpenMeshMessages messages;
  TriMesh mesh;
  mesh.request_vertex_normals();
  mesh.request_face_normals();
  mesh.reserve(in.vertices.size(), 3 * in.triangles.size() / 2, in.triangles.size());
  std::vector<TriMesh::VertexHandle> handles;
  handles.reserve(in.vertices.size());
  for (const Vec3& p : in.vertices) handles.push_back(mesh.add_vertex(TriMesh::Point(p)));
  for (std::size_t f = 0; f < in.triangles.size(); ++f) {
    const auto& t = in.triangles[f];
    auto fh = mesh.add_face(handles[t[0]], handles[t[1]], handles[t[2]]);
    if (!fh.is_valid())
      throw MeshIOError(fmt::format(
          "sketchd bug: OpenMesh refused triangle {} ({} {} {}) as non-manifold{}{}", f, t[0],
          t[1], t[2], messages.text().empty() ? "" : ": ", messages.text()));
  }
  mesh.update_normals();
  return mesh;
}

IndexedMesh to_indexed(const TriMesh& mesh) {
  IndexedMesh out;
  out.vertices.reserve(mesh.n_vertices());
  for (auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    out.add_vertex(Vec3(p[0], p[1], p[2]), p[2] > 0 ? 1 : (p[2] < 0 ? -1 : 0), mesh.is_boundary(vh));
  }
  out.triangles.reserve(mesh.n_faces());
  for (auto fh : mesh.faces()) {
    Triangle t{};
    int k = 0;
    for (auto vh : mesh.fv_range(fh)) {
      if (k < 3) t[k] = static_cast<std::uint32_t>(vh.idx());
      ++k;
    }
    if (k == 3) out.triangles.push_back(t);
  }
  return out;
}

TriMesh read_mesh(const std::string& path) {
  TriMesh mesh;
  OpenMesh::IO::Options opts;
  OpenMeshMessages messages;
  if (!OpenMesh::IO::read_mesh(mesh, path, opts)) {
    std::string why = messages.text();
    throw MeshIOError(fmt::format("{}: cannot read mesh{}{}", path, why.empty() ? "" : ": ", why));
  }
  return mesh;
}

}  // namespace sketch
