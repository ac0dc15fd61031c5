// The plain formats straight from the indexed mesh, streamed to the file through a small
// buffer, then a rename; glTF/GLB (gltf.cpp) encoded whole, then written the same way.
#include "sketch/export.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <string_view>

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
  if (ext == ".3mf") return MeshFormat::threemf;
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
    case MeshFormat::threemf: return ".3mf";
  }
  return "";
}

std::string mesh_format_list() { return "obj, ply, stl, off, glb, gltf, 3mf"; }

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

// Where the encoders put their bytes: a string (encode_mesh: sizes, benchmarks), or a file
// through a buffer of 1 MiB written out each time it fills (export_mesh). A model's file
// is tens of megabytes: encoded whole into a fresh buffer first, every page of that buffer
// is a first-touch page fault (~10 µs each on a virtual machine) before the bytes reach
// the disk; a small buffer kept warm costs none, and the write overlaps the encoding.
class Out {
 public:
  explicit Out(std::string& s) : str_(&s) {}
  explicit Out(int fd) : fd_(fd) { buf_.reserve(kChunk + 256); }
  void append(const char* p, std::size_t n) {
    if (str_) return void(str_->append(p, n));
    buf_.append(p, n);
    if (buf_.size() >= kChunk) flush();
  }
  void append(std::string_view t) { append(t.data(), t.size()); }
  Out& operator+=(char c) { return append(&c, 1), *this; }
  Out& operator+=(std::string_view t) { return append(t), *this; }
  // Writes what is buffered; false (errno set) when the file refused it.
  bool flush() {
    const char* p = buf_.data();
    std::size_t left = buf_.size();
    while (left > 0 && ok_) {
      const ssize_t w = ::write(fd_, p, left);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        error_ = w < 0 ? errno : EIO;
        ok_ = false;
        break;
      }
      p += w, left -= static_cast<std::size_t>(w);
    }
    buf_.clear();
    return ok_;
  }
  bool ok() const { return ok_; }
  int error() const { return error_; }

 private:
  static constexpr std::size_t kChunk = std::size_t(1) << 20;
  std::string* str_ = nullptr;
  int fd_ = -1;
  std::string buf_;
  bool ok_ = true;
  int error_ = 0;
};

// Appends the shortest text that reads back as exactly `v` (std::to_chars).
template <class T>
inline void put(Out& s, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

template <class T>
inline void put_raw(Out& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);  // little-endian hosts (x86-64, arm64)
}

void encode_obj(const IndexedMesh& m, Out& s) {
  const auto n = float_normals(m);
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
}

void encode_off(const IndexedMesh& m, Out& s) {
  s += "OFF\n";
  put(s, m.vertices.size()), s += ' ', put(s, m.triangles.size()), s += " 0\n";
  for (const Vec3& v : m.vertices) put(s, v[0]), s += ' ', put(s, v[1]), s += ' ', put(s, v[2]), s += '\n';
  for (const Triangle& t : m.triangles) {
    s += '3';
    for (std::uint32_t i : t) s += ' ', put(s, i);
    s += '\n';
  }
}

void encode_ply(const IndexedMesh& m, Out& s) {
  const auto n = float_normals(m);
  s += fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment Sketchform\nelement vertex {}\nproperty float x\nproperty "
      "float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face {}\nproperty "
      "list uchar int vertex_indices\nend_header\n",
      m.vertices.size(), m.triangles.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const float v[6] = {float(m.vertices[i][0]), float(m.vertices[i][1]), float(m.vertices[i][2]), n[i][0], n[i][1], n[i][2]};
    s.append(reinterpret_cast<const char*>(v), sizeof v);
  }
  for (const Triangle& t : m.triangles) {
    char rec[13];
    rec[0] = 3;
    const std::int32_t idx[3] = {std::int32_t(t[0]), std::int32_t(t[1]), std::int32_t(t[2])};
    std::memcpy(rec + 1, idx, sizeof idx);
    s.append(rec, sizeof rec);
  }
}

void encode_stl(const IndexedMesh& m, Out& s) {
  char head[80];
  std::memset(head, ' ', sizeof head);
  std::memcpy(head, "Sketchform binary STL", 21);
  s.append(head, sizeof head);
  put_raw(s, static_cast<std::uint32_t>(m.triangles.size()));
  for (const Triangle& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    Vec3 nn = OpenMesh::cross(b - a, c - a);
    const double l = nn.norm();
    if (l > 0) nn /= l;
    const float rec[12] = {float(nn[0]), float(nn[1]), float(nn[2]), float(a[0]), float(a[1]), float(a[2]),
                           float(b[0]),  float(b[1]),  float(b[2]),  float(c[0]), float(c[1]), float(c[2])};
    char r[50];
    std::memcpy(r, rec, sizeof rec);
    r[48] = r[49] = 0;  // attribute byte count
    s.append(r, sizeof r);
  }
}

void encode_plain(const IndexedMesh& mesh, MeshFormat format, Out& out) {
  switch (format) {
    case MeshFormat::obj: return encode_obj(mesh, out);
    case MeshFormat::ply: return encode_ply(mesh, out);
    case MeshFormat::stl: return encode_stl(mesh, out);
    case MeshFormat::off: return encode_off(mesh, out);
    case MeshFormat::glb:
    case MeshFormat::gltf:
    case MeshFormat::threemf: return;
  }
}

// Writes the file to path.tmp.PID as `write` produces it and renames it over path: never
// half a file under the name asked for.
template <class F>
void write_file(const std::string& path, F&& write) {
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw MeshIOError(fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
  Out out(fd);
  write(out);
  if (!out.flush()) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw MeshIOError(fmt::format("{}: write failed: {}", path, std::strerror(out.error())));
  }
  if (::close(fd) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw MeshIOError(fmt::format("{}: cannot write: {}", path, std::strerror(e)));
  }
}

}  // namespace

std::string encode_gltf(const IndexedMesh& mesh, bool binary, const ExportOptions& options);  // gltf.cpp
std::string encode_3mf(const IndexedMesh& mesh, const ExportOptions& options);                  // threemf.cpp

std::string encode_mesh(const IndexedMesh& mesh, MeshFormat format, const ExportOptions& options) {
  if (format == MeshFormat::glb) return encode_gltf(mesh, true, options);
  if (format == MeshFormat::gltf) return encode_gltf(mesh, false, options);
  if (format == MeshFormat::threemf) return encode_3mf(mesh, options);
  std::string s;
  const std::size_t v = mesh.vertices.size(), t = mesh.triangles.size();
  switch (format) {  // what each file takes (exactly for the binary ones)
    case MeshFormat::obj: s.reserve(v * 80 + t * 40 + 64); break;
    case MeshFormat::off: s.reserve(v * 60 + t * 30 + 64); break;
    case MeshFormat::ply: s.reserve(256 + v * 24 + t * 13); break;
    default: s.reserve(84 + t * 50); break;
  }
  Out out(s);
  encode_plain(mesh, format, out);
  return s;
}

void export_mesh(const IndexedMesh& mesh, const std::string& path, const ExportOptions& options) {
  const auto format = mesh_format_of(path);
  if (!format)
    throw MeshIOError(fmt::format("{}: unknown mesh format (the extension must be one of {})", path, mesh_format_list()));
  if (*format == MeshFormat::glb || *format == MeshFormat::gltf || *format == MeshFormat::threemf) {
    const std::string bytes = encode_mesh(mesh, *format, options);
    write_file(path, [&](Out& out) { out.append(bytes); });
  } else {
    write_file(path, [&](Out& out) { encode_plain(mesh, *format, out); });
  }
}

}  // namespace sketch
