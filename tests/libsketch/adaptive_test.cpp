// Adaptive meshing (InflateParams::adaptive_error_px): blocks of whole cells where the
// surface is smooth, against the uniform grid's surface of the same drawing.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "sketch/model.hpp"
#include "sketch/quickdraw.hpp"
#include "sketch/session.hpp"
#include "support/mesh_checks.hpp"
#include "support/shapes.hpp"
#include "support/surface_samples.hpp"

using namespace sketch;
using sketch::test::expect_closed_manifold;
using sketch::test::expect_closed_manifold_any;

namespace {

Model disk_model(double adaptive) {
  test::SessionBuilder b;
  b.stroke(test::circle({512, 384}, 200));
  ModelParams p;
  p.inflate.ic = 1;
  p.inflate.sls_px = p.inflate.tec_px = 1;
  p.inflate.adaptive_error_px = adaptive;
  return build_model(b.session, p);
}

Model example(const std::string& name, double adaptive, bool shading = true, CanvasSize canvas = {}) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/" + name + ".jsonl");
  ModelParams p;
  p.inflate.adaptive_error_px = adaptive;
  p.shading.enabled = shading;
  if (canvas.width > 0) p.canvas = canvas;
  return build_model(s, p);
}

}  // namespace

// Every vertex of the adaptive mesh is a vertex of the uniform one, at the same place: the
// blocks use grid nodes only (their corners, their centres, their neighbours' corners)
// and the cut cells along the rim are meshed as before.
TEST(AdaptiveMesh, ItsVerticesAreTheUniformMeshes) {
  const Model uniform = example("leaf", 0, false), adaptive = example("leaf", 0.25, false);
  std::set<std::tuple<double, double, double>> at;
  for (const Vec3& v : uniform.mesh.vertices) at.insert({v[0], v[1], v[2]});
  std::size_t missing = 0;
  for (const Vec3& v : adaptive.mesh.vertices) missing += !at.count({v[0], v[1], v[2]});
  EXPECT_EQ(missing, 0u);
  EXPECT_LT(adaptive.mesh.triangles.size(), uniform.mesh.triangles.size() / 3);
  expect_closed_manifold(adaptive.mesh);
}

// A disk with IC = 1 stays a sphere. The blocks meet every node of the uniform surface
// within 0.25 px; z = √(r² − ρ²) is concave, so a chord lies below it and the volume
// can only shrink, by at most 0.25 px over the disk's area on each side: 2·0.25·πr² is
// 0.19 % of the sphere's 4/3·πr³ at r = 200. The uniform mesh's own deficit (the polygon's
// sagitta, the rim band) is bounded as in InflateGeneral.DiskWithIcOneIsStillASphere.
TEST(AdaptiveMesh, ADiskIsStillASphere) {
  const double r = 200, s = 10.0 * 10.0 / (8 * r);
  const Model uniform = disk_model(0), adaptive = disk_model(0.25);
  const MeshReport ru = analyze(uniform.mesh), ra = expect_closed_manifold(adaptive.mesh);
  const double v_true = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_LE(ra.volume, ru.volume * (1 + 1e-12));
  EXPECT_GE(ra.volume, ru.volume - 2 * 0.25 * M_PI * r * r);
  EXPECT_NEAR(ra.volume, v_true, v_true * (6 * s / r + 0.005 + 0.0019));
  std::printf("disk r = 200: %zu triangles (uniform %zu), volume %.4f %% off the sphere's (uniform %.4f %%)\n",
              adaptive.mesh.triangles.size(), uniform.mesh.triangles.size(), 100 * (ra.volume - v_true) / v_true,
              100 * (ru.volume - v_true) / v_true);
  const Vec3 c(512, 384, 0);
  double worst = 0;
  for (const Vec3& p : adaptive.mesh.vertices) worst = std::max(worst, std::abs((p - c).norm() - r));
  EXPECT_LE(worst, 1.0);
  EXPECT_LT(adaptive.mesh.triangles.size(), uniform.mesh.triangles.size() / 4);
}

// Between the nodes, too, the adaptive surface stays near the uniform one: sampled at a
// quarter of the spacing, front and back, the shading's relief applied to both. The
// blocks are checked at the nodes (0.25 px); between them the uniform surface bends along
// its cells' edges where a block's triangle is flat, by at most the curvature over one
// cell: half the check's error again is allowed, 0.5 px in all (the issue's bound).
TEST(AdaptiveMesh, FollowsTheUniformSurfaceShadingIncluded) {
  for (const char* name : {"almond", "fish", "hand", "leaf", "dress", "complex"}) {
    SCOPED_TRACE(name);
    const Model uniform = example(name, 0), adaptive = example(name, 0.25);
    expect_closed_manifold_any(adaptive.mesh);
    const auto a = test::samples_between_nodes(uniform.mesh, 1.0);
    const auto b = test::SurfaceSamples(adaptive.mesh, a.x0, a.y0, a.step, a.nx, a.ny);
    const test::SurfaceDeviation d = test::deviation(a, b);
    std::printf("%s: %zu triangles (uniform %zu), largest deviation %.3f px over %zu samples\n", name,
                adaptive.mesh.triangles.size(), uniform.mesh.triangles.size(), d.largest, d.compared);
    EXPECT_LE(d.largest, 0.5);
    EXPECT_EQ(d.only_one, 0u);
    EXPECT_GT(d.compared, 1000u);
    EXPECT_LT(adaptive.mesh.triangles.size(), uniform.mesh.triangles.size());
  }
}

