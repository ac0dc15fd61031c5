// glTF 2.0 and GLB through tinygltf (Debian's libtinygltf): positions, normals, indices,
// a clay material like the viewer's, optionally the ink canvas as a texture, and the
// model's parameters in extras; quantized attributes (KHR_mesh_quantization) on request.
#include <fmt/format.h>
#include <tiny_gltf.h>

// The texture's PNG: stb's writer, private to this file (static functions).
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "normal_map.hpp"
#include "sketch/export.hpp"
#include "sketch/trimesh.hpp"

namespace sketch {

std::vector<std::array<float, 3>> float_normals(const IndexedMesh& m);  // export.cpp

namespace {

// Appends `bytes` to the buffer at a 4-byte boundary and makes a buffer view of them.
int add_view(tinygltf::Model& m, const void* bytes, std::size_t n, int target) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = n;
  v.target = target;
  buf.insert(buf.end(), static_cast<const unsigned char*>(bytes), static_cast<const unsigned char*>(bytes) + n);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size() - 1);
}

int add_accessor(tinygltf::Model& m, int view, int component, int type, std::size_t count, bool normalized,
                 std::vector<double> min = {}, std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.normalized = normalized;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size() - 1);
}

// An output stream that appends straight to a string (no second copy through a
// stringstream's own buffer).
class StringSink : public std::streambuf {
 public:
  explicit StringSink(std::string& out) : out_(out) {}

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    out_.append(s, static_cast<std::size_t>(n));
    return n;
  }
  int_type overflow(int_type c) override {
    if (c != traits_type::eof()) out_.push_back(static_cast<char>(c));
    return c;
  }

 private:
  std::string& out_;
};

void png_to_vector(void* ctx, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(ctx);
  out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
}

// An RGB image as a PNG texture (linear filtering, mipmapped, clamped); returns the
// texture's index.
int add_png_texture(tinygltf::Model& m, const std::uint8_t* rgb, int w, int h) {
  std::vector<unsigned char> png;
  stbi_write_png_to_func(png_to_vector, &png, w, h, 3, rgb, w * 3);
  tinygltf::Image img;
  img.mimeType = "image/png";
  img.bufferView = add_view(m, png.data(), png.size(), 0);
  m.images.push_back(img);
  if (m.samplers.empty()) {
    tinygltf::Sampler smp;
    smp.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    // Mipmapped: a phone shows the model smaller than the canvas, and relief finer than a
    // screen pixel would alias into hatching.
    smp.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    smp.wrapS = smp.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    m.samplers.push_back(smp);
  }
  tinygltf::Texture tex;
  tex.source = static_cast<int>(m.images.size() - 1);
  tex.sampler = 0;
  m.textures.push_back(tex);
  return static_cast<int>(m.textures.size() - 1);
}

}  // namespace

