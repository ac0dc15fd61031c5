// analyze (sketch/indexed_mesh.hpp) on meshes small enough to count by hand: a regular
// tetrahedron and an octahedron, then each defect the report names made on purpose — a
// face turned over, a face missing, a fin on an edge, a repeated vertex, two pieces, a
// vertex no face uses — and a fan whose centre has many neighbours (an adaptive block's).
#include "sketch/indexed_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace sketch;

namespace {

// The regular tetrahedron with corners at alternate corners of the cube [−1, 1]³, its
// faces wound outward: edge √8, volume 8/3, area 4 · (√3/4) · 8 = 8√3, every angle 60°.
IndexedMesh tetrahedron(double dx = 0) {
  IndexedMesh m;
  m.add_vertex(Vec3(1 + dx, 1, 1), 1, false);
  m.add_vertex(Vec3(1 + dx, -1, -1), 1, false);
  m.add_vertex(Vec3(-1 + dx, 1, -1), 1, false);
  m.add_vertex(Vec3(-1 + dx, -1, 1), 1, false);
  m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return m;
}

void add_offset(IndexedMesh& into, const IndexedMesh& other) {
  const auto base = static_cast<std::uint32_t>(into.vertices.size());
  for (const Vec3& v : other.vertices) into.add_vertex(v, 1, false);
  for (const Triangle& t : other.triangles) into.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

}  // namespace

TEST(Analyze, TheRegularTetrahedron) {
  const MeshReport r = analyze(tetrahedron());
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.triangles, 4u);
  EXPECT_EQ(r.euler, 2);  // 4 − 6 + 4
  EXPECT_EQ(r.components, 1u);
  EXPECT_NEAR(r.volume, 8.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.area, 8 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(r.min_angle_deg, 60, 1e-9);
}

// The octahedron's faces are right isosceles only in projection; in 3D they are equilateral
// (edge √2 between unit axis points): 6 − 12 + 8 = 2, volume 4/3.
TEST(Analyze, TheOctahedron) {
  IndexedMesh m;
  const Vec3 p[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& v : p) m.add_vertex(v, 1, false);
  // Around +z and −z, counter-clockwise seen from outside.
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const MeshReport r = analyze(m);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.euler, 2);
  EXPECT_NEAR(r.volume, 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.min_angle_deg, 60, 1e-9);
}

TEST(Analyze, AFaceTurnedOverMisorientsItsThreeEdges) {
  IndexedMesh m = tetrahedron();
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.misoriented_edges, 3u);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_FALSE(r.closed_manifold());
  EXPECT_EQ(r.euler, 2);
}

TEST(Analyze, AMissingFaceLeavesThreeBoundaryEdges) {
  IndexedMesh m = tetrahedron();
  m.triangles.pop_back();
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.boundary_edges, 3u);
  EXPECT_EQ(r.misoriented_edges, 0u);
  EXPECT_EQ(r.euler, 1);  // 4 − 6 + 3: a disk
  EXPECT_FALSE(r.closed_manifold());
}

TEST(Analyze, AFinOnAnEdgeIsNonManifold) {
  IndexedMesh m = tetrahedron();
  m.add_vertex(Vec3(3, 3, 0), 1, false);
  m.triangles.push_back({0, 1, 4});  // a third face on edge 0–1
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.nonmanifold_edges, 1u);
  EXPECT_EQ(r.boundary_edges, 2u);  // 1–4 and 4–0
  EXPECT_EQ(r.components, 1u);
}

TEST(Analyze, ARepeatedVertexIsDegenerate) {
  IndexedMesh m = tetrahedron();
  m.triangles.push_back({0, 0, 1});
  const MeshReport r = analyze(m);
  EXPECT_EQ(r.degenerate_triangles, 1u);
  EXPECT_EQ(r.min_angle_deg, 0);
  EXPECT_FALSE(r.closed_manifold());
}

TEST(Analyze, TwoPiecesAndAnUnusedVertex) {
  IndexedMesh m = tetrahedron();
  add_offset(m, tetrahedron(10));
  m.add_vertex(Vec3(50, 50, 50), 1, false);  // used by no face: not counted in V
  const MeshReport r = analyze(m);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.euler, 4);  // 8 − 12 + 8
  EXPECT_NEAR(r.volume, 16.0 / 3.0, 1e-12);
}

// A bipyramid over an n-gon: two apexes of degree n, the equator's vertices of degree 4;
// closed, V − E + F = (n + 2) − 3n + 2n = 2. Its smallest angle is at an apex, 360°/n
// in the limit of a flat bipyramid; here the apexes are at height 1 over a unit n-gon, so
// the apex angle is the angle between two unit-circle points seen from (0, 0, 1):
// cos θ = (cos(2π/n) + 1) / 2.
TEST(Analyze, ABipyramidWithHighDegreeApexes) {
  const int n = 200;
  IndexedMesh m;
  for (int k = 0; k < n; ++k) m.add_vertex(Vec3(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n), 0), 0, true);
  const auto top = m.add_vertex(Vec3(0, 0, 1), 1, false), bottom = m.add_vertex(Vec3(0, 0, -1), -1, false);
  for (std::uint32_t k = 0; k < std::uint32_t(n); ++k) {
    const std::uint32_t next = (k + 1) % n;
    m.triangles.push_back({k, next, top});
    m.triangles.push_back({next, k, bottom});
  }
  const MeshReport r = analyze(m);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.euler, 2);
  EXPECT_EQ(r.components, 1u);
  const double apex = std::acos((std::cos(2 * M_PI / n) + 1) / 2) * 180 / M_PI;
  EXPECT_NEAR(r.min_angle_deg, apex, 1e-6);
  // Volume: two pyramids of height 1 over the n-gon of area (n/2)·sin(2π/n).
  EXPECT_NEAR(r.volume, 2.0 / 3.0 * (n / 2.0) * std::sin(2 * M_PI / n), 1e-9);
}

// The smallest angle is found at the vertex facing each triangle's shortest side only:
// on random triangles — slivers, near-isosceles and exactly isosceles ones, with each
// corner in turn the smallest — it is the smallest of all three angles of every triangle,
// each by the law of cosines written out here (atan2 of the cross and dot products).
TEST(Analyze, TheSmallestAngleOfRandomTriangles) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    IndexedMesh m;
    double want = 180;
    for (int f = 0; f < 50; ++f) {
      Vec3 p[3] = {{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
      if (f % 5 == 1) p[2] = p[0] + 1e-3 * (p[2] - p[0]) + (p[1] - p[0]);  // a sliver
      if (f % 5 == 2) p[2] = p[0] + (p[1] - p[0]).norm() * Vec3(0, 0, 1) + Vec3(1e-9, 0, 0);  // near-isosceles
      if (f % 5 == 3) p[1] = Vec3(-p[2][0], p[2][1], p[2][2]), p[0] = Vec3(0, p[0][1], p[0][2]);  // isosceles
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (const Vec3& v : p) m.add_vertex(v, 1, false);
      m.triangles.push_back({base, base + 1, base + 2});
      for (int k = 0; k < 3; ++k) {
        const Vec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
        want = std::min(want, std::atan2(OpenMesh::cross(e1, e2).norm(), OpenMesh::dot(e1, e2)) * 180 / M_PI);
      }
    }
    const MeshReport r = analyze(m);
    ASSERT_EQ(r.degenerate_triangles, 0u);
    ASSERT_NEAR(r.min_angle_deg, want, 1e-6 * std::max(1.0, want)) << "trial " << trial;
  }
}
