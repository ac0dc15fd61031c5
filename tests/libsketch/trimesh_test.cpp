// Export (sketch/export.hpp): every format written straight from the indexed mesh reads
// back exactly (text formats: the doubles themselves; binary ones: their float32), closed;
// GLB with the canvas texture and quantized; simplification keeps the mesh closed and the
// rim where it was; errors are one line; nothing half-written is left.
#include "sketch/export.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <tiny_gltf.h>

#include "sketch/model.hpp"
#include "sketch/trimesh.hpp"
#include "support/mesh_checks.hpp"
#include "support/shapes.hpp"

using namespace sketch;

namespace {

Model peanut_model(double sls = 4, bool shading = false) {
  test::SessionBuilder b;
  b.stroke(test::peanut({512, 384}, 200, 100));
  if (shading)
    for (int k = 0; k < 5; ++k) b.stroke(test::polyline({{380.0 + 60 * k, 330}, {400.0 + 60 * k, 440}}, false), Phase::shading);
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = sls;
  return build_model(b.session, p);
}

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("sketch_export_" + std::to_string(::getpid()) + "_" + name);
}

// The vertex positions of an OBJ ("v x y z") or OFF file as written, read with
// std::from_chars: the doubles themselves (OpenMesh's readers go through float).
std::vector<Vec3> text_positions(const std::filesystem::path& p, bool off) {
  std::ifstream in(p);
  std::vector<Vec3> out;
  std::string line;
  std::size_t count = 0, lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (off && lineno == 2) count = std::stoul(line);
    const bool vertex = off ? (lineno >= 3 && out.size() < count) : line.rfind("v ", 0) == 0;
    if (!vertex) continue;
    const char* c = line.data() + (off ? 0 : 2);
    const char* end = line.data() + line.size();
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
      while (c < end && *c == ' ') ++c;
      c = std::from_chars(c, end, v[k]).ptr;
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace

class ExportFormat : public ::testing::TestWithParam<std::string> {};

TEST_P(ExportFormat, WritesAndReadsBackExactly) {
  const Model m = peanut_model();
  const auto path = temp("model" + GetParam());
  export_mesh(m.mesh, path.string());
  const IndexedMesh back = import_mesh(path.string());
  const bool text = GetParam() == ".obj" || GetParam() == ".off";
  if (text) {
    const auto exact = text_positions(path, GetParam() == ".off");
    ASSERT_EQ(exact.size(), m.mesh.vertices.size());
    for (std::size_t i = 0; i < exact.size(); ++i) ASSERT_EQ(exact[i], m.mesh.vertices[i]) << i;
  }
  std::filesystem::remove(path);
  const bool stl = GetParam() == ".stl";  // unshared vertices: OpenMesh merges them by position
  ASSERT_EQ(back.triangles.size(), m.mesh.triangles.size());
  if (!stl) {
    ASSERT_EQ(back.vertices.size(), m.mesh.vertices.size());
    for (std::size_t i = 0; i < back.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        // What the readers give back: float32 (OpenMesh reads text through float too).
        ASSERT_EQ(float(back.vertices[i][k]), float(m.mesh.vertices[i][k])) << i;
      }
    EXPECT_EQ(back.triangles, m.mesh.triangles);
  }
  const MeshReport r = analyze(back);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.euler, 2);
  // float32 formats: the volume agrees to float precision.
  EXPECT_NEAR(r.volume, analyze(m.mesh).volume, 1e-5 * analyze(m.mesh).volume);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, ExportFormat, ::testing::Values(".obj", ".ply", ".stl", ".off", ".glb", ".gltf"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(Export, QuantizedGlbKeepsPositionsToTheirStep) {
  const Model m = peanut_model();
  ExportOptions o;
  o.quantize = true;
  const auto path = temp("q.glb");
  export_mesh(m.mesh, path.string(), o);
  const auto plain = encode_mesh(m.mesh, MeshFormat::glb);
  EXPECT_LT(std::filesystem::file_size(path), 0.75 * double(plain.size()));
  const IndexedMesh back = import_mesh(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(back.vertices.size(), m.mesh.vertices.size());
  // 16 bits over the bounding box: half a step of the largest extent (≈ 400 px / 65535).
  double worst = 0;
  for (std::size_t i = 0; i < back.vertices.size(); ++i) worst = std::max(worst, (back.vertices[i] - m.mesh.vertices[i]).norm());
  EXPECT_LT(worst, 0.5 * std::sqrt(3.0) * 420.0 / 65535.0 + 1e-6);
}

TEST(Export, GlbCarriesTheCanvasAsATexture) {
  const Model m = peanut_model(4, true);
  ASSERT_FALSE(m.canvas.pixels.empty());
  ExportOptions o;
  o.canvas_texture = &m.canvas;
  const std::string with = encode_mesh(m.mesh, MeshFormat::glb, o), without = encode_mesh(m.mesh, MeshFormat::glb);
  EXPECT_GT(with.size(), without.size() + 1000);  // a PNG and UVs
  EXPECT_NE(with.find("TEXCOORD_0"), std::string::npos);
  EXPECT_NE(with.find("image/png"), std::string::npos);
}

// Simplification keeps the mesh closed, its topology, and every rim vertex where it was.
TEST(Export, SimplifyKeepsItClosedAndTheRim) {
  const Model m = peanut_model(1);
  std::set<std::array<double, 2>> rim;
  for (std::size_t i = 0; i < m.mesh.vertices.size(); ++i)
    if (m.mesh.on_rim[i]) rim.insert({m.mesh.vertices[i][0], m.mesh.vertices[i][1]});
  for (std::size_t budget : {60000u, 20000u}) {
    const IndexedMesh s = simplify(m.mesh, budget);
    EXPECT_LE(s.triangles.size(), budget);
    test::expect_closed_manifold(s, 1, 0);
    std::set<std::array<double, 2>> kept;
    for (std::size_t i = 0; i < s.vertices.size(); ++i)
      if (s.on_rim[i]) kept.insert({s.vertices[i][0], s.vertices[i][1]});
    EXPECT_EQ(kept, rim);
    EXPECT_NEAR(analyze(s).volume, analyze(m.mesh).volume, 0.02 * analyze(m.mesh).volume);
  }
  // A size budget: the file fits it.
  const IndexedMesh small = fit_to_bytes(m.mesh, MeshFormat::glb, 1'000'000);
  EXPECT_LE(encode_mesh(small, MeshFormat::glb).size(), 1'000'000u);
  test::expect_closed_manifold(small, 1, 0);
}

TEST(Export, ErrorsAreOneLineAndLeaveNoHalfFile) {
  const Model m = peanut_model();
  EXPECT_THROW(export_mesh(m.mesh, "/tmp/x.fbx"), MeshIOError);
  try {
    export_mesh(m.mesh, "/proc/sketch-cannot-write-here.obj");
    FAIL();
  } catch (const MeshIOError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cannot"));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  // A file that exists stays whole until the new one is complete: written beside it, renamed.
  const auto path = temp("keep.off");
  export_mesh(m.mesh, path.string());
  const auto size = std::filesystem::file_size(path);
  EXPECT_THROW(export_mesh(m.mesh, (temp("no-such-dir") / "x.off").string()), MeshIOError);
  EXPECT_EQ(std::filesystem::file_size(path), size);
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    EXPECT_EQ(e.path().string().find(path.filename().string() + ".tmp"), std::string::npos) << e.path();
  std::filesystem::remove(path);
}

namespace {

// The front view of a mesh as a depth image: the largest z over each pixel centre (-inf
// where nothing is) — a software render, to compare a model with its simplification.
std::vector<double> front_depth(const IndexedMesh& m, int w, int h) {
  std::vector<double> d(std::size_t(w) * h, -std::numeric_limits<double>::infinity());
  for (const Triangle& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const int x0 = std::max(0, int(std::floor(std::min({a[0], b[0], c[0]})))), x1 = std::min(w - 1, int(std::ceil(std::max({a[0], b[0], c[0]}))));
    const int y0 = std::max(0, int(std::floor(std::min({a[1], b[1], c[1]})))), y1 = std::min(h - 1, int(std::ceil(std::max({a[1], b[1], c[1]}))));
    const double den = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1]);
    if (std::abs(den) < 1e-12) continue;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double l1 = ((b[1] - c[1]) * (px - c[0]) + (c[0] - b[0]) * (py - c[1])) / den;
        const double l2 = ((c[1] - a[1]) * (px - c[0]) + (a[0] - c[0]) * (py - c[1])) / den;
        const double l3 = 1 - l1 - l2;
        if (l1 < 0 || l2 < 0 || l3 < 0) continue;
        double& z = d[std::size_t(y) * w + x];
        z = std::max(z, l1 * a[2] + l2 * b[2] + l3 * c[2]);
      }
  }
  return d;
}

}  // namespace

// A gallery model (the almond at its thesis parameters, SLS 1, with its shading) fits in
// 5 MB of GLB — quantized, with its ink as a texture — and still looks like itself: the
// same silhouette to a pixel's rim (coverage IoU ≥ 0.995) and the same relief (mean depth
// difference ≤ 1 % of its height). The file passes the validator (tools.gltf_validator).
TEST(Export, AGalleryModelFitsInFiveMegabytes) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/almond.jsonl");
  ModelParams p;
  p.inflate.ic = 0.6;
  const Model m = build_model(s, p);
  ExportOptions o;
  o.quantize = true;
  o.canvas_texture = &m.canvas;
  ASSERT_GT(encode_mesh(m.mesh, MeshFormat::glb, o).size(), 5'000'000u);  // it has to shrink
  const IndexedMesh small = fit_to_bytes(m.mesh, MeshFormat::glb, 5'000'000, o);
  EXPECT_LE(encode_mesh(small, MeshFormat::glb, o).size(), 5'000'000u);
  test::expect_closed_manifold(small, 1, 0);
  const auto a = front_depth(m.mesh, 1024, 768), b = front_depth(small, 1024, 768);
  std::size_t both = 0, either = 0;
  double diff = 0, top = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool ia = std::isfinite(a[i]), ib = std::isfinite(b[i]);
    both += ia && ib, either += ia || ib;
    if (ia && ib) diff += std::abs(a[i] - b[i]), top = std::max(top, a[i]);
  }
  EXPECT_GE(double(both) / double(either), 0.995);
  EXPECT_LE(diff / double(both), 0.01 * top);
}

