#include "sketch/shading/heightfield.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sketch/model.hpp"
#include "sketch/shading/sfs.hpp"
#include "sketch/trimesh.hpp"
#include "support/shapes.hpp"

using namespace sketch;

namespace {

Model disk_model(const std::vector<std::vector<Vec2>>& shading, ApplyParams apply = {}, double ic = 0.8) {
  test::SessionBuilder b;
  b.stroke(test::circle({512, 384}, 200));
  for (const auto& s : shading) b.stroke(s, Phase::shading, Tool::pen, 1.0);
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 2;
  p.inflate.ic = ic;
  p.shading.apply = apply;
  return build_model(b.session, p);
}

std::vector<Vec2> hline(double y, double x0, double x1) { return test::polyline({{x0, y}, {x1, y}}, false, 1.0); }

}  // namespace

TEST(HeightField, BlankPaperIsZeroInkIsOne) {
  Image canvas(200, 100, 1.0f);
  SfsParams sfs;
  EXPECT_EQ(height_field(canvas, sfs).pixels, std::vector<float>(200 * 100, 0.0f));
  for (int x = 50; x < 150; ++x)
    for (int y = 45; y < 55; ++y) canvas.at(x, y) = 0.0f;
  Image h = height_field(canvas, sfs);
  float lo = 1, hi = 0;
  for (float v : h.pixels) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_EQ(lo, 0.0f);
  EXPECT_EQ(hi, 1.0f);
  EXPECT_GT(h.at(100, 50), 0.5f);   // the ink responds
  EXPECT_LT(h.at(100, 10), 0.05f);  // paper far from it does not
}

// The height field is solved over the ink's window only (its box, one pixel left and up,
// the sweeps' reach right and down): it equals the whole canvas's solve — Z of the canvas
// less blank paper's Z, signed so ink responds positively, over its peak — computed here
// from tsai_shah on the whole canvas. Ink in the middle, touching each edge of the canvas
// and a corner; both precisions, a frontal and two oblique lights, 1 to 20 sweeps.
TEST(HeightField, TheInksWindowIsTheWholeCanvasSolve) {
  const int W = 160, H = 90;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ink(0.0f, 0.9f);
  const int boxes[][4] = {{40, 30, 90, 60}, {0, 20, 30, 50}, {60, 0, 100, 15}, {130, 40, 159, 70}, {50, 70, 80, 89},
                          {0, 0, 10, 10}, {150, 80, 159, 89}};
  for (const auto& b : boxes)
    for (Precision precision : {Precision::f32, Precision::f64})
      for (const Light light : {Light{0, 0, 1}, Light{0.3, -0.2, 0.93}, Light{-0.6, 0.5, 0.4}})
        for (int iterations : {1, 2, 20}) {
          SCOPED_TRACE(testing::Message() << "box " << b[0] << "," << b[1] << " sweeps " << iterations);
          Image canvas(W, H, 1.0f);
          for (int y = b[1]; y <= b[3]; ++y)
            for (int x = b[0]; x <= b[2]; ++x) canvas.at(x, y) = ink(rng);
          SfsParams sfs;
          sfs.precision = precision, sfs.light = light, sfs.iterations = iterations;
          const Image z = tsai_shah(canvas, sfs), blank = tsai_shah(Image(W, H, 1.0f), sfs);
          double sum = 0;
          for (std::size_t i = 0; i < z.pixels.size(); ++i)
            if (canvas.pixels[i] < 1.0f) sum += double(z.pixels[i]) - blank.pixels[i];
          const double sign = sum < 0 ? -1 : 1;
          double peak = 0;
          for (std::size_t i = 0; i < z.pixels.size(); ++i) peak = std::max(peak, sign * (double(z.pixels[i]) - blank.pixels[i]));
          const Image h = height_field(canvas, sfs);
          double worst = 0;
          for (std::size_t i = 0; i < z.pixels.size(); ++i) {
            const double want = peak > 0 ? std::clamp(sign * (double(z.pixels[i]) - blank.pixels[i]) / peak, 0.0, 1.0) : 0.0;
            worst = std::max(worst, std::abs(want - double(h.pixels[i])));
          }
          EXPECT_LE(worst, 1e-6);
        }
  Image bad(W, H, 1.0f);
  bad.at(3, 3) = std::nanf("");  // far from any ink: still refused
  EXPECT_THROW(height_field(bad, SfsParams{}), SfsError);
}