std::string encode_gltf(const IndexedMesh& mesh, bool binary, const ExportOptions& o) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "Sketchform";
  m.buffers.resize(1);
  const std::size_t nv = mesh.vertices.size();
  m.buffers[0].data.reserve(nv * (o.quantize ? 12 : 24) + mesh.triangles.size() * 12 + (o.canvas_texture ? nv * 8 + (1 << 20) : 0) + 64);
  const auto normals = float_normals(mesh);

  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (const Vec3& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  if (nv == 0) lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = 0;

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Node node;
  const double s = o.metres_per_unit;
  if (o.quantize) {
    // Positions as normalized unsigned shorts over the bounding box; the node's scale and
    // translation map them back (KHR_mesh_quantization).
    m.extensionsUsed.push_back("KHR_mesh_quantization");
    m.extensionsRequired.push_back("KHR_mesh_quantization");
    std::vector<std::uint16_t> q(nv * 4, 0);  // 4 per vertex: attribute strides are multiples of 4
    double ext[3];
    for (int k = 0; k < 3; ++k) ext[k] = std::max(hi[k] - lo[k], 1e-12);
    for (std::size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k)
        q[i * 4 + k] = static_cast<std::uint16_t>(std::lround((mesh.vertices[i][k] - lo[k]) / ext[k] * 65535.0));
    const int pv = add_view(m, q.data(), q.size() * 2, TINYGLTF_TARGET_ARRAY_BUFFER);
    m.bufferViews[static_cast<std::size_t>(pv)].byteStride = 8;
    // POSITION's min and max are required, in the stored (integer) values.
    std::vector<double> qmin(3, 65535), qmax(3, 0);
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t k = 0; k < 3; ++k) qmin[k] = std::min<double>(qmin[k], q[i * 4 + k]), qmax[k] = std::max<double>(qmax[k], q[i * 4 + k]);
    if (nv == 0) qmin = qmax = {0, 0, 0};
    prim.attributes["POSITION"] = add_accessor(m, pv, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC3, nv,
                                               false, qmin, qmax);
    std::vector<std::int8_t> qn(nv * 4, 0);
    for (std::size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) qn[i * 4 + k] = static_cast<std::int8_t>(std::lround(normals[i][k] * 127.0f));
    const int nvw = add_view(m, qn.data(), qn.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
    m.bufferViews[static_cast<std::size_t>(nvw)].byteStride = 4;
    prim.attributes["NORMAL"] = add_accessor(m, nvw, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_VEC3, nv, true);
    node.scale = {ext[0] / 65535.0 * s, ext[1] / 65535.0 * s, ext[2] / 65535.0 * s};
    node.translation = {lo[0] * s, lo[1] * s, lo[2] * s};
  } else {
    // Positions in mesh units (pixels), exact as floats; the node scales them to metres.
    std::vector<float> p(nv * 3);
    float pmin[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    float pmax[3] = {-pmin[0], -pmin[1], -pmin[2]};
    for (std::size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) {
        const float f = static_cast<float>(mesh.vertices[i][k]);
        p[i * 3 + k] = f;
        pmin[k] = std::min(pmin[k], f), pmax[k] = std::max(pmax[k], f);
      }
    if (nv == 0) pmin[0] = pmin[1] = pmin[2] = pmax[0] = pmax[1] = pmax[2] = 0;
    const int pv = add_view(m, p.data(), p.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["POSITION"] = add_accessor(m, pv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv, false,
                                               {pmin[0], pmin[1], pmin[2]}, {pmax[0], pmax[1], pmax[2]});
    const int nvw = add_view(m, normals.data(), normals.size() * 12, TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["NORMAL"] = add_accessor(m, nvw, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv, false);
    node.scale = {s, s, s};
  }
  // The relief of the full mesh this one was simplified from, as normal maps.
  NormalMaps maps;
  if (o.detail && o.detail != &mesh && nv > 0 && o.canvas_width > 0 && o.canvas_height > 0 &&
      double(mesh.triangles.size()) >= kMapMinShare * double(o.detail->triangles.size())) {
    const int div = std::max(1, o.normal_map_divisor);
    maps = bake_normal_maps(mesh, normals, *o.detail, std::max(1, o.canvas_width / div), std::max(1, o.canvas_height / div),
                            o.units_per_pixel * double(o.canvas_width) / double(std::max(1, o.canvas_width / div)));
  }
  const bool mapped = !maps.rgb[0].empty() || !maps.rgb[1].empty();
  if (mapped) {
    // TANGENT, as the maps were baked against (w = +1).
    if (o.quantize) {
      std::vector<std::int8_t> qt(nv * 4);
      for (std::size_t i = 0; i < nv; ++i)
        for (int k = 0; k < 4; ++k) qt[i * 4 + std::size_t(k)] = static_cast<std::int8_t>(std::lround(maps.tangents[i][std::size_t(k)] * 127.0f));
      const int tv = add_view(m, qt.data(), qt.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
      m.bufferViews[static_cast<std::size_t>(tv)].byteStride = 4;
      prim.attributes["TANGENT"] = add_accessor(m, tv, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_VEC4, nv, true);
    } else {
      const int tv = add_view(m, maps.tangents.data(), maps.tangents.size() * 16, TINYGLTF_TARGET_ARRAY_BUFFER);
      prim.attributes["TANGENT"] = add_accessor(m, tv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, nv, false);
    }
  }
  // Indices: 16-bit when they fit; with normal maps the front and the back half are two
  // primitives on the same vertices, each with its own map.
  const bool small = nv <= 65535;
  auto add_indices = [&](const std::vector<const Triangle*>& tris) {
    std::vector<std::uint32_t> idx32;
    std::vector<std::uint16_t> idx16;
    for (const Triangle* t : tris)
      for (std::uint32_t i : *t) small ? idx16.push_back(static_cast<std::uint16_t>(i)) : idx32.push_back(i);
    const int iv = small ? add_view(m, idx16.data(), idx16.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER)
                         : add_view(m, idx32.data(), idx32.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    return add_accessor(m, iv, small ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                        TINYGLTF_TYPE_SCALAR, tris.size() * 3, false);
  };
  std::array<std::vector<const Triangle*>, 2> halves;
  for (const Triangle& t : mesh.triangles) halves[mapped && half_of(mesh, t) < 0 ? 1 : 0].push_back(&t);

  // The viewer's clay: a warm base colour, rough, not metallic; the ink as a texture.
  tinygltf::Material mat;
  mat.name = "clay";
  mat.pbrMetallicRoughness.baseColorFactor = {0.85, 0.66, 0.52, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.75;
  const bool inked = o.canvas_texture && !o.canvas_texture->pixels.empty();
  if (inked) {
    const Image& c = *o.canvas_texture;
    std::vector<unsigned char> rgb(std::size_t(c.width) * c.height * 3);
    for (std::size_t i = 0; i < c.pixels.size(); ++i) {
      const auto g = static_cast<unsigned char>(std::lround(std::clamp(c.pixels[i], 0.0f, 1.0f) * 255.0f));
      rgb[i * 3] = rgb[i * 3 + 1] = rgb[i * 3 + 2] = g;
    }
    mat.pbrMetallicRoughness.baseColorTexture.index = add_png_texture(m, rgb.data(), c.width, c.height);
  }
  if (inked || mapped) {
    // UVs: where each vertex lies on the canvas (mesh frame y up → texture v down).
    std::vector<float> uv(nv * 2);
    for (std::size_t i = 0; i < nv; ++i) {
      uv[i * 2] = static_cast<float>(mesh.vertices[i][0] / (o.canvas_width * o.units_per_pixel));
      uv[i * 2 + 1] = static_cast<float>(1.0 - mesh.vertices[i][1] / (o.canvas_height * o.units_per_pixel));
    }
    const int uvv = add_view(m, uv.data(), uv.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.attributes["TEXCOORD_0"] = add_accessor(m, uvv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, nv, false);
  }
  tinygltf::Mesh gm;
  for (int h = 0; h < (mapped ? 2 : 1); ++h) {
    if (mapped && halves[std::size_t(h)].empty()) continue;
    tinygltf::Material hm = mat;
    if (mapped) {
      hm.name = h == 0 ? "clay (front)" : "clay (back)";
      if (!maps.rgb[std::size_t(h)].empty())
        hm.normalTexture.index = add_png_texture(m, maps.rgb[std::size_t(h)].data(), maps.width, maps.height);
    }
    m.materials.push_back(hm);
    tinygltf::Primitive p = prim;
    p.indices = add_indices(halves[std::size_t(h)]);
    p.material = static_cast<int>(m.materials.size() - 1);
    gm.primitives.push_back(p);
  }
  gm.name = "model";
  m.meshes.push_back(gm);
  node.mesh = 0;
  node.name = "sketchform";
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  {
    tinygltf::Value::Object obj;
    for (const auto& [k, v] : o.extras) obj[k] = tinygltf::Value(v);
    obj["metres_per_unit"] = tinygltf::Value(s);  // the mesh's units are canvas pixels
    m.asset.extras = tinygltf::Value(obj);
  }
  if (!binary) {
    // A .gltf carries its buffer inline as a data URI (one file to share).
    m.buffers[0].uri.clear();
  }
  std::string bytes;
  bytes.reserve(m.buffers[0].data.size() * (binary ? 1 : 4) / (binary ? 1 : 3) + 65536);
  StringSink sink(bytes);
  std::ostream out(&sink);
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, out, /*prettyPrint=*/!binary, /*writeBinary=*/binary))
    throw MeshIOError("glTF: tinygltf could not write the model");
  return bytes;
}

IndexedMesh import_gltf(const std::string& path);  // below

IndexedMesh import_mesh(const std::string& path) {
  const auto f = mesh_format_of(path);
  if (f == MeshFormat::glb || f == MeshFormat::gltf) return import_gltf(path);
  return to_indexed(read_mesh(path));
}

IndexedMesh import_gltf(const std::string& path) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = mesh_format_of(path) == MeshFormat::glb ? loader.LoadBinaryFromFile(&m, &err, &warn, path)
                                                           : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  if (!ok) throw MeshIOError(fmt::format("{}: {}", path, err.empty() ? "not a glTF file" : err));
  IndexedMesh out;
  if (m.meshes.empty() || m.meshes[0].primitives.empty()) return out;
  const auto& node = m.nodes.empty() ? tinygltf::Node{} : m.nodes[0];
  auto view_data = [&](const tinygltf::Accessor& a, std::size_t& stride, std::size_t elem) {
    const auto& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
    stride = v.byteStride ? v.byteStride : elem;
    return m.buffers.at(static_cast<std::size_t>(v.buffer)).data.data() + v.byteOffset + a.byteOffset;
  };
  double scale[3] = {1, 1, 1}, move[3] = {0, 0, 0};
  for (int k = 0; k < 3 && node.scale.size() == 3; ++k) scale[k] = node.scale[static_cast<std::size_t>(k)];
  for (int k = 0; k < 3 && node.translation.size() == 3; ++k) move[k] = node.translation[static_cast<std::size_t>(k)];
  // Back to mesh units (what we wrote says how many metres one is).
  double per_unit = 1;
  if (m.asset.extras.IsObject() && m.asset.extras.Has("metres_per_unit") &&
      m.asset.extras.Get("metres_per_unit").IsNumber())
    per_unit = m.asset.extras.Get("metres_per_unit").GetNumberAsDouble();
  if (!(per_unit > 0)) per_unit = 1;
  // Every primitive (a normal-mapped model has the front and the back half each as one, on
  // the same vertices): each POSITION accessor's vertices once.
  std::map<int, std::uint32_t> first_vertex;
  for (const auto& prim : m.meshes[0].primitives) {
    const int pos = prim.attributes.at("POSITION");
    auto [it, fresh] = first_vertex.emplace(pos, static_cast<std::uint32_t>(out.vertices.size()));
    if (fresh) {
      const auto& pa = m.accessors.at(static_cast<std::size_t>(pos));
      std::size_t stride = 0;
      const bool quantized = pa.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      const unsigned char* p = view_data(pa, stride, quantized ? 6 : 12);
      for (std::size_t i = 0; i < pa.count; ++i) {
        Vec3 v;
        for (int k = 0; k < 3; ++k) {
          double x;
          if (quantized) {
            std::uint16_t q;
            std::memcpy(&q, p + i * stride + std::size_t(k) * 2, 2);
            x = q;  // the node's scale is the extent / 65535
          } else {
            float f;
            std::memcpy(&f, p + i * stride + std::size_t(k) * 4, 4);
            x = f;
          }
          v[k] = (x * scale[k] + move[k]) / per_unit;
        }
        out.vertices.push_back(v);
      }
    }
    const std::uint32_t base = it->second;
    const auto& ia = m.accessors.at(static_cast<std::size_t>(prim.indices));
    const bool i16 = ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    std::size_t stride = 0;
    const unsigned char* ip = view_data(ia, stride, i16 ? 2 : 4);
    for (std::size_t t = 0; t + 2 < ia.count; t += 3) {
      Triangle tri;
      for (int k = 0; k < 3; ++k) {
        if (i16) {
          std::uint16_t x;
          std::memcpy(&x, ip + (t + std::size_t(k)) * 2, 2);
          tri[static_cast<std::size_t>(k)] = base + x;
        } else {
          std::uint32_t x;
          std::memcpy(&x, ip + (t + std::size_t(k)) * 4, 4);
          tri[static_cast<std::size_t>(k)] = base + x;
        }
      }
      out.triangles.push_back(tri);
    }
  }
  out.on_rim.assign(out.vertices.size(), 0);
  out.side.assign(out.vertices.size(), 0);
  return out;
}

}  // namespace sketch
