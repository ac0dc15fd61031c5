// The general inflation: any simple outline, holes, several objects.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sketch/model.hpp"
#include "sketch/trimesh.hpp"
#include "support/mesh_checks.hpp"
#include "support/shapes.hpp"

using namespace sketch;
using sketch::test::expect_closed_manifold;

namespace {

Model model_of(const std::vector<std::vector<Vec2>>& outlines, InflateMethod m, double ic = 0.5, double sls = 2,
               const std::vector<Tool>& tools = {}) {
  test::SessionBuilder b;
  for (std::size_t k = 0; k < outlines.size(); ++k)
    b.stroke(outlines[k], Phase::silhouette, k < tools.size() ? tools[k] : Tool::pen);
  ModelParams p;
  p.method = m;
  p.inflate.ic = ic;
  p.inflate.sls_px = p.inflate.tec_px = sls;
  return build_model(b.session, p);
}

std::vector<Vec2> star(Vec2 c, double r_out, double r_in, int points) {
  std::vector<Vec2> corners;
  for (int k = 0; k < 2 * points; ++k) {
    const double a = M_PI * k / points, r = k % 2 ? r_in : r_out;
    corners.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return test::polyline(corners);
}

const std::vector<Vec2> kC = test::polyline({{200, 200}, {800, 200}, {800, 300}, {350, 300}, {350, 450}, {800, 450},
                                             {800, 550}, {200, 550}});
const std::vector<Vec2> kY = test::polyline({{470, 650}, {550, 650}, {550, 420}, {720, 200}, {660, 160}, {512, 350},
                                             {360, 160}, {300, 200}, {470, 420}});
// A hand: palm and five fingers.
const std::vector<Vec2> kHand = test::polyline({{380, 700}, {640, 700}, {660, 420}, {760, 330}, {730, 300}, {640, 370},
                                                {640, 150}, {600, 150}, {590, 350}, {570, 110}, {530, 110},
                                                {520, 340}, {500, 120}, {460, 120}, {460, 350}, {430, 170},
                                                {390, 170}, {400, 420}});

std::vector<Vec2> spiral() {
  // A thick spiral band: out along one arm, back along the other.
  std::vector<Vec2> out, back;
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.5 + 3.2 * M_PI * i / 400.0, r = 40 + 28 * t;
    out.push_back({512 + r * std::cos(t), 384 + r * std::sin(t)});
    back.push_back({512 + (r - 45) * std::cos(t), 384 + (r - 45) * std::sin(t)});
  }
  out.insert(out.end(), back.rbegin(), back.rend());
  return test::polyline(out);
}

}  // namespace

// No slivers: grid nodes the outline passes within 0.2 spacings of snap onto it, so no cut
// cell has two points closer than that. Without the snapping these outlines — straight
// edges along grid lines, corners on nodes — had angles of 0° to 0.3°; with it the least
// angle is 1.5°–7.4° at SLS 1–4 (the steep triangles between the rim, z = 0, and the first
// nodes of z = IC·√u, which rises vertically there). The bound leaves a third of that.
constexpr double kMinAngleDeg = 1.0;

TEST(InflateGeneral, AnyOutlineIsAClosedManifold) {
  const auto auto_ = InflateMethod::automatic;
  {
    Model m = model_of({kC}, auto_);
    EXPECT_EQ(m.method_used, InflateMethod::general);  // the sweep cannot mesh a "C"
    EXPECT_GT(expect_closed_manifold(m.mesh, 1, 0).min_angle_deg, kMinAngleDeg);
  }
  for (double sls : {1.0, 2.0, 4.0})
    for (const auto& shape : {kC, star({512, 384}, 300, 120, 5), kY, kHand, spiral()}) {
      Model m = model_of({shape}, auto_, 0.5, sls);
      EXPECT_EQ(m.method_used, InflateMethod::general);
      EXPECT_GT(expect_closed_manifold(m.mesh, 1, 0).min_angle_deg, kMinAngleDeg) << "SLS " << sls;
    }
}

