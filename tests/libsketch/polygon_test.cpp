#include "sketch/polygon.hpp"

#include <gtest/gtest.h>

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

TEST(SweepAxis, FollowsTheLargerExtent) {
  EXPECT_EQ(choose_sweep_axis({resample(test::ellipse({500, 400}, 300, 100), 10)}), SweepAxis::x);
  EXPECT_EQ(choose_sweep_axis({resample(test::ellipse({500, 400}, 100, 300), 10)}), SweepAxis::y);
}
