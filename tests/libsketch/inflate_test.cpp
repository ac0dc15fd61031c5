#include "sketch/inflate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sketch/model.hpp"
#include "sketch/trimesh.hpp"
#include "support/mesh_checks.hpp"
#include "support/shapes.hpp"

using namespace sketch;
using ::testing::HasSubstr;

namespace {

Model model_of(const std::vector<std::vector<Vec2>>& strokes, double ic, double sls = 1,
               double tec = 1, double irc = 10) {
  test::SessionBuilder b;
  for (const auto& s : strokes) b.stroke(s);
  ModelParams p;
  p.method = InflateMethod::sweep;  // these tests are about the thesis's sweep method
  p.silhouette.irc_px = irc;
  p.inflate.sls_px = sls;
  p.inflate.tec_px = tec;
  p.inflate.ic = ic;
  return build_model(b.session, p);
}

std::string model_error(const std::vector<std::vector<Vec2>>& strokes, double ic = 0.2) {
  try {
    model_of(strokes, ic);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

// Closed manifold (see support/mesh_checks.hpp), and a sweep mesh has no numerically
// flat sliver either: its smallest angle is positive.
void expect_closed_manifold(const IndexedMesh& mesh, std::size_t parts = 1) {
  EXPECT_GT(test::expect_closed_manifold(mesh, parts).min_angle_deg, 0.0);
}

}  // namespace

// A disk of radius r with IC = 1 is a sphere. Error budget: the resampled polygon is
// inscribed in the circle with edges ≈ IRC long, so its edges sag inward by at most
// s = IRC²/(8r) (0.0625 px at r = 200); a slab edge's half-length and midpoint are each off
// by at most s, which moves a vertex radius by at most 2s. Vertices of the mesh lie on the
// inflated surface, so the facets sag inward by less than h²/(8r) with h the longest edge.
TEST(InflateSweep, DiskWithIcOneIsASphere) {
  const double r = 200, irc = 10;
  Model m = model_of({test::circle({512, 384}, r)}, 1.0, 1, 1, irc);
  expect_closed_manifold(m.mesh);
  const Vec3 c(512, 384, 0);
  const double s = irc * irc / (8 * r);
  double worst = 0;
  for (const Vec3& p : m.mesh.vertices) worst = std::max(worst, std::abs((p - c).norm() - r));
  EXPECT_LE(worst, 2 * s);

  // Volume and area of the inscribed polyhedron fall short of the sphere's by at most
  // 3·(2s/r) and 2·(2s/r) from the radius deficit, plus the facet sag (< 0.1 % here with
  // h ≈ 20 px at the rim, where the arcs are steep): 0.5 % and 0.4 % bounds.
  MeshReport rep = analyze(m.mesh);
  const double v_true = 4.0 / 3.0 * M_PI * r * r * r, a_true = 4 * M_PI * r * r;
  EXPECT_LT(rep.volume, v_true);
  EXPECT_GT(rep.volume, v_true * (1 - (6 * s / r + 0.001)));
  EXPECT_LT(rep.area, a_true);
  EXPECT_GT(rep.area, a_true * (1 - (4 * s / r + 0.001)));
}

// An ellipse with semi-axes a > b and IC = c inflates to the ellipsoid (a, b, c·b): slab
// edges run along the minor axis, each elevated to an arc of height c times its half-length.
TEST(InflateSweep, EllipseGivesTheEllipsoid) {
  const double a = 300, b = 150, c = 0.6, irc = 10;
  Model m = model_of({test::ellipse({512, 384}, a, b)}, c, 1, 1, irc);
  EXPECT_EQ(m.axis, SweepAxis::x);
  expect_closed_manifold(m.mesh);
  const double v_true = 4.0 / 3.0 * M_PI * a * b * (c * b);
  const double s = irc * irc / (8 * b);  // worst sag where the curvature radius is smallest
  const double v = analyze(m.mesh).volume;
  EXPECT_LT(v, v_true);
  EXPECT_GT(v, v_true * (1 - (6 * s / b + 0.001)));
  double zmax = 0;
  for (const Vec3& p : m.mesh.vertices) zmax = std::max(zmax, p[2]);
  EXPECT_NEAR(zmax, c * b, c * 2 * s + 0.01);
}

TEST(InflateSweep, ClosedManifoldForMonotoneShapes) {
  expect_closed_manifold(model_of({test::peanut({512, 384}, 320, 160)}, 0.2).mesh);
  expect_closed_manifold(model_of({test::peanut({512, 384}, 320, 160)}, 0.7, 4, 4).mesh);
  // A rectangle drawn exactly along the sweep lines: its flat ends become planar caps.
  expect_closed_manifold(
      model_of({test::polyline({{200, 200}, {800, 200}, {800, 500}, {200, 500}})}, 1.0).mesh);
  // A triangle and a tall ellipse (sweep along y).
  expect_closed_manifold(model_of({test::polyline({{300, 600}, {700, 620}, {480, 150}})}, 0.4).mesh);
  expect_closed_manifold(model_of({test::ellipse({512, 384}, 90, 300)}, 0.5, 2, 3).mesh);
  // Tiny silhouettes: fewer lines than points.
  expect_closed_manifold(model_of({test::circle({512, 384}, 12)}, 1.0, 1, 1, 2).mesh);
}

TEST(InflateSweep, ZeroIcMakesASlabOfTheGivenThickness) {
  test::SessionBuilder bld;
  bld.stroke(test::ellipse({512, 384}, 300, 200));
  ModelParams p;
  p.inflate.ic = 0;
  p.inflate.thickness_px = 2;
  Model m = build_model(bld.session, p);
  expect_closed_manifold(m.mesh);
  double zmax = 0, zmin = 0;
  for (const Vec3& v : m.mesh.vertices) zmax = std::max(zmax, v[2]), zmin = std::min(zmin, v[2]);
  EXPECT_DOUBLE_EQ(zmax, 1.0);
  EXPECT_DOUBLE_EQ(zmin, -1.0);
  // Volume ≈ area × thickness, less the rounded rim (a half-disk of radius t/2 instead of a
  // t × t/2 rectangle along the perimeter).
  const double area = M_PI * 300 * 200, t = 2, perim = 2 * M_PI * 250;
  EXPECT_NEAR(analyze(m.mesh).volume, area * t - perim * (t * t / 2 - M_PI * t * t / 8),
              0.01 * area * t);
}

TEST(InflateSweep, RimIsSharedByBothHalves) {
  Model m = model_of({test::circle({512, 384}, 100)}, 0.5, 2, 2);
  std::size_t rim = 0;
  for (std::size_t i = 0; i < m.mesh.vertices.size(); ++i) {
    if (m.mesh.on_rim[i]) {
      ++rim;
      EXPECT_EQ(m.mesh.vertices[i][2], 0.0);
    } else {
      EXPECT_NE(m.mesh.vertices[i][2], 0.0);
    }
  }
  EXPECT_GT(rim, 100u);
}

TEST(InflateSweep, FigureEightAlongTheAxisSplitsIntoTwoClosedParts) {
  // A lemniscate-like outline crossing itself once at the centre (thesis Fig. 4.6).
  auto eight = test::dense_curve(
      [](double t) {
        double th = 2 * M_PI * t;
        return Vec2{512 + 300 * std::sin(th), 384 + 120 * std::sin(2 * th)};
      },
      2000);
  Model m = model_of({eight}, 0.5);
  EXPECT_EQ(m.silhouette.crossings, 1u);
  expect_closed_manifold(m.mesh, 2);
}

TEST(InflateSweep, RefusesNonMonotoneOutlines) {
  // A "C": the vertical sweep lines through its opening cross it four times.
  auto c_shape = test::polyline({{200, 200}, {800, 200}, {800, 300}, {350, 300}, {350, 450},
                                 {800, 450}, {800, 550}, {200, 550}});
  EXPECT_THAT(model_error({c_shape}), HasSubstr("not monotone"));
  EXPECT_THAT(model_error({c_shape}), HasSubstr("crosses it 4 times"));
}

TEST(InflateSweep, RefusesOverlappingSelfCrossings) {
  // A curl: the outline loops back over itself, so the loops overlap.
  auto curl = test::dense_curve(
      [](double t) {
        double th = 2 * M_PI * t;
        double r = 150 + 100 * std::cos(th);
        return Vec2{512 + r * std::cos(2 * th), 384 + r * std::sin(2 * th)};
      },
      3000);
  EXPECT_THAT(model_error({curl}), HasSubstr("crosses itself at"));
}

TEST(InflateSweep, RefusesNestedOutlines) {
  // An outline inside another is a raised part (or a hole): the sweep makes neither.
  EXPECT_THAT(model_error({test::circle({512, 384}, 200), test::circle({512, 384}, 80)}),
              HasSubstr("raised part"));
}

TEST(InflateSweep, SeparateOutlinesBecomeSeparateParts) {
  Model m = model_of({test::circle({300, 384}, 120), test::circle({750, 384}, 120)}, 1.0, 2, 2);
  expect_closed_manifold(m.mesh, 2);
}

TEST(InflateSweep, OvershootAtTheClosingPointIsDropped) {
  // The pen runs 25 px past its starting point when closing the outline.
  auto pts = test::circle({512, 384}, 200);
  for (int i = 0; i < 50; ++i) pts.push_back(pts[i]);
  Model m = model_of({pts}, 0.5, 2, 2);
  expect_closed_manifold(m.mesh);
}

TEST(InflateSweep, JoinsAnOutlineDrawnInTwoStrokes) {
  auto pts = test::circle({512, 384}, 200);
  std::vector<Vec2> first(pts.begin(), pts.begin() + pts.size() / 2);
  std::vector<Vec2> second(pts.begin() + pts.size() / 2, pts.end());
  Model m = model_of({first, second}, 0.5, 2, 2);
  expect_closed_manifold(m.mesh);
  EXPECT_EQ(m.silhouette.strokes, 2u);
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].strokes, (std::vector<int>{1, 2}));
  ASSERT_EQ(m.strokes.size(), 2u);
  EXPECT_EQ(m.strokes[0].role, StrokeRole::joined);
  EXPECT_EQ(m.strokes[1].role, StrokeRole::joined);
}