TEST(InflateGeneral, HolesAndSeveralObjects) {
  // A ring: the inner outline drawn with the eraser end is a hole → genus 1.
  Model ring = model_of({test::circle({512, 384}, 250), test::circle({512, 384}, 110)}, InflateMethod::automatic, 0.5,
                        2, {Tool::pen, Tool::eraser});
  EXPECT_EQ(ring.method_used, InflateMethod::general);
  EXPECT_GT(expect_closed_manifold(ring.mesh, 1, 1).min_angle_deg, kMinAngleDeg);
  // Two blobs: two objects in one mesh.
  Model two = model_of({test::circle({280, 384}, 150), test::ellipse({750, 384}, 180, 120)}, InflateMethod::general);
  EXPECT_GT(expect_closed_manifold(two.mesh, 2, 0).min_angle_deg, kMinAngleDeg);
  // A ring with an island in its hole: 2 objects, genus 1 in total.
  Model island = model_of({test::circle({512, 384}, 300), test::circle({512, 384}, 180), test::circle({512, 384}, 80)},
                          InflateMethod::general, 0.5, 2, {Tool::pen, Tool::eraser, Tool::pen});
  EXPECT_GT(expect_closed_manifold(island.mesh, 2, 1).min_angle_deg, kMinAngleDeg);
}

// A disk with IC = 1 is still a sphere: −Δu = 4 has the solution u = r² − ρ², so z = √u.
// The grid (h = 1 px) has its rim on the polygon (inscribed, sagitta s = IRC²/8r) and a
// second-order u inside; √ amplifies u's error near the rim, where z is small, to about
// one grid step. Volume: the polygon's deficit 3·2s/r plus the rim band.
TEST(InflateGeneral, DiskWithIcOneIsStillASphere) {
  const double r = 200, s = 10.0 * 10.0 / (8 * r);
  Model m = model_of({test::circle({512, 384}, r)}, InflateMethod::general, 1.0, 1.0);
  expect_closed_manifold(m.mesh, 1, 0);
  const Vec3 c(512, 384, 0);
  double worst = 0;
  for (const Vec3& p : m.mesh.vertices) worst = std::max(worst, std::abs((p - c).norm() - r));
  EXPECT_LE(worst, 1.0);
  const double v = analyze(m.mesh).volume, v_true = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(v, v_true, v_true * (6 * s / r + 0.005));
}

// The multigrid-preconditioned solve converges in a handful of iterations whatever the
// size (CG with a Jacobi preconditioner needed ~800 at h = 1 px, with MIC(0) ~90).
TEST(InflateGeneral, SolverConvergesInAFewIterations) {
  test::SessionBuilder b;
  b.stroke(test::circle({512, 384}, 250));
  const Silhouette sil = extract_silhouette(b.session, {}, 10.0);
  for (double h : {1.0, 2.0, 4.0}) {
    InflateParams p;
    p.sls_px = h;
    GeneralReport rep;
    inflate_general(sil.loops, p, &rep);
    EXPECT_LE(rep.solver_iterations, 15u) << "h = " << h;
    EXPECT_LE(rep.relative_residual, p.solver_tolerance) << "h = " << h;
    EXPECT_GT(rep.relative_residual, 0.0) << "h = " << h;
  }
}

// The solve stops at a relative residual of 1e-5 (from a full-multigrid guess, with a
// single-precision preconditioner): every vertex of every gallery outline lies within
// 1e-4 px of the one a solve to 1e-12 gives — twice the largest difference measured
// (4.3e-5 px, the disk at SLS 2), and below float32's resolution across the canvas. The
// hand's slits between the fingers are where a coarse grid sees them least.
// The slits between the hand's fingers are thinner than the coarse levels' spacing: those
// levels cut them (the nodes on both sides out) rather than join the fingers, and the
// solve needs 8 iterations at SLS 1 and 7 at SLS 2, not the 11 and 9 of joined fingers
// (a disk: 4 and 3 either way).
TEST(InflateGeneral, ThinSlitsDoNotSlowTheSolve) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/hand.jsonl");
  const Silhouette sil = extract_silhouette(s, {}, 10.0);
  for (auto [sls, most] : {std::pair{1.0, 8u}, std::pair{2.0, 7u}}) {
    InflateParams p;
    p.ic = 0.6;
    p.sls_px = p.tec_px = sls;
    GeneralReport rep;
    inflate_general(sil.loops, p, &rep);
    EXPECT_LE(rep.solver_iterations, most) << "SLS " << sls;
    EXPECT_LE(rep.relative_residual, p.solver_tolerance) << "SLS " << sls;
  }
}

TEST(InflateGeneral, TheFastSolveIsTheConvergedOne) {
  for (const char* name : {"almond", "fish", "wall", "disk", "hand", "complex"}) {
    const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/" + name + ".jsonl");
    for (double sls : {1.0, 2.0}) {
      ModelParams p;
      p.method = InflateMethod::general;
      p.shading.enabled = false;
      p.inflate.sls_px = p.inflate.tec_px = sls;
      const Model fast = build_model(s, p);
      p.inflate.solver_tolerance = 1e-12;
      const Model exact = build_model(s, p);
      ASSERT_EQ(fast.mesh.triangles, exact.mesh.triangles) << name;
      ASSERT_EQ(fast.mesh.vertices.size(), exact.mesh.vertices.size()) << name;
      double worst = 0;
      for (std::size_t i = 0; i < fast.mesh.vertices.size(); ++i)
        worst = std::max(worst, (fast.mesh.vertices[i] - exact.mesh.vertices[i]).norm());
      EXPECT_LE(worst, 1e-4) << name << " at SLS " << sls;
    }
  }
}

