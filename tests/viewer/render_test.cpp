// sketch-viewer renders under Xvfb (Mesa llvmpipe): the PNGs are checked against the
// geometry they show. Skipped where xvfb-run is missing.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "support/process.hpp"

namespace {

struct Png {
  int w = 0, h = 0;
  std::vector<std::uint8_t> px;
  bool background(int x, int y) const {  // white
    const std::uint8_t* p = &px[(std::size_t(y) * w + x) * 4];
    return p[0] > 245 && p[1] > 245 && p[2] > 245;
  }
  bool wire(int x, int y) const {  // the overlay colour (0.08, 0.10, 0.16)
    const std::uint8_t* p = &px[(std::size_t(y) * w + x) * 4];
    return p[0] < 40 && p[1] < 45 && p[2] < 60;
  }
};

Png render(const sketch::test::TempDir& dir, const std::string& session, std::vector<std::string> args) {
  if (!std::filesystem::exists("/usr/bin/xvfb-run")) return {};
  static int counter = 0;
  std::string name = "render";
  name += std::to_string(++counter);
  name += ".png";
  const std::string out = (dir / name).string();
  std::vector<std::string> argv = {"/usr/bin/xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", SKETCH_VIEWER_BINARY,
                                   "--render", session, "--screenshot", out};
  argv.insert(argv.end(), args.begin(), args.end());
  sketch::test::Process p(argv, (dir / "viewer.log").string());
  EXPECT_EQ(p.wait(std::chrono::seconds(120)), 0);
  Png png;
  int comp = 0;
  std::uint8_t* data = stbi_load(out.c_str(), &png.w, &png.h, &comp, 4);
  if (!data) return png;
  png.px.assign(data, data + std::size_t(png.w) * png.h * 4);
  stbi_image_free(data);
  return png;
}

const std::string kDisk = std::string(SKETCH_SOURCE_DIR) + "/examples/disk.jsonl";
const std::string kAlmond = std::string(SKETCH_SOURCE_DIR) + "/examples/almond.jsonl";

#define SKIP_WITHOUT_XVFB() \
  if (!std::filesystem::exists("/usr/bin/xvfb-run")) GTEST_SKIP() << "xvfb-run not installed"

}  // namespace

// Front view, 1 canvas px = 1 image px: the model covers the silhouette's area. The disk
// session is a circle of radius 250 px resampled at IRC 10 (an inscribed polygon, area
// π r² (1 − 0.04 %)); edge pixels of the rasterized outline add at most ± the perimeter / 2.
TEST(ViewerRender, FrontCoverageMatchesTheSilhouetteArea) {
  SKIP_WITHOUT_XVFB();
  sketch::test::TempDir dir;
  Png png = render(dir, kDisk, {"--size", "1024x768", "--view", "front", "--ic", "1", "--sls", "2", "--tec", "2"});
  ASSERT_EQ(png.w, 1024);
  std::size_t covered = 0;
  for (int y = 0; y < png.h; ++y)
    for (int x = 0; x < png.w; ++x) covered += !png.background(x, y);
  const double area = M_PI * 250 * 250, perimeter = 2 * M_PI * 250;
  EXPECT_NEAR(double(covered), area, perimeter / 2 + 0.01 * area);
}

