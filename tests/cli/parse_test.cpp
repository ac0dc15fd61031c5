// The parameters' text forms (sketch/cli/parse.hpp) and the model options they make.
#include "sketch/cli/parse.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "sketch/cli/model_options.hpp"

using namespace sketch;
using namespace sketch::cli;

TEST(Parse, BrushNames) {
  EXPECT_DOUBLE_EQ(parse_brush("small").radius_px, kBrushSmall);
  EXPECT_DOUBLE_EQ(parse_brush("large").radius_px, kBrushLarge);
  EXPECT_DOUBLE_EQ(parse_brush("2.5").radius_px, 2.5);
  EXPECT_THROW(parse_brush("huge"), std::invalid_argument);
  EXPECT_THROW(parse_brush("-1"), std::invalid_argument);
  EXPECT_THROW(parse_brush("513"), std::invalid_argument);
}

TEST(Parse, Light) {
  EXPECT_THROW(parse_light("1,2"), std::invalid_argument);
  EXPECT_THROW(parse_light("1,2,-1"), std::invalid_argument);
  EXPECT_THROW(parse_light("1,2,3,4"), std::invalid_argument);
  EXPECT_THROW(parse_light("nan,0,1"), std::invalid_argument);
  const Light l = parse_light("0.5,-1,2");
  EXPECT_DOUBLE_EQ(l.x, 0.5);
  EXPECT_DOUBLE_EQ(l.y, -1);
  EXPECT_DOUBLE_EQ(l.z, 2);
}

TEST(Parse, CanvasSize) {
  const CanvasSize c = parse_canvas_size("1920x1080");
  EXPECT_EQ(c.width, 1920);
  EXPECT_EQ(c.height, 1080);
  EXPECT_EQ(parse_canvas_size("8X8").width, 8);
  for (const char* bad : {"1024", "7x768", "1024x16385", "axb", "1024x768x2", ""})
    EXPECT_THROW(parse_canvas_size(bad), std::invalid_argument) << bad;
}

TEST(Parse, PrecisionAndMethod) {
  EXPECT_EQ(parse_precision("f32"), Precision::f32);
  EXPECT_EQ(parse_precision("f64"), Precision::f64);
  EXPECT_THROW(parse_precision("f16"), std::invalid_argument);
  EXPECT_EQ(parse_inflate_method("auto"), InflateMethod::automatic);
  EXPECT_EQ(parse_inflate_method("sweep"), InflateMethod::sweep);
  EXPECT_EQ(parse_inflate_method("general"), InflateMethod::general);
  EXPECT_THROW(parse_inflate_method("magic"), std::invalid_argument);
}

// The options' defaults are the library's (ModelParams), so every front end models a
// drawing the same way.
TEST(ModelOptions, DefaultsAreTheLibrarys) {
  const ModelParams lib;
  const ModelParams p = model_params(ModelOptions{});
  EXPECT_EQ(p.canvas.width, lib.canvas.width);
  EXPECT_EQ(p.canvas.height, lib.canvas.height);
  EXPECT_DOUBLE_EQ(p.silhouette.irc_px, lib.silhouette.irc_px);
  EXPECT_EQ(p.silhouette.inner_holes, lib.silhouette.inner_holes);
  EXPECT_EQ(p.inflate, lib.inflate);
  EXPECT_DOUBLE_EQ(p.shading.brush.radius_px, lib.shading.brush.radius_px);
  EXPECT_EQ(p.shading.sfs.light, lib.shading.sfs.light);
  EXPECT_EQ(p.shading.sfs.iterations, lib.shading.sfs.iterations);
  EXPECT_DOUBLE_EQ(p.shading.apply.depth_px, lib.shading.apply.depth_px);
}

TEST(ModelOptions, BadValuesNameTheirOption) {
  ModelOptions o;
  o.inner = "sideways";
  EXPECT_THROW(model_params(o), std::invalid_argument);
  o = {};
  o.depth = -1;
  try {
    model_params(o);
    FAIL() << "a negative depth was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--depth"), std::string::npos) << e.what();
  }
}