TEST(InflateSweep, DegenerateInputGivesOneLineErrors) {
  EXPECT_THAT(model_error({}), HasSubstr("no silhouette stroke"));
  // A tap is a dot, ignored: nothing is left to inflate.
  EXPECT_THAT(model_error({{{100, 100}, {101, 101}}}), HasSubstr("nothing to inflate"));
  // An open line is a tube, which the sweep does not make (auto does: drawing_test).
  EXPECT_THAT(model_error({test::polyline({{100, 100}, {600, 100}}, false)}),
              HasSubstr("the sweep method models separate closed outlines only"));
  const double nan = std::nan("");
  EXPECT_THAT(model_error({{{100, 100}, {nan, 300}, {500, 100}}}), HasSubstr("non-finite"));
  for (const auto& msg : {model_error({}), model_error({{{1, 1}}})})
    EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(InflateSweep, RejectsBadParameters) {
  auto disk = test::circle({512, 384}, 100);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    EXPECT_THROW(model_of({disk}, 0.5, bad, 1), ModelError);
    EXPECT_THROW(model_of({disk}, 0.5, 1, bad), ModelError);
    EXPECT_THROW(model_of({disk}, 0.5, 1, 1, bad), ModelError);
  }
  EXPECT_THROW(model_of({disk}, -0.5), ModelError);
}

TEST(InflateSweep, IsDeterministic) {
  auto shape = test::peanut({512, 384}, 300, 150);
  Model a = model_of({shape}, 0.6, 2, 2), b = model_of({shape}, 0.6, 2, 2);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i)
    ASSERT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
}