// Side view at the same scale: a disk with IC = 1 is a sphere, as deep as it is tall
// (2r = 500 px); IC = 0.5 halves the depth.
TEST(ViewerRender, SideViewShowsTheInflationThickness) {
  SKIP_WITHOUT_XVFB();
  sketch::test::TempDir dir;
  for (double ic : {1.0, 0.5}) {
    Png png = render(dir, kDisk, {"--size", "1024x768", "--view", "side", "--ic", std::to_string(ic), "--sls", "2", "--tec", "2"});
    ASSERT_GT(png.w, 0);
    int x0 = png.w, x1 = -1, y0 = png.h, y1 = -1;
    for (int y = 0; y < png.h; ++y)
      for (int x = 0; x < png.w; ++x)
        if (!png.background(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    EXPECT_NEAR(y1 - y0 + 1, 500, 6) << "IC " << ic;
    EXPECT_NEAR(x1 - x0 + 1, 500 * ic, 6) << "IC " << ic;
  }
}

TEST(ViewerRender, WireframeHasEdgePixelsAndShadedIsNotBlank) {
  SKIP_WITHOUT_XVFB();
  sketch::test::TempDir dir;
  Png shaded = render(dir, kAlmond, {"--size", "640x480", "--view", "iso", "--sls", "4", "--tec", "4"});
  Png wire = render(dir, kAlmond, {"--size", "640x480", "--view", "iso", "--sls", "4", "--tec", "4", "--wireframe"});
  ASSERT_GT(shaded.w, 0);
  ASSERT_GT(wire.w, 0);
  std::size_t object = 0, edges_shaded = 0, edges_wire = 0, distinct = 0;
  std::uint8_t last = 0;
  for (int y = 0; y < shaded.h; ++y)
    for (int x = 0; x < shaded.w; ++x) {
      if (!shaded.background(x, y)) {
        ++object;
        const std::uint8_t g = shaded.px[(std::size_t(y) * shaded.w + x) * 4 + 1];
        distinct += g != last;
        last = g;
      }
      edges_shaded += shaded.wire(x, y);
      edges_wire += wire.wire(x, y);
    }
  EXPECT_GT(object, 0.05 * shaded.w * shaded.h);  // not blank
  EXPECT_GT(distinct, object / 20);               // lit, not a flat silhouette
  EXPECT_GT(edges_wire, 20 * (edges_shaded + 1)); // the overlay draws edges
}

// --flat shades each triangle with its own normal: on a coarse mesh the facets show as
// runs of one colour, where smooth shading changes from pixel to pixel.
TEST(ViewerRender, FlatShadingShowsTheFacets) {
  SKIP_WITHOUT_XVFB();
  sketch::test::TempDir dir;
  const std::vector<std::string> args = {"--size", "1024x768", "--view", "front", "--ic", "1", "--sls", "24",
                                         "--material", "gray"};
  Png smooth = render(dir, kDisk, args);
  std::vector<std::string> flat_args = args;
  flat_args.push_back("--flat");
  Png flat = render(dir, kDisk, flat_args);
  ASSERT_GT(smooth.w, 0);
  ASSERT_GT(flat.w, 0);
  auto equal_neighbours = [](const Png& p) {
    std::size_t same = 0, pairs = 0;
    for (int y = 0; y < p.h; ++y)
      for (int x = 0; x + 1 < p.w; ++x) {
        if (p.background(x, y) || p.background(x + 1, y)) continue;
        const std::uint8_t* a = &p.px[(std::size_t(y) * p.w + x) * 4];
        ++pairs;
        same += a[0] == a[4] && a[1] == a[5] && a[2] == a[6];
      }
    return double(same) / double(std::max<std::size_t>(pairs, 1));
  };
  const double s = equal_neighbours(smooth), f = equal_neighbours(flat);
  EXPECT_GT(f, 0.9) << "flat facets are single colours";
  EXPECT_GT(f - s, 0.1) << "smooth " << s << ", flat " << f;
}

TEST(ViewerRender, BadSessionIsAOneLineError) {
  SKIP_WITHOUT_XVFB();
  sketch::test::TempDir dir;
  std::ofstream(dir / "bad.jsonl") << "{\"type\":\"sample\",\"stroke\":1,\"x\":3,\"y\":0}\n";
  sketch::test::Process p({"/usr/bin/xvfb-run", "-a", SKETCH_VIEWER_BINARY, "--render", (dir / "bad.jsonl").string(),
                           "--screenshot", (dir / "x.png").string()},
                          (dir / "log").string());
  EXPECT_EQ(p.wait(std::chrono::seconds(60)), 1);
}

// A kiosk runs for weeks: thousands of drawings through document, model and GPU must not
// grow memory or handles (the viewer checks itself and exits non-zero if they grow).
TEST(ViewerRender, SoakThousandsOfDrawingsWithoutGrowth) {
  SKIP_WITHOUT_XVFB();
  sketch::test::TempDir dir;
  for (auto [session, n] : {std::pair{kDisk, 2000}, std::pair{kAlmond, 150}}) {
    const std::string count = std::to_string(n / SKETCH_SOAK_DIVISOR);
    sketch::test::Process p({"/usr/bin/xvfb-run", "-a", SKETCH_VIEWER_BINARY, "--soak", count, "--size", "96x72", session},
                            (dir / "soak.log").string());
    EXPECT_EQ(p.wait(std::chrono::seconds(300)), 0) << session;
  }
}

// The kiosk itself, in its real window under Xvfb (a 320 × 240 screen, which the kiosk
// fills): a thousand visitors, each drawing (the session's model built), walking away
// (the idle reset, the attract loop) and the next one touching the screen. Resident
// memory may not grow by 16 MB after the warm-up, nor file descriptors or GL objects at
// all; the viewer measures itself and exits non-zero otherwise.
TEST(ViewerRender, KioskSoakThousandVisitors) {
  SKIP_WITHOUT_XVFB();
  sketch::test::TempDir dir;
  const std::string log = (dir / "kiosk.log").string();
  // Under the sanitizers (the viewer's own code at -O0, ~2 s a visitor) a fiftieth.
  const std::string count = std::to_string(1000 / SKETCH_KIOSK_SOAK_DIVISOR);
  sketch::test::Process p({"/bin/sh", "-c",
                           std::string("exec /usr/bin/xvfb-run -a -s '-screen 0 320x240x24' '") + SKETCH_VIEWER_BINARY +
                               "' --kiosk --no-pen --kiosk-soak " + count + " --idle-reset 0.1 --attract '" + kAlmond +
                               "' --sls 4 --tec 4 '" + kDisk + "' > '" + log + "'"},
                          (dir / "stderr.log").string());
  const auto rc = p.wait(std::chrono::seconds(600));
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, std::optional<int>(0)) << text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(kiosk soak: (\d+) visitors, (\d+) idle resets)"))) << text;
  EXPECT_EQ(m[1], count);
  EXPECT_EQ(m[2], count);
  std::printf("%s", text.c_str());
}

// The GPU upload benchmark (docs/performance.md) runs on Xvfb's renderer: it
// says which one, uploads the whole model, then one update per shading sample — every
// sample of the session's shading strokes, and some vertices re-sent.
TEST(ViewerRender, BenchUploadSaysItsRendererAndTimesEverySample) {
  SKIP_WITHOUT_XVFB();
  sketch::test::TempDir dir;
  const std::string log = (dir / "bench.log").string();
  sketch::test::Process p({"/bin/sh", "-c",
                           std::string("exec /usr/bin/xvfb-run -a '") + SKETCH_VIEWER_BINARY + "' --bench-upload '" + kAlmond +
                               "' --sls 4 --tec 4 > '" + log + "'"},
                          (dir / "stderr.log").string());
  ASSERT_EQ(p.wait(std::chrono::seconds(300)), 0);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("renderer: "), std::string::npos) << text;
  EXPECT_NE(text.find("full model upload: "), std::string::npos) << text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(shading sample upload: (\d+) samples, (\d+) vertices)"))) << text;
  EXPECT_GT(std::stoul(m[1]), 500u);  // the almond's shading strokes have about a thousand samples
  EXPECT_GT(std::stoul(m[2]), 0u);
}