// A mesh scaled to its drawn size (sketch mesh --units mm: units_per_pixel mm a pixel)
// keeps its texture on the ink: the UVs are the unscaled mesh's.
TEST(Export, ScaledMeshKeepsItsTextureCoordinates) {
  const Model m = peanut_model(4, true);
  ExportOptions o;
  o.canvas_texture = &m.canvas;
  IndexedMesh scaled = m.mesh;
  const double k = 0.248;
  for (auto& v : scaled.vertices) v *= k;
  ExportOptions ok = o;
  ok.units_per_pixel = k;
  auto uvs = [](const std::string& glb) {
    tinygltf::Model g;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    EXPECT_TRUE(loader.LoadBinaryFromMemory(&g, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()),
                                            static_cast<unsigned>(glb.size())))
        << err;
    const auto& a = g.accessors.at(g.meshes.at(0).primitives.at(0).attributes.at("TEXCOORD_0"));
    const auto& view = g.bufferViews.at(a.bufferView);
    const float* p = reinterpret_cast<const float*>(g.buffers.at(view.buffer).data.data() + view.byteOffset + a.byteOffset);
    return std::vector<float>(p, p + 2 * a.count);
  };
  const auto a = uvs(encode_mesh(m.mesh, MeshFormat::glb, o)), b = uvs(encode_mesh(scaled, MeshFormat::glb, ok));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-6f) << i;
}
