// Printing: the flattened back keeps the mesh closed and the relief as it was; the wall
// check finds a neck narrower than the minimum where it is, and nothing in a shape
// without one.
#include <gtest/gtest.h>

#include <cmath>

#include "sketch/model.hpp"
#include "sketch/print.hpp"
#include "sketch/trimesh.hpp"
#include "support/mesh_checks.hpp"
#include "support/shapes.hpp"

using namespace sketch;

namespace {

// Two disks of radius 120 px joined by a bar `neck` px wide (a dumbbell), centred at y 384.
Model dumbbell(double neck) {
  const double half = neck / 2;
  std::vector<Vec2> corners;
  // The outline: the left disk from where the bar's lower edge leaves it round to its upper
  // edge, the bar's top, the right disk likewise, the bar's bottom back.
  const double a = std::asin(half / 120);
  for (int i = 0; i <= 60; ++i) {
    const double t = a + (2 * M_PI - 2 * a) * i / 60;
    corners.push_back({300 + 120 * std::cos(t), 384 + 120 * std::sin(t)});
  }
  for (int i = 0; i <= 60; ++i) {
    const double t = a + (2 * M_PI - 2 * a) * i / 60;
    corners.push_back({724 - 120 * std::cos(t), 384 - 120 * std::sin(t)});
  }
  test::SessionBuilder b;
  b.stroke(test::polyline(corners));
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 2;
  return build_model(b.session, p);
}

}  // namespace

TEST(Print, FlattenedBackStandsClosedOnItsBase) {
  const Model m = dumbbell(60);
  const IndexedMesh flat = flatten_for_print(m.mesh, 5);
  test::expect_closed_manifold(flat, 1, 0);
  double lo = 1e9;
  for (std::size_t i = 0; i < flat.vertices.size(); ++i) {
    lo = std::min(lo, flat.vertices[i][2]);
    if (m.mesh.side[i] > 0) {
      EXPECT_EQ(flat.vertices[i], m.mesh.vertices[i]);  // the relief untouched
    }
  }
  EXPECT_DOUBLE_EQ(lo, -5);
  EXPECT_GT(analyze(flat).volume, 0);
}

// At 0.1 mm a pixel a 30-px neck is 3 mm wide: a 2 mm minimum passes, 4 mm does not, and
// the narrowest place is on the neck's middle line (y 384 on the canvas: 38.4 mm with y
// up), its width 3 mm to within the pixel and the mesh's rim (SLS 2: 0.2 mm a side).
TEST(Print, WallCheckFindsTheNeck) {
  const Model m = dumbbell(30);
  const double mm = 0.1;
  IndexedMesh scaled = m.mesh;
  for (Vec3& v : scaled.vertices) v *= mm;
  const CanvasSize canvas;
  const WallCheck pass = check_walls(scaled, mm, canvas, 2.0);
  EXPECT_TRUE(pass.ok) << pass.describe();
  const WallCheck fail = check_walls(scaled, mm, canvas, 4.0);
  ASSERT_FALSE(fail.ok);
  EXPECT_NEAR(fail.thinnest_mm, 3.0, 0.5) << fail.describe();
  EXPECT_NEAR(fail.y_mm, (canvas.height - 384) * mm, 0.3) << fail.describe();
  // Anywhere along the bar: between the disks, x from 300 + √(120² − 15²) to 724 − that.
  const double reach = std::sqrt(120.0 * 120 - 15 * 15);
  EXPECT_GE(fail.x_mm, (300 + reach) * mm - 0.2) << fail.describe();
  EXPECT_LE(fail.x_mm, (724 - reach) * mm + 0.2) << fail.describe();
  EXPECT_NE(fail.describe().find("narrower than 4 mm"), std::string::npos) << fail.describe();
}
