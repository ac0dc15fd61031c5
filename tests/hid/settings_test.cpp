// The tablet settings (hid/settings.hpp): the file's errors name the line and the key,
// the pressure curve is xf86's Bézier, the worn-tip offset is libinput's, the area and
// rotation map points as the user sees the tablet.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hid/settings.hpp"
#include "hid/strokes.hpp"
#include "support/process.hpp"

using namespace sketch;
using namespace sketch::hid;

namespace {

// What parse_settings says of `text`: its error, or "no error".
std::string error(const std::string& text) {
  try {
    parse_settings(text);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

}  // namespace

TEST(Settings, ParsesEveryKey) {
  const PenSettings s = parse_settings(R"({
    "comment": "my Deco 01",
    "pressure_curve": [0, 20, 80, 100],
    "tip_threshold": 0.05,
    "worn_tip_offset": false,
    "area": [0.1, 0.2, 0.9, 0.8],
    "rotation": 90,
    "left_handed": true,
    "monitor": "DP-1"
  })");
  EXPECT_EQ(s.pressure_curve, (std::array<double, 4>{0, 20, 80, 100}));
  EXPECT_DOUBLE_EQ(*s.tip_threshold, 0.05);
  EXPECT_FALSE(s.worn_tip_offset);
  EXPECT_EQ(s.area, (std::array<double, 4>{0.1, 0.2, 0.9, 0.8}));
  EXPECT_EQ(s.rotation, 90);
  EXPECT_TRUE(s.left_handed);
  EXPECT_EQ(s.monitor, "DP-1");
  EXPECT_EQ(parse_settings(settings_json(s)), s);  // what --list prints reads back
  EXPECT_EQ(parse_settings("{}"), PenSettings{});
}

TEST(Settings, ErrorsNameTheLineAndTheKey) {
  EXPECT_EQ(error("{\n  \"rotation\": 45\n}"), "line 2: rotation: must be 0, 90, 180 or 270 (degrees clockwise)");
  EXPECT_EQ(error("{\n\n  \"pressure_curve\": [0, 0, 100]\n}"), "line 3: pressure_curve: must be 4 numbers");
  EXPECT_EQ(error("{\"pressure_curve\": [0, 0, 100, 140]}"), "line 1: pressure_curve: 140 is outside 0..100");
  EXPECT_EQ(error("{\n \"area\": [0.5, 0, 0.4, 1]\n}"), "line 2: area: must be x0, y0, x1, y1 with x1 > x0 and y1 > y0");
  EXPECT_EQ(error("{\n\"tip_treshold\": 0.1\n}").rfind("line 2: tip_treshold: not a setting", 0), 0u);
  EXPECT_EQ(error("{\n \"left_handed\": true,\n \"rotation\": 90,\n}").rfind("line 4: not JSON", 0), 0u) << error("{\n \"left_handed\": true,\n \"rotation\": 90,\n}");
  EXPECT_EQ(error("[1, 2]"), "line 1: the settings must be a JSON object");
  EXPECT_EQ(error("{\n\"monitor\": 1\n}"), "line 2: monitor: must be the monitor's output name as xrandr lists it (\"DP-1\")");
  EXPECT_EQ(error("{\"monitor\": \"\"}"), "line 1: monitor: must be 1-63 printable characters (the output name, \"DP-1\")");
  EXPECT_EQ(error("{\"monitor\": \"DP\\n1\"}"), "line 1: monitor: must be 1-63 printable characters (the output name, \"DP-1\")");
  // A number too large for any type (fuzz_settings found that it escaped as an exception
  // of another kind; tests/fuzz/corpus/settings/number-overflow).
  EXPECT_EQ(error("{\"rotation\": 8e888888}").rfind("line 1: not JSON we can read: number overflow", 0), 0u)
      << error("{\"rotation\": 8e888888}");
  EXPECT_EQ(error("{\"rotation\": 4294967386}"), "line 1: rotation: must be 0, 90, 180 or 270 (degrees clockwise)");
}

// The linear curve is the identity (x(t) = y(t)); another curve agrees with the Bézier's
// own parametric form at every t (to the bisection's 1e-12 in t).
TEST(Settings, PressureCurveIsTheBezier) {
  for (double p = 0; p <= 1.0; p += 0.125) EXPECT_NEAR(apply_pressure_curve({0, 0, 100, 100}, p), p, 1e-9);
  const std::array<double, 4> c{10, 60, 40, 95};
  for (double t = 0; t <= 1.0; t += 0.1) {
    const double u = 1 - t;
    const double x = 3 * u * u * t * 0.10 + 3 * u * t * t * 0.40 + t * t * t;
    const double y = 3 * u * u * t * 0.60 + 3 * u * t * t * 0.95 + t * t * t;
    // dy/dx ≤ 6 on this curve, so an error of 1e-12 in t is far below 1e-9 in y.
    EXPECT_NEAR(apply_pressure_curve(c, x), y, 1e-9) << t;
  }
  EXPECT_EQ(apply_pressure_curve(c, -0.5), 0.0);
  EXPECT_EQ(apply_pressure_curve(c, 1.5), 1.0);
}

TEST(Settings, AreaAndRotation) {
  PenSettings s;
  s.area = {0.25, 0.5, 0.75, 1.0};
  Mapped m = map_point(s, 0.5, 0.75, 10, 20);
  EXPECT_DOUBLE_EQ(m.x, 0.5);
  EXPECT_DOUBLE_EQ(m.y, 0.5);
  EXPECT_FALSE(m.outside);
  m = map_point(s, 0.1, 0.75, 0, 0);
  EXPECT_TRUE(m.outside);
  EXPECT_DOUBLE_EQ(m.x, 0.0);
  s.area = {0, 0, 1, 1};
  // A point near the tablet's top-right corner (0.9, 0.1), tilted towards +x:
  // turned 90° clockwise, the tablet's right is the user's down.
  s.rotation = 90;
  m = map_point(s, 0.9, 0.1, 30, 0);
  EXPECT_DOUBLE_EQ(m.x, 0.9);
  EXPECT_DOUBLE_EQ(m.y, 0.9);
  EXPECT_DOUBLE_EQ(m.tilt_y, 30);
  s.rotation = 0, s.left_handed = true;  // 180: right is left, up is down
  m = map_point(s, 0.9, 0.1, 30, -10);
  EXPECT_NEAR(m.x, 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(m.y, 0.9);
  EXPECT_DOUBLE_EQ(m.tilt_x, -30);
  EXPECT_DOUBLE_EQ(m.tilt_y, 10);
  s.rotation = 90;  // 90 + 180 = 270
  m = map_point(s, 0.9, 0.1, 30, 0);
  EXPECT_DOUBLE_EQ(m.x, 0.1);
  EXPECT_NEAR(m.y, 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(m.tilt_y, -30);
}

// A worn tip reads 5 % while hovering: with the offset (the default) that is zero, a
// press of 52.5 % reads (0.525 − 0.05) / 0.95 = 50 %; without, it reads 52.5 %. A tip
// threshold of 10 % keeps a stroke from beginning until the pressure passes it.
TEST(Settings, WornTipOffsetAndThreshold) {
  PenRanges r;
  r.x_max = 1000, r.y_max = 1000, r.pressure_max = 1000;
  auto run = [&](const PenSettings& s, std::vector<std::pair<bool, int>> frames) {
    StrokeSegmenter seg(1, r);
    seg.set_settings(s);
    std::vector<TabletEvent> out;
    std::int64_t t = 0;
    for (auto [tip, p] : frames) {
      PenFrame f;
      f.in_range = true, f.tip = tip, f.x = 500, f.y = 500, f.pressure = p;
      seg.feed(f, t += 1000, out);
    }
    std::vector<double> pressures;
    for (const auto& e : out)
      if (const auto* smp = std::get_if<Sample>(&e)) pressures.push_back(smp->stroke ? smp->pressure : -1);
    return pressures;
  };
  PenSettings on;
  auto p = run(on, {{false, 50}, {false, 50}, {true, 525}, {true, 1000}});
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], -1);
  EXPECT_NEAR(p[2], 0.5, 1e-12);
  EXPECT_NEAR(p[3], 1.0, 1e-12);
  PenSettings off;
  off.worn_tip_offset = false;
  p = run(off, {{false, 50}, {true, 525}});
  EXPECT_NEAR(p[1], 0.525, 1e-12);
  // A pen that comes in pressing at 30 % is not a worn tip: no offset.
  p = run(on, {{true, 300}, {true, 600}});
  EXPECT_NEAR(p[1], 0.6, 1e-12);
  PenSettings thr;
  thr.worn_tip_offset = false, thr.tip_threshold = 0.1;
  p = run(thr, {{true, 50}, {true, 99}, {true, 100}, {true, 50}});
  EXPECT_EQ(p[0], -1);
  EXPECT_EQ(p[1], -1);
  EXPECT_NEAR(p[2], 0.1, 1e-12);
  EXPECT_EQ(p[3], -1);  // below the threshold again: the stroke ended
  PenSettings curve;
  curve.worn_tip_offset = false, curve.pressure_curve = {0, 50, 50, 100};
  p = run(curve, {{true, 250}});
  EXPECT_NEAR(p[0], apply_pressure_curve(curve.pressure_curve, 0.25), 1e-15);
  EXPECT_GT(p[0], 0.25);  // a soft curve: light presses read heavier
}

TEST(Settings, FileForADevice) {
  sketch::test::TempDir dir;
  EXPECT_FALSE(settings_file(dir.path().string(), 0x28bd, 0x0042));
  std::ofstream(dir / "default.json") << "{}";
  EXPECT_EQ(*settings_file(dir.path().string(), 0x28bd, 0x0042), (dir / "default.json").string());
  std::ofstream(dir / "28bd-0042.json") << "{}";
  EXPECT_EQ(*settings_file(dir.path().string(), 0x28bd, 0x0042), (dir / "28bd-0042.json").string());
}

// The 1€ filter, step by step against its definition: α(fc, dt) = 1 / (1 + 1 / (2π fc dt)),
// the derivative low-passed at d_cutoff, the value at min_cutoff + β |dx|.
TEST(Settings, OneEuroFilterIsItsFormula) {
  const PenSettings::OneEuro p{1.0, 0.5, 1.0};
  OneEuroFilter f(p);
  auto alpha = [](double fc, double dt) { return 1.0 / (1.0 + 1.0 / (2 * M_PI * fc * dt)); };
  const std::vector<double> xs = {0.50, 0.52, 0.55, 0.55, 0.40};
  double x_hat = xs[0], dx_hat = 0;
  EXPECT_EQ(f(xs[0], 0), xs[0]);  // the first sample passes
  for (std::size_t k = 1; k < xs.size(); ++k) {
    const double dt = 0.005;  // 200 Hz
    const double ad = alpha(p.d_cutoff, dt);
    dx_hat = ad * (xs[k] - x_hat) / dt + (1 - ad) * dx_hat;
    const double a = alpha(p.min_cutoff + p.beta * std::abs(dx_hat), dt);
    x_hat = a * xs[k] + (1 - a) * x_hat;
    EXPECT_NEAR(f(xs[k], static_cast<std::int64_t>(k) * 5000), x_hat, 1e-12) << k;
  }
  OneEuroFilter still(p);  // at rest it stays at rest
  for (int k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(still(0.3, k * 5000), 0.3);
}

TEST(Settings, SmoothingKeyAndSamples) {
  EXPECT_FALSE(parse_settings("{}").smoothing);
  EXPECT_FALSE(parse_settings(R"({"smoothing": false})").smoothing);
  EXPECT_EQ(*parse_settings(R"({"smoothing": true})").smoothing, PenSettings::OneEuro{});
  const PenSettings s = parse_settings(R"({"smoothing": {"filter": "one-euro", "min_cutoff": 2, "beta": 0.1}})");
  EXPECT_EQ(*s.smoothing, (PenSettings::OneEuro{2, 0.1, 1.0}));
  EXPECT_EQ(parse_settings(settings_json(s)), s);
  EXPECT_THROW(parse_settings(R"({"smoothing": {"filter": "kalman"}})"), std::invalid_argument);
  EXPECT_THROW(parse_settings(R"({"smoothing": {"min_cutoff": 0}})"), std::invalid_argument);

  // Through the segmenter: x, y are the filter's, raw_x, raw_y what they would have been
  // without it, and the sample says so.
  PenRanges r;
  r.x_max = 1000, r.y_max = 1000, r.pressure_max = 1000;
  StrokeSegmenter seg(1, r);
  seg.set_settings(s);
  OneEuroFilter fx(*s.smoothing), fy(*s.smoothing);
  std::vector<TabletEvent> out;
  for (int k = 0; k < 20; ++k) {
    PenFrame f;
    f.in_range = true, f.tip = true, f.pressure = 500;
    f.x = 100 + 10 * k + (k % 2) * 7, f.y = 500 - 5 * k;  // a line with jitter
    seg.feed(f, 1000 + k * 5000, out);
  }
  int n = 0;
  for (const auto& e : out)
    if (const auto* smp = std::get_if<Sample>(&e)) {
      EXPECT_TRUE(smp->flags & kSmoothed);
      EXPECT_DOUBLE_EQ(smp->raw_x, (100 + 10 * n + (n % 2) * 7) / 1000.0);
      EXPECT_DOUBLE_EQ(smp->x, fx(smp->raw_x, smp->t_us));
      EXPECT_DOUBLE_EQ(smp->y, fy(smp->raw_y, smp->t_us));
      ++n;
    }
  EXPECT_EQ(n, 20);
}

// The pad's bindings: controls by name (buttons 1-based, keys by name or HID usage,
// dials, rings, strips), actions of their kind, errors that name the control.
TEST(Settings, PadBindings) {
  const PenSettings s = parse_settings(
      R"({"pad": {"button 1": "undo", "key z": "redo", "key F17": "zoom in", "key 0x87": "new", "dial 2": "brush size",
          "ring 1": "zoom", "strip 1": "none", "key keypad +": "zoom out"}})");
  EXPECT_EQ(s.pad.size(), 8u);
  EXPECT_EQ(s.pad.at("key z"), "redo");
  // HID usages (HUT 1.4 ch. 10): z 0x1d, F17 0x6c, keypad + 0x57; a key is button 256 + usage.
  EXPECT_EQ(pad_control("button 1"), (PadControlName{PadControlName::button, 0}));
  EXPECT_EQ(pad_control("key z"), (PadControlName{PadControlName::button, 256 + 0x1d}));
  EXPECT_EQ(pad_control("key F17"), (PadControlName{PadControlName::button, 256 + 0x6c}));
  EXPECT_EQ(pad_control("key 0x87"), (PadControlName{PadControlName::button, 256 + 0x87}));
  EXPECT_EQ(pad_control("key keypad +"), (PadControlName{PadControlName::button, 256 + 0x57}));
  EXPECT_EQ(pad_control("dial 2"), (PadControlName{PadControlName::dial, 1}));
  EXPECT_EQ(pad_control("strip 1"), (PadControlName{PadControlName::strip, 0}));
  for (const char* bad : {"button 0", "button", "button x", "key", "key zz", "key 0x", "knob 1", "ring 17", "dial -1"})
    EXPECT_FALSE(pad_control(bad)) << bad;
  EXPECT_EQ(pad_button_name(2), "button 3");
  EXPECT_EQ(pad_button_name(256 + 0x1d), "key z");
  EXPECT_EQ(pad_button_name(256 + 0x6c), "key F17");
  EXPECT_EQ(pad_button_name(256 + 0x87), "key 0x87");
  EXPECT_EQ(error("{\n\"pad\": {\"knob 1\": \"undo\"}\n}").rfind("line 2: pad: \"knob 1\" is not a control", 0), 0u);
  EXPECT_EQ(error("{\"pad\": {\"dial 1\": \"undo\"}}"),
            "line 1: pad: dial 1: \"undo\" is not an action of a dial, ring or strip (none, brush size, zoom)");
  EXPECT_EQ(error("{\"pad\": {\"button 2\": \"zoom\"}}").rfind("line 1: pad: button 2: \"zoom\" is not an action of a button", 0), 0u);
  EXPECT_EQ(error("{\"pad\": {\"button 2\": 3}}"), "line 1: pad: button 2: the action must be a string");
  EXPECT_EQ(error("{\"pad\": [1]}").rfind("line 1: pad: must be an object", 0), 0u);
  // The JSON round trip keeps them.
  EXPECT_EQ(parse_settings(settings_json(s)).pad, s.pad);
}