// Blank paper's depth, made from one row (every sweep of a uniform image is uniform), is
// the solve of the whole canvas, bit for bit: both precisions, lights oblique and frontal
// (the nudged one), one to many sweeps, odd canvas sizes.
TEST(HeightField, BlankPaperDepthIsTheWholeCanvasSolve) {
  for (Precision precision : {Precision::f32, Precision::f64})
    for (const Light light : {Light{0, 0, 1}, Light{0.3, -0.2, 0.93}, Light{-0.6, 0.5, 0.4}})
      for (int iterations : {1, 2, 7, 40}) {
        SfsParams sfs;
        sfs.precision = precision, sfs.light = light, sfs.iterations = iterations;
        const CanvasSize c{131, 45};
        const Image full = SfsSolver{}.solve(Image(c.width, c.height, 1.0f), sfs);
        const auto blank = blank_depth(c, sfs);
        ASSERT_EQ(blank->width, c.width);
        ASSERT_EQ(blank->height, c.height);
        EXPECT_EQ(blank->pixels, full.pixels) << "precision " << int(precision) << ", light " << light.x << ","
                                              << light.y << "," << light.z << ", " << iterations << " sweeps";
        EXPECT_NE(full.pixels[0], 0.0f);  // the sweeps moved it
      }
}

TEST(HeightField, DistanceTransformIsEuclidean) {
  Image mask(41, 41, 0.0f);
  for (int y = 10; y <= 30; ++y)
    for (int x = 10; x <= 30; ++x) mask.at(x, y) = 1.0f;
  Image d = distance_to_outside(mask);
  EXPECT_FLOAT_EQ(d.at(20, 20), 11.0f);  // 11 px to column 9 or 31
  EXPECT_FLOAT_EQ(d.at(10, 20), 1.0f);
  EXPECT_FLOAT_EQ(d.at(5, 5), 0.0f);
  EXPECT_NEAR(d.at(12, 12), 3.0f, 1e-6);
  // The canvas border counts as outside.
  Image full(10, 10, 1.0f);
  EXPECT_FLOAT_EQ(distance_to_outside(full).at(0, 5), 1.0f);
}

// Against the definition (the nearest outside pixel, or the canvas's edge one pixel
// beyond it, by brute force) on random blobs, some touching the canvas's edges: the
// transform works on the blobs' bounding box only, and must give the same numbers.
TEST(HeightField, DistanceTransformEqualsBruteForce) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const int W = 30 + static_cast<int>(rng() % 20), H = 20 + static_cast<int>(rng() % 20);
    Image mask(W, H, 0.0f);
    const int cx = static_cast<int>(rng() % W), cy = static_cast<int>(rng() % H);
    const double r = 3 + rng() % 12;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (std::hypot(x - cx, 0.7 * (y - cy)) < r && rng() % 9) mask.at(x, y) = 1.0f;
    const Image d = distance_to_outside(mask);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        double best = std::min({x + 1.0, y + 1.0, double(W - x), double(H - y)});  // the edge
        for (int v = 0; v < H; ++v)
          for (int u = 0; u < W; ++u)
            if (mask.at(u, v) <= 0.5f) best = std::min(best, std::hypot(u - x, v - y));
        if (mask.at(x, y) <= 0.5f) best = 0;
        ASSERT_NEAR(d.at(x, y), best, 1e-5 * best) << "trial " << trial << " at " << x << "," << y;
      }
  }
}

