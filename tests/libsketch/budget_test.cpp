// What a build needs, told before it starts (sketch/budget.hpp): a grid, mesh or canvas
// over the budget is refused up front with the figures and the finest setting that fits.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "sketch/budget.hpp"
#include "sketch/model.hpp"
#include "sketch/session.hpp"

using namespace sketch;

namespace {

std::string refusal(double w, double h, double sls, double tec, std::size_t budget) {
  try {
    check_grid_budget(w, h, sls, tec, budget);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// A drawing of 1000 × 500 px at SLS 1: (1000 + 3) × (500 + 3) = 504 509 nodes, at 360
// bytes each 181.6 MB. Under a budget of 100 MB the finest SLS that fits is the least s
// (in steps of 0.01 px) with (⌈1000/s⌉ + 3)(⌈500/s⌉ + 3) · 360 ≤ 10⁸: at 1.35,
// 744 × 374 · 360 = 100.2 MB (too much); at 1.36, 739 × 371 · 360 = 98.7 MB.
TEST(Budget, GridRefusedWithItsFiguresAndTheFinestThatFits) {
  const std::string why = refusal(1000, 500, 1, 1, 100'000'000);
  EXPECT_NE(why.find("grid of 505 k nodes needing about 182 MB"), std::string::npos) << why;
  EXPECT_NE(why.find("more than the memory budget asked for (100 MB)"), std::string::npos) << why;
  EXPECT_NE(why.find("SLS 1.36 px is the finest that fits"), std::string::npos) << why;
  EXPECT_DOUBLE_EQ(finest_sls(1000, 500, 100'000'000), 1.36);
  EXPECT_EQ(refusal(1000, 500, 1.36, 1.36, 100'000'000), "");
  EXPECT_NE(refusal(1000, 500, 1.35, 1.35, 100'000'000), "");
  // The sweep's lines SLS apart and points TEC apart: (1000/2 + 3)(500/0.5 + 3) nodes.
  EXPECT_EQ(refusal(1000, 500, 2, 0.5, 503u * 1003u * 360u), "");
  EXPECT_NE(refusal(1000, 500, 2, 0.5, 503u * 1003u * 360u - 1), "");
  // A typo's SLS (0.01 for 0.1) over a 1024 × 768 canvas: 7.9 G nodes, 2.8 TB.
  const std::string typo = refusal(1024, 768, 0.01, 0.01, 16'000'000'000);
  EXPECT_NE(typo.find("7.9 G nodes needing about 2.8 TB"), std::string::npos) << typo;
}

// A canvas of 16384 × 16384 px: 268 M pixels at 48 bytes, 12.9 GB; under 1 GB the
// square canvas that fits has √(10⁹ / 48) = 4564.35 px a side, 4564 whole.
TEST(Budget, CanvasRefusedWithTheCanvasThatFits) {
  try {
    check_canvas_budget({16384, 16384}, 1'000'000'000);
    FAIL() << "not refused";
  } catch (const ModelError& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("16384 × 16384 px needs about 12.9 GB"), std::string::npos) << why;
    EXPECT_NE(why.find("4564 × 4564 px fits"), std::string::npos) << why;
  }
  EXPECT_NO_THROW(check_canvas_budget({1024, 768}, 1'000'000'000));
}

// The whole build: refused before it allocates anything (so at once, not after minutes),
// by either method; the default budget is 80 % of the memory available, and a typo's SLS
// is over it on any machine.
TEST(Budget, BuildRefusedUpFront) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/almond.jsonl");
  for (const InflateMethod m : {InflateMethod::general, InflateMethod::sweep}) {
    ModelParams p;
    p.method = m;
    p.inflate.sls_px = p.inflate.tec_px = 0.001;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      (void)build_model(s, p);
      FAIL() << "not refused";
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("80 % of the memory available"), std::string::npos) << e.what();
    }
    // (Before the grid: a grid of this spacing would take hours to fill.)
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
  }
  ModelParams small;
  small.inflate.memory_budget = 50'000'000;
  small.inflate.sls_px = small.inflate.tec_px = 0.5;
  EXPECT_THROW((void)build_model(s, small), ModelError);
  small.inflate.sls_px = small.inflate.tec_px = finest_sls(1024, 768, small.inflate.memory_budget);
  EXPECT_NO_THROW((void)build_model(s, small));  // a drawing inside the canvas: its grid fits
}