// IC keeps its meaning: 0 is a flat slab of the given thickness.
TEST(InflateGeneral, IcZeroIsASlab) {
  test::SessionBuilder b;
  b.stroke(kC);
  ModelParams p;
  p.method = InflateMethod::general;
  p.inflate.ic = 0;
  p.inflate.thickness_px = 4;
  p.inflate.sls_px = 2;
  Model m = build_model(b.session, p);
  expect_closed_manifold(m.mesh, 1, 0);
  double zmax = 0;
  for (const Vec3& v : m.mesh.vertices) zmax = std::max(zmax, v[2]);
  EXPECT_NEAR(zmax, 2.0, 1e-9);
}

// On a monotone shape both methods agree in volume within the stated tolerance. The sweep
// gives each slab edge a section of its own half-length l, z = IC·√(l² − d²); the Poisson
// height equals that for a disk (ratio 1) and is √2 deeper for an infinite strip (−u'' = 4
// gives u = 2(l² − d²)), so any shape lies between: 1 ≤ V_general / V_sweep ≤ √2, less
// 2 % for the two discretizations. (The peanut measures 1.234.)
TEST(InflateGeneral, MonotonePeanutVolumeMatchesTheSweep) {
  const auto shape = test::peanut({512, 384}, 320, 160);
  Model sweep = model_of({shape}, InflateMethod::sweep, 0.6, 2);
  Model general = model_of({shape}, InflateMethod::general, 0.6, 2);
  const double vs = analyze(sweep.mesh).volume, vg = analyze(general.mesh).volume;
  EXPECT_GE(vg / vs, 0.98) << "sweep " << vs << ", general " << vg;
  EXPECT_LE(vg / vs, std::sqrt(2.0) * 1.02) << "sweep " << vs << ", general " << vg;
  // And auto is the general method, bit for bit.
  Model a = model_of({shape}, InflateMethod::automatic, 0.6, 2);
  EXPECT_EQ(a.method_used, InflateMethod::general);
  EXPECT_EQ(a.mesh.triangles, general.mesh.triangles);
}

TEST(InflateGeneral, ShadingWorksOnTheGeneralMesh) {
  test::SessionBuilder b;
  b.stroke(star({512, 384}, 300, 130, 5));
  for (int k = 0; k < 6; ++k) b.stroke(test::polyline({{380, 300 + 30.0 * k}, {650, 310 + 30.0 * k}}, false), Phase::shading);
  ModelParams p;
  p.inflate.sls_px = 2;
  Model m = build_model(b.session, p);
  EXPECT_EQ(m.method_used, InflateMethod::general);
  EXPECT_GT(m.shading.moved, 100u);
  expect_closed_manifold(m.mesh, 1, 0);
}

TEST(InflateGeneral, IsDeterministic) {
  Model a = model_of({kHand}, InflateMethod::general), b = model_of({kHand}, InflateMethod::general);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i) ASSERT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
}


// A build its caller stops (the viewer's outline preview when the pen lifts) ends with
// ModelCancelled at its next look — one asked before the start, one asked once the
// silhouette is known (before the inflation) — and a token never stopped changes nothing.
TEST(InflateGeneral, AStoppedBuildEndsWithModelCancelled) {
  test::SessionBuilder b;
  b.stroke(kHand);
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 4;
  std::stop_source before;
  before.request_stop();
  EXPECT_THROW(build_model(b.session, p, {}, before.get_token()), ModelCancelled);
  std::stop_source during;
  bool silhouette = false;
  EXPECT_THROW(build_model(b.session, p, [&](const Silhouette&) { silhouette = true, during.request_stop(); },
                           during.get_token()),
               ModelCancelled);
  EXPECT_TRUE(silhouette);
  std::stop_source never;
  const Model m = build_model(b.session, p, {}, never.get_token());
  EXPECT_EQ(m.mesh.triangles, build_model(b.session, p).mesh.triangles);
  // The inflation alone looks before its solve.
  PartShape part;
  part.region.loops = {Polygon(kHand.begin(), kHand.end())};
  EXPECT_THROW(inflate_parts({part}, {}, p.inflate, nullptr, before.get_token()), ModelCancelled);
}