// Eq. 3.4 on a constant height field h = 1: the mean of the 3×3 neighbourhood is 1, so
// each front vertex (beyond the fade) moves by exactly D; back and rim stay.
TEST(HeightField, ConstantFieldMovesFrontVerticesByExactlyD) {
  test::SessionBuilder b;
  b.stroke(test::circle({512, 384}, 150));
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 3;
  p.inflate.ic = 1.0;
  p.shading.enabled = false;
  const Model m = build_model(b.session, p);
  const Image h(1024, 768, 1.0f);
  const Image mask = silhouette_mask(m.loops, p.canvas);
  const Image dist = distance_to_outside(mask);
  for (bool emboss : {true, false}) {
    IndexedMesh mesh = m.mesh;
    ApplyParams ap;
    ap.depth_px = 4;
    ap.emboss = emboss;
    ap.fade_px = 6;
    ApplyReport rep = apply_height_field(mesh, h, dist, p.canvas, ap);
    EXPECT_GT(rep.moved, 1000u);
    std::size_t exact = 0;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const double dz = mesh.vertices[i][2] - m.mesh.vertices[i][2];
      if (m.mesh.side[i] <= 0) {
        ASSERT_EQ(dz, 0.0) << "back or rim vertex moved";
        continue;
      }
      const int fx = static_cast<int>(std::floor(mesh.vertices[i][0]));
      const int fy = static_cast<int>(std::floor(768 - mesh.vertices[i][1]));
      if (dist.at(fx, fy) >= ap.fade_px && m.mesh.vertices[i][2] > 40) {
        ASSERT_NEAR(dz, emboss ? 4.0 : -4.0, 1e-12);
        ++exact;
      }
    }
    EXPECT_GT(exact, 1000u);
    EXPECT_TRUE(analyze(mesh).closed_manifold());
  }
}

TEST(HeightField, ShadingOutsideTheSilhouetteChangesNothing) {
  const Model plain = disk_model({});
  const Model outside = disk_model({hline(100, 50, 900), hline(700, 50, 900), test::circle({80, 80}, 40)});
  EXPECT_GT(outside.shading_strokes, 0u);
  ASSERT_EQ(plain.mesh.vertices.size(), outside.mesh.vertices.size());
  for (std::size_t i = 0; i < plain.mesh.vertices.size(); ++i)
    ASSERT_EQ(plain.mesh.vertices[i], outside.mesh.vertices[i]);
}

TEST(HeightField, ShadedMeshStaysClosedAndNeverFlips) {
  std::vector<std::vector<Vec2>> grooves;
  for (int k = 0; k < 8; ++k) grooves.push_back(hline(260 + 30 * k, 330, 700));
  for (Displace d : {Displace::z, Displace::normal})
    for (bool emboss : {false, true}) {
      ApplyParams ap;
      ap.depth_px = 8;
      ap.displace = d;
      ap.emboss = emboss;
      ap.both_sides = d == Displace::normal;
      const Model plain = disk_model({}, ap);
      const Model shaded = disk_model(grooves, ap);
      EXPECT_GT(shaded.shading.moved, 1000u);
      MeshReport r = analyze(shaded.mesh);
      EXPECT_TRUE(r.closed_manifold());
      EXPECT_EQ(r.euler, 2);
      EXPECT_GT(r.volume, 0);
      if (emboss) {
        EXPECT_GT(r.volume, analyze(plain.mesh).volume);
      } else {
        EXPECT_LT(r.volume, analyze(plain.mesh).volume);  // grooves remove volume
      }
      // No triangle turned over. Both halves are graphs over the silhouette plane, so a
      // flip is a change of sign of the triangle's area projected on it (its normal's z).
      std::size_t flipped = 0;
      for (std::size_t f = 0; f < shaded.mesh.triangles.size(); ++f) {
        auto normal_z = [&](const IndexedMesh& m) {
          const auto& t = m.triangles[f];
          return OpenMesh::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]])[2];
        };
        flipped += normal_z(plain.mesh) * normal_z(shaded.mesh) <= 0;
      }
      EXPECT_EQ(flipped, 0u) << (d == Displace::z ? "z" : "normal") << (emboss ? " emboss" : " carve");
      // The rim seam did not move.
      for (std::size_t i = 0; i < plain.mesh.vertices.size(); ++i)
        if (plain.mesh.on_rim[i]) {
          ASSERT_EQ(plain.mesh.vertices[i], shaded.mesh.vertices[i]);
        }
      EXPECT_NO_THROW(to_trimesh(shaded.mesh));
    }
}

