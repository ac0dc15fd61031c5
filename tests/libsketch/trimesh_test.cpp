#include "sketch/trimesh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "sketch/model.hpp"
#include "support/shapes.hpp"

using namespace sketch;

class ExportFormat : public ::testing::TestWithParam<std::string> {};

TEST_P(ExportFormat, WritesAndReadsBack) {
  test::SessionBuilder b;
  b.stroke(test::peanut({512, 384}, 200, 100));
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 4;
  Model m = build_model(b.session, p);
  TriMesh mesh = to_trimesh(m.mesh);
  auto path = std::filesystem::temp_directory_path() /
              ("sketch_export_test" + std::to_string(::getpid()) + GetParam());
  write_mesh(mesh, path.string());
  TriMesh back = read_mesh(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(back.n_vertices(), mesh.n_vertices());
  EXPECT_EQ(back.n_faces(), mesh.n_faces());
  MeshReport r = analyze(to_indexed(back));
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.euler, 2);
  // Binary STL stores float32: volume agrees to float precision.
  EXPECT_NEAR(r.volume, analyze(m.mesh).volume, 1e-5 * analyze(m.mesh).volume);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, ExportFormat, ::testing::Values(".obj", ".ply", ".stl", ".off"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(Export, UnknownExtensionAndUnwritablePathAreClearErrors) {
  TriMesh mesh;
  EXPECT_THROW(write_mesh(mesh, "/tmp/x.fbx"), MeshIOError);
  try {
    write_mesh(mesh, "/proc/sketch-cannot-write-here.obj");
    FAIL();
  } catch (const MeshIOError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cannot"));
  }
}
