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

// Many lines at once give, line by line, what testing every edge against each line gives:
// the half-open rule (a vertex on the line counts once), the same doubles. Random walks on
// a half-pixel lattice put many vertices exactly on the lines.
TEST(Polygon, LineCrossingsForManyLinesAreEachLinesOwn) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> step(-30, 30);
  std::vector<Polygon> loops;
  for (int l = 0; l < 3; ++l) {
    Polygon walk{{0.5 * l, 0}};
    for (int k = 1; k < 200; ++k) walk.push_back(walk.back() + Vec2{0.5 * step(rng), 0.5 * step(rng)});
    loops.push_back(walk);
  }
  for (const bool vertical : {false, true}) {
    std::vector<double> at;
    for (double v = -300; v <= 300; v += 0.5) at.push_back(v);
    at.push_back(1e9);  // beyond every edge
    const LineCrossings lines(loops, at, vertical);
    ASSERT_EQ(lines.lines(), at.size());
    std::size_t total = 0;
    for (std::size_t k = 0; k < at.size(); ++k) {
      std::vector<double> want;
      for (const Polygon& l : loops)
        for (std::size_t e = 0; e < l.size(); ++e) {
          Vec2 a = l[e], b = l[(e + 1) % l.size()];
          if (vertical) std::swap(a.x, a.y), std::swap(b.x, b.y);
          if ((a.y > at[k]) != (b.y > at[k])) want.push_back(a.x + (at[k] - a.y) / (b.y - a.y) * (b.x - a.x));
        }
      std::sort(want.begin(), want.end());
      const std::span<const double> got = lines.line(k);
      ASSERT_EQ(got.size(), want.size()) << "line " << at[k] << (vertical ? " (vertical)" : "");
      for (std::size_t q = 0; q < want.size(); ++q) EXPECT_EQ(got[q], want[q]);
      total += want.size();
    }
    EXPECT_GT(total, 2000u);  // the walks do cross the lines, often at their vertices
  }
}

// A domain's intervals for many lines: the same ends as one line at a time, and what they
// say is inside is inside — the middle of every interval in the domain, the middle of every
// gap between them not. Overlapping loops of a union, a hole in it and an island in the hole.
TEST(Polygon, DomainCrossingsForManyLinesAreInsideTheDomain) {
  Region blob, hole, island;
  blob.loops = {test::ellipse({0, 0}, 100, 60), test::ellipse({80, 30}, 70, 70)};  // a union
  hole.loops = {test::ellipse({20, 10}, 40, 30)};
  island.loops = {test::ellipse({20, 10}, 15, 10)};
  Domain d;
  d.add = {&blob}, d.sub = {&hole}, d.islands = {&island};
  for (const bool vertical : {false, true}) {
    std::vector<double> at;
    for (double v = -120.25; v <= 160; v += 1.0) at.push_back(v);
    std::size_t seen = 0, intervals = 0;
    d.crossings(at, vertical, [&](std::size_t k, const std::vector<double>& ends) {
      EXPECT_EQ(k, seen++);
      std::vector<double> one;
      d.crossings(at[k], vertical, one);
      EXPECT_EQ(ends, one) << "line " << at[k];
      ASSERT_EQ(ends.size() % 2, 0u);
      auto point = [&](double along) { return vertical ? Vec2{at[k], along} : Vec2{along, at[k]}; };
      for (std::size_t q = 0; q + 1 < ends.size(); ++q)
        EXPECT_EQ(d.contains(point(0.5 * (ends[q] + ends[q + 1]))), q % 2 == 0) << "line " << at[k] << ", end " << q;
      intervals += ends.size() / 2;
    });
    EXPECT_EQ(seen, at.size());
    EXPECT_GT(intervals, 2 * at.size() / 3);  // most lines cross the domain, some twice or more
  }
}

TEST(SweepAxis, FollowsTheLargerExtent) {
  EXPECT_EQ(choose_sweep_axis({resample(test::ellipse({500, 400}, 300, 100), 10)}), SweepAxis::x);
  EXPECT_EQ(choose_sweep_axis({resample(test::ellipse({500, 400}, 100, 300), 10)}), SweepAxis::y);
}