TEST(HeightField, MaskIsTheSilhouetteArea) {
  test::SessionBuilder b;
  b.stroke(test::circle({512, 384}, 200));
  Silhouette s = extract_silhouette(b.session, {}, 10);
  Image mask = silhouette_mask(s.loops, {});
  double area = 0;
  for (float v : mask.pixels) area += v;
  EXPECT_NEAR(area, std::abs(signed_area(s.loops[0])), 2 * M_PI * 200 * 0.5);
}

// A window's mask is the whole canvas's mask over the window, pixel for pixel: windows
// inside the drawing, across its outline, over a hole, reaching past the canvas's edges,
// wholly off the canvas (empty) and the canvas itself.
TEST(HeightField, AWindowsMaskIsTheWholeMasksCrop) {
  const CanvasSize c{300, 200};
  test::SessionBuilder b(c);
  b.stroke(test::circle({150, 100}, 80)).stroke(test::circle({150, 100}, 25)).stroke(test::circle({260, 40}, 30));
  const Silhouette s = extract_silhouette(b.session, c, 10);
  ASSERT_GE(s.parts.size(), 2u);
  const Image full = silhouette_mask(s.parts, c);
  const PixelBox windows[] = {{100, 60, 200, 140}, {60, 10, 120, 70},  {125, 75, 175, 125}, {-20, -30, 90, 50},
                              {250, 150, 340, 260}, {320, 0, 400, 10}, {0, 0, 299, 199}};
  for (const PixelBox& w : windows) {
    SCOPED_TRACE(testing::Message() << "window " << w.x0 << "," << w.y0 << " to " << w.x1 << "," << w.y1);
    const Image m = silhouette_mask(s.parts, c, w);
    const int x0 = std::max(w.x0, 0), y0 = std::max(w.y0, 0);
    const int x1 = std::min(w.x1, c.width - 1), y1 = std::min(w.y1, c.height - 1);
    if (x1 < x0 || y1 < y0) {
      EXPECT_TRUE(m.pixels.empty());
      continue;
    }
    ASSERT_EQ(m.width, x1 - x0 + 1);
    ASSERT_EQ(m.height, y1 - y0 + 1);
    double inside = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        ASSERT_EQ(m.at(x - x0, y - y0), full.at(x, y)) << x << "," << y;
        inside += m.at(x - x0, y - y0);
      }
    if (w.x0 == 100) {
      EXPECT_GT(inside, 0.0);  // the window sees the drawing, not only paper
    }
  }
}

