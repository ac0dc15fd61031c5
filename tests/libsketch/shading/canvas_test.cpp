#include "sketch/shading/canvas.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sketch;

namespace {
std::size_t inked(const Image& canvas) {
  std::size_t n = 0;
  for (float v : canvas.pixels) n += v < 1.0f;
  return n;
}
InkStroke line(Vec2 a, Vec2 b, double pressure, int samples = 2, bool eraser = false) {
  InkStroke s;
  for (int i = 0; i < samples; ++i) {
    s.points.push_back(a + (double(i) / (samples - 1)) * (b - a));
    s.pressure.push_back(pressure);
  }
  s.eraser = eraser;
  return s;
}
}  // namespace

// A stroke of length L with radius r inks the capsule around it: 2rL + πr² px. Pixel
// centres quantize the capsule's boundary; over its perimeter P = 2L + 2πr the count
// errs by well under P/2 px.
TEST(ShadingCanvas, StrokeCoverageIsTheCapsuleArea) {
  for (double r : {kBrushSmall, kBrushMedium, kBrushLarge, 10.0}) {
    const double L = 300;
    // Only two samples, 300 px apart: a fast stroke must still leave no gaps.
    Image c = shading_canvas({line({100.3, 200.7}, {100.3 + L * 0.8, 200.7 + L * 0.6}, 1.0)}, {1024, 768}, {r});
    const double area = 2 * r * L + M_PI * r * r, perimeter = 2 * L + 2 * M_PI * r;
    EXPECT_NEAR(static_cast<double>(inked(c)), area, perimeter / 2) << "r = " << r;
  }
}

TEST(ShadingCanvas, InkFollowsPressureAndDarkerWins) {
  Image c = shading_canvas({line({10, 10}, {100, 10}, 0.25), line({50, 5}, {50, 60}, 0.75)}, {128, 96}, {3});
  EXPECT_FLOAT_EQ(c.at(20, 10), 0.75f);  // 1 − 0.25
  EXPECT_FLOAT_EQ(c.at(50, 10), 0.25f);  // the crossing keeps the darker ink
  EXPECT_FLOAT_EQ(c.at(50, 40), 0.25f);
  EXPECT_FLOAT_EQ(c.at(100, 80), 1.0f);  // white paper
  // Pressure interpolates along a segment.
  InkStroke ramp;
  ramp.points = {{10, 50}, {110, 50}};
  ramp.pressure = {0.0, 1.0};
  Image r = shading_canvas({ramp}, {128, 96}, {2});
  EXPECT_NEAR(r.at(60, 50), 1 - 0.505, 0.02);
}

TEST(ShadingCanvas, EraserLiftsInk) {
  auto pen = line({10, 10}, {100, 10}, 1.0);
  auto eraser = line({40, 0}, {40, 30}, 1.0, 2, true);
  Image c = shading_canvas({pen, eraser}, {128, 96}, {3});
  EXPECT_FLOAT_EQ(c.at(40, 10), 1.0f);  // fully erased under the eraser
  EXPECT_FLOAT_EQ(c.at(80, 10), 0.0f);  // untouched ink elsewhere
  auto light = line({70, 0}, {70, 30}, 0.5, 2, true);
  Image d = shading_canvas({pen, light}, {128, 96}, {3});
  EXPECT_FLOAT_EQ(d.at(70, 10), 0.5f);  // a light eraser lifts half
}

TEST(ShadingCanvas, OffCanvasAndSinglePoints) {
  Image c = shading_canvas({line({-500, -500}, {-400, -400}, 1.0)}, {64, 48}, {3});
  EXPECT_EQ(inked(c), 0u);
  InkStroke dot;
  dot.points = {{20, 20}};
  dot.pressure = {1.0};
  EXPECT_NEAR(static_cast<double>(inked(shading_canvas({dot}, {64, 48}, {4}))), M_PI * 16, 8);
}