// The parameter is checked like the others.
TEST(AdaptiveMesh, ABadErrorIsRefused) {
  for (double bad : {-1.0, std::nan("")}) EXPECT_THROW(disk_model(bad), ModelError);
}

// Real drawings (tests/data/human-drawings): the adaptive mesh of each is a closed,
// oriented manifold with the uniform mesh's topology (pieces and handles), and stays
// within 0.5 px of its surface between the nodes.
TEST(AdaptiveMesh, EveryHumanDrawingKeepsItsTopology) {
  const std::filesystem::path dir = std::filesystem::path(SKETCH_SOURCE_DIR) / "tests/data/human-drawings";
  std::size_t drawings = 0, uniform_triangles = 0, adaptive_triangles = 0;
  double worst = 0;
  // Every fourth drawing (all 200 took 37 s here, against 9 s), every twentieth under the
  // sanitizers, which judge the code paths.
#ifdef SKETCH_SANITIZED
  const std::size_t stride = 20;
#else
  const std::size_t stride = 4;
#endif
  for (const char* category : {"airplane", "bird", "butterfly", "flower", "house", "mug", "octopus", "tree"}) {
    const auto all = read_quickdraw_file((dir / (std::string(category) + ".ndjson")).string());
    for (std::size_t k = 0; k < all.size(); k += stride) {
      SCOPED_TRACE(std::string(category) + " #" + std::to_string(k));
      ModelParams p;
      p.inflate.sls_px = p.inflate.tec_px = 2;
      p.shading.enabled = false;
      const Model uniform = build_model(all[k].session, p);
      p.inflate.adaptive_error_px = 0.25;
      const Model adaptive = build_model(all[k].session, p);
      const MeshReport ru = analyze(uniform.mesh), ra = expect_closed_manifold_any(adaptive.mesh);
      EXPECT_EQ(ra.components, ru.components);
      EXPECT_EQ(ra.euler, ru.euler);
      const auto a = test::samples_between_nodes(uniform.mesh, 2.0);
      const test::SurfaceDeviation d = test::deviation(a, test::SurfaceSamples(adaptive.mesh, a.x0, a.y0, a.step, a.nx, a.ny));
      EXPECT_LE(d.largest, 0.5);
      worst = std::max(worst, d.largest);
      ++drawings, uniform_triangles += uniform.mesh.triangles.size(), adaptive_triangles += adaptive.mesh.triangles.size();
    }
  }
  std::printf("%zu drawings at SLS 2: %zu triangles (uniform %zu), largest deviation %.3f px\n", drawings,
              adaptive_triangles, uniform_triangles, worst);
}

// A lower IC scales every height down, so each block's chord still meets its nodes within
// the error (each |z − chord| scales with it): reheight may move the heights alone. A
// higher one could take a block past it: the mesh must be made again.
TEST(AdaptiveMesh, ReheightOnlyLowersTheHeights) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/leaf.jsonl");
  ModelParams p;
  p.shading.enabled = false;
  p.inflate.ic = 0.6;
  p.inflate.adaptive_error_px = 0.25;
  Model m = build_model(s, p);
  InflateParams lower = p.inflate, higher = p.inflate;
  lower.ic = 0.4, higher.ic = 0.8;
  IndexedMesh mesh = m.mesh;
  EXPECT_FALSE(reheight(mesh, m.vertex_u, p.inflate, higher));
  ASSERT_TRUE(reheight(mesh, m.vertex_u, p.inflate, lower));
  // The reheighted blocks against every cell meshed at the lower IC, between the nodes.
  p.inflate = lower;
  p.inflate.adaptive_error_px = 0;
  const Model uniform = build_model(s, p);
  const auto a = test::samples_between_nodes(uniform.mesh, 1.0);
  const test::SurfaceDeviation d = test::deviation(a, test::SurfaceSamples(mesh, a.x0, a.y0, a.step, a.nx, a.ny));
  std::printf("lowered IC: largest deviation %.3f px from the uniform mesh's\n", d.largest);
  EXPECT_LE(d.largest, 0.5);
  EXPECT_EQ(d.only_one, 0u);
}