// The field held over its window is height_field's, bit for bit, everywhere on the canvas
// (0 beyond the window), whether the box it is given is the ink's own or larger, and only
// that box is read: a NaN beyond it is not seen, one inside it is refused.
TEST(HeightField, TheFieldsWindowIsTheWholeField) {
  const int W = 160, H = 90;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> ink(0.0f, 0.9f);
  const int boxes[][4] = {{40, 30, 90, 60}, {0, 20, 30, 50}, {130, 40, 159, 89}, {0, 0, 10, 10}};
  for (const auto& b : boxes)
    for (int iterations : {1, 2, 9}) {
      SCOPED_TRACE(testing::Message() << "box " << b[0] << "," << b[1] << " sweeps " << iterations);
      Image canvas(W, H, 1.0f);
      for (int y = b[1]; y <= b[3]; ++y)
        for (int x = b[0]; x <= b[2]; ++x) canvas.at(x, y) = ink(rng);
      SfsParams sfs;
      sfs.light = {0.3, -0.2, 0.93}, sfs.iterations = iterations;
      const Image full = height_field(canvas, sfs);
      for (const PixelBox given : {PixelBox{b[0], b[1], b[2], b[3]}, PixelBox{b[0] - 7, b[1] - 3, b[2] + 20, b[3] + 30}}) {
        const FieldWindow f = height_field_window(canvas, sfs, given);
        ASSERT_FALSE(f.h.pixels.empty());
        const ImageView v = f.view();
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) ASSERT_EQ(v.at(x, y), full.at(x, y)) << x << "," << y;
        EXPECT_EQ(f.whole({W, H}).pixels, full.pixels);
        EXPECT_LE(std::size_t(f.h.width) * f.h.height, std::size_t(b[2] - b[0] + 2 + iterations) * (b[3] - b[1] + 2 + iterations));
      }
      Image poisoned = canvas;
      const int px = b[0] > 20 ? 5 : W - 5, py = b[1] > 20 ? 5 : H - 3;
      poisoned.at(px, py) = std::nanf("");
      EXPECT_EQ(height_field_window(poisoned, sfs, {b[0], b[1], b[2], b[3]}).whole({W, H}).pixels, full.pixels);
      EXPECT_THROW(height_field_window(poisoned, sfs, {0, 0, W - 1, H - 1}), SfsError);
    }
  EXPECT_TRUE(height_field_window(Image(W, H, 1.0f), SfsParams{}, {0, 0, W - 1, H - 1}).h.pixels.empty());
}

// build_model holds the field and the rim's distance over the window the ink reaches; its
// shaded mesh is the one the whole canvas's images give (the mask, its distance transform
// and height_field on the whole canvas, then apply_height_field), vertex for vertex —
// with ink up to the outline, where the fade reads the distance, and fades of 0, 6 and
// 40 px, the last reaching far beyond the ink.
TEST(HeightField, TheInksWindowShadesAsTheWholeCanvas) {
  std::vector<std::vector<Vec2>> strokes = {hline(384, 300, 730), test::circle({512, 250}, 60),
                                            test::polyline({{330, 300}, {420, 500}}, false, 1.0)};
  for (double fade : {0.0, 6.0, 40.0})
    for (Displace d : {Displace::z, Displace::normal}) {
      SCOPED_TRACE(testing::Message() << "fade " << fade << (d == Displace::z ? " along z" : " along the normal"));
      ApplyParams ap;
      ap.fade_px = fade, ap.depth_px = 5, ap.displace = d;
      const Model shaded = disk_model(strokes, ap);
      test::SessionBuilder b;
      b.stroke(test::circle({512, 384}, 200));
      for (const auto& s : strokes) b.stroke(s, Phase::shading, Tool::pen, 1.0);
      ModelParams p;
      p.inflate.sls_px = p.inflate.tec_px = 2;
      p.inflate.ic = 0.8;
      p.shading.apply = ap;
      ModelParams plain_params = p;
      plain_params.shading.enabled = false;
      IndexedMesh mesh = build_model(b.session, plain_params).mesh;
      Image canvas = shading_canvas(shading_strokes(b.session, p.canvas), p.canvas, p.shading.brush);
      const Image mask = silhouette_mask(shaded.parts, p.canvas);
      for (std::size_t i = 0; i < mask.pixels.size(); ++i)
        if (mask.pixels[i] < 0.5f) canvas.pixels[i] = 1.0f;
      const Image h = height_field(canvas, p.shading.sfs);
      const ApplyReport rep = apply_height_field(mesh, h, distance_to_outside(mask), p.canvas, ap);
      EXPECT_EQ(shaded.height_field.pixels, h.pixels);
      EXPECT_EQ(shaded.canvas.pixels, canvas.pixels);
      EXPECT_GT(rep.moved, 500u);
      EXPECT_EQ(shaded.shading.moved, rep.moved);
      EXPECT_EQ(shaded.shading.limited, rep.limited);
      ASSERT_EQ(shaded.mesh.vertices.size(), mesh.vertices.size());
      for (std::size_t i = 0; i < mesh.vertices.size(); ++i) ASSERT_EQ(shaded.mesh.vertices[i], mesh.vertices[i]) << i;
    }
}
