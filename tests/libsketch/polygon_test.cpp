#include "sketch/polygon.hpp"

#include <gtest/gtest.h>

#include <random>

#include "sketch/inflate.hpp"
#include "support/shapes.hpp"

using namespace sketch;

TEST(Resample, KeepsPointsAtLeastIrcFromTheLastKept) {
  auto dense = test::circle({500, 400}, 200);  // 0.5 px apart
  const double irc = 10;
  Polygon r = resample(dense, irc);
  ASSERT_GT(r.size(), 100u);
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    double d = distance(r[i], r[i + 1]);
    EXPECT_GE(d, irc);
    EXPECT_LT(d, irc + 0.5 + 1e-9);  // overshoot at most one raw step
  }
  // Closing edge: the last point that nearly repeats the first was removed.
  EXPECT_GE(distance(r.back(), r.front()), 0.5 * irc);
}

TEST(Resample, PrintedFigureWouldDropDenseStrokes) {
  // Fig. 3.3 as printed compares consecutive raw points; with 0.5 px spacing and IRC 10 it
  // keeps only the first point. Our reading keeps ~perimeter/IRC points.
  auto dense = test::circle({500, 400}, 200);
  EXPECT_NEAR(static_cast<double>(resample(dense, 10).size()), 2 * M_PI * 200 / 10, 6);
}

TEST(Polygon, SignedAreaAndContains) {
  Polygon sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_DOUBLE_EQ(signed_area(sq), 100);
  EXPECT_TRUE(contains(sq, {5, 5}));
  EXPECT_FALSE(contains(sq, {15, 5}));
}

TEST(Polygon, FigureEightSplitsIntoTwoLoops) {
  Polygon eight{{0, 0}, {10, 10}, {20, 0}, {10, -10}};  // edges 0 and 2 are parallel → none
  EXPECT_TRUE(self_crossings(eight).empty());
  Polygon bow{{0, 0}, {10, 10}, {10, 0}, {0, 10}};  // a bow tie: one crossing at (5,5)
  auto xs = self_crossings(bow);
  ASSERT_EQ(xs.size(), 1u);
  EXPECT_NEAR(xs[0].point.x, 5, 1e-12);
  EXPECT_NEAR(xs[0].point.y, 5, 1e-12);
  auto loops = split_at_crossings(bow);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_NEAR(std::abs(signed_area(loops[0])) + std::abs(signed_area(loops[1])), 50, 1e-9);
  EXPECT_FALSE(loops_overlap(loops[0], loops[1]));
}

// The sweep finds exactly the pairs every-pair testing does: random walks that cross
// themselves hundreds of times, against the orientation test (each edge's ends strictly on
// either side of the other's line) over all pairs.
TEST(Polygon, SelfCrossingsAreEveryPairsCrossings) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> step(-40, 40);
  auto side = [](Vec2 a, Vec2 b, Vec2 p) { return cross(b - a, p - a); };
  for (int trial = 0; trial < 20; ++trial) {
    Polygon walk{{0, 0}};
    const int n = 20 + 40 * trial;
    for (int k = 1; k < n; ++k) walk.push_back(walk.back() + Vec2{step(rng), step(rng)});
    std::vector<std::pair<std::size_t, std::size_t>> want;
    for (int i = 0; i < n; ++i)
      for (int j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;
        const Vec2 a = walk[i], b = walk[i + 1], c = walk[j], d = walk[(j + 1) % n];
        if (side(a, b, c) * side(a, b, d) < 0 && side(c, d, a) * side(c, d, b) < 0) want.push_back({i, j});
      }
    const auto got = self_crossings(walk);
    ASSERT_EQ(got.size(), want.size()) << "walk of " << n;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].edge_a, want[k].first);
      EXPECT_EQ(got[k].edge_b, want[k].second);
      // The point lies on the first edge's line, to rounding of coordinates below 40·n.
      const Vec2 a = walk[want[k].first], b = walk[want[k].first + 1];
      EXPECT_NEAR(side(a, b, got[k].point) / distance(a, b), 0, 1e-9 * 40 * n);
    }
    if (trial == 19) {
      EXPECT_GT(want.size(), 300u);  // the walks do cross themselves
    }
  }
}

TEST(SweepAxis, FollowsTheLargerExtent) {
  EXPECT_EQ(choose_sweep_axis({resample(test::ellipse({500, 400}, 300, 100), 10)}), SweepAxis::x);
  EXPECT_EQ(choose_sweep_axis({resample(test::ellipse({500, 400}, 100, 300), 10)}), SweepAxis::y);
}
