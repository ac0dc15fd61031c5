// The plain formats straight from the indexed mesh: one buffer, one write, a rename.
#include "sketch/export.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

#include "sketch/shading/heightfield.hpp"
#include "sketch/trimesh.hpp"

namespace sketch {

std::optional<MeshFormat> mesh_format_of(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return std::nullopt;
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".stl") return MeshFormat::stl;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".glb") return MeshFormat::glb;
  if (ext == ".gltf") return MeshFormat::gltf;
  return std::nullopt;
}

const char* extension_of(MeshFormat f) {
  switch (f) {
    case MeshFormat::obj: return ".obj";
    case MeshFormat::ply: return ".ply";
    case MeshFormat::stl: return ".stl";
    case MeshFormat::off: return ".off";
    case MeshFormat::glb: return ".glb";
    case MeshFormat::gltf: return ".gltf";
  }
  return "";
}

std::string mesh_format_list() { return "obj, ply, stl, off, glb, gltf"; }

// The area-weighted vertex normals (shading/heightfield.hpp) as the formats store them.
std::vector<std::array<float, 3>> float_normals(const IndexedMesh& m) {
  const std::vector<Vec3> n = vertex_normals(m);
  std::vector<std::array<float, 3>> out(n.size());
  for (std::size_t i = 0; i < n.size(); ++i)
    out[i] = n[i].sqrnorm() > 0 ? std::array<float, 3>{float(n[i][0]), float(n[i][1]), float(n[i][2])}
                                : std::array<float, 3>{0, 0, 1};
  return out;
}

namespace {

// Appends the shortest text that reads back as exactly `v` (std::to_chars).
template <class T>
inline void put(std::string& s, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

template <class T>
inline void put_raw(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);  // little-endian hosts (x86-64, arm64)
}

std::string encode_obj(const IndexedMesh& m) {
  const auto n = float_normals(m);
  std::string s;
  s.reserve(m.vertices.size() * 80 + m.triangles.size() * 40 + 64);
  s += "# Sketchform\n";
  for (const Vec3& v : m.vertices) {
    s += "v ";
    put(s, v[0]), s += ' ', put(s, v[1]), s += ' ', put(s, v[2]), s += '\n';
  }
  for (const auto& v : n) {
    s += "vn ";
    put(s, v[0]), s += ' ', put(s, v[1]), s += ' ', put(s, v[2]), s += '\n';
  }
  for (const Triangle& t : m.triangles) {
    s += 'f';
    for (std::uint32_t i : t) s += ' ', put(s, i + 1), s += "//", put(s, i + 1);
    s += '\n';
  }
  return s;
}

std::string encode_off(const IndexedMesh& m) {
  std::string s;
  s.reserve(m.vertices.size() * 60 + m.triangles.size() * 30 + 64);
  s += "OFF\n";
  put(s, m.vertices.size()), s += ' ', put(s, m.triangles.size()), s += " 0\n";
  for (const Vec3& v : m.vertices) put(s, v[0]), s += ' ', put(s, v[1]), s += ' ', put(s, v[2]), s += '\n';
  for (const Triangle& t : m.triangles) {
    s += '3';
    for (std::uint32_t i : t) s += ' ', put(s, i);
    s += '\n';
  }
  return s;
}

std::string encode_ply(const IndexedMesh& m) {
  const auto n = float_normals(m);
  std::string s = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment Sketchform\nelement vertex {}\nproperty float x\nproperty "
      "float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face {}\nproperty "
      "list uchar int vertex_indices\nend_header\n",
      m.vertices.size(), m.triangles.size());
  const std::size_t head = s.size();
  s.resize(head + m.vertices.size() * 24 + m.triangles.size() * 13);
  char* p = s.data() + head;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const float v[6] = {float(m.vertices[i][0]), float(m.vertices[i][1]), float(m.vertices[i][2]), n[i][0], n[i][1], n[i][2]};
    std::memcpy(p, v, sizeof v), p += sizeof v;
  }
  for (const Triangle& t : m.triangles) {
    *p++ = 3;
    const std::int32_t idx[3] = {std::int32_t(t[0]), std::int32_t(t[1]), std::int32_t(t[2])};
    std::memcpy(p, idx, sizeof idx), p += sizeof idx;
  }
  return s;
}

std::string encode_stl(const IndexedMesh& m) {
  std::string s(80, ' ');
  std::memcpy(s.data(), "Sketchform binary STL", 21);
  put_raw(s, static_cast<std::uint32_t>(m.triangles.size()));
  const std::size_t head = s.size();
  s.resize(head + m.triangles.size() * 50);
  char* p = s.data() + head;
  for (const Triangle& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    Vec3 nn = OpenMesh::cross(b - a, c - a);
    const double l = nn.norm();
    if (l > 0) nn /= l;
    const float rec[12] = {float(nn[0]), float(nn[1]), float(nn[2]), float(a[0]), float(a[1]), float(a[2]),
                           float(b[0]),  float(b[1]),  float(b[2]),  float(c[0]), float(c[1]), float(c[2])};
    std::memcpy(p, rec, sizeof rec), p += sizeof rec;
    *p++ = 0, *p++ = 0;  // attribute byte count
  }
  return s;
}

// Writes the whole buffer to path.tmp.PID and renames it over path.
void write_file(const std::string& path, const std::string& bytes) {
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw MeshIOError(fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw MeshIOError(fmt::format("{}: write failed: {}", path, std::strerror(e ? e : EIO)));
    }
    p += w, left -= static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw MeshIOError(fmt::format("{}: cannot write: {}", path, std::strerror(e)));
  }
}

}  // namespace

std::string encode_gltf(const IndexedMesh& mesh, bool binary, const ExportOptions& options);  // gltf.cpp

std::string encode_mesh(const IndexedMesh& mesh, MeshFormat format, const ExportOptions& options) {
  switch (format) {
    case MeshFormat::obj: return encode_obj(mesh);
    case MeshFormat::ply: return encode_ply(mesh);
    case MeshFormat::stl: return encode_stl(mesh);
    case MeshFormat::off: return encode_off(mesh);
    case MeshFormat::glb: return encode_gltf(mesh, true, options);
    case MeshFormat::gltf: return encode_gltf(mesh, false, options);
  }
  return {};
}

void export_mesh(const IndexedMesh& mesh, const std::string& path, const ExportOptions& options) {
  const auto format = mesh_format_of(path);
  if (!format)
    throw MeshIOError(fmt::format("{}: unknown mesh format (the extension must be one of {})", path, mesh_format_list()));
  write_file(path, encode_mesh(mesh, *format, options));
}

}  // namespace sketch
