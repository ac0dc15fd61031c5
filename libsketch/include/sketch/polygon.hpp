// 2D outlines: resampling (thesis §3.2.1, Fig. 3.3), closed polygons (Fig. 3.6),
// self-crossings and their split into simple loops.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace sketch {

struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
double distance(Vec2 a, Vec2 b);
double cross(Vec2 a, Vec2 b);

using Polygon = std::vector<Vec2>;  // closed implicitly: the last point joins the first

// An axis-aligned bounding box; empty until a point is added.
struct Box {
  double lx = 1e300, ly = 1e300, hx = -1e300, hy = -1e300;
  void add(Vec2 p) {
    lx = p.x < lx ? p.x : lx, ly = p.y < ly ? p.y : ly, hx = p.x > hx ? p.x : hx, hy = p.y > hy ? p.y : hy;
  }
  void add(const std::vector<Polygon>& loops) {
    for (const Polygon& l : loops)
      for (Vec2 p : l) add(p);
  }
  bool empty() const { return !(hx >= lx && hy >= ly); }
  double width() const { return hx - lx; }
  double height() const { return hy - ly; }
};

// Fig. 3.3 as the text intends it: keep a point when it is at least `irc_px` from the
// last KEPT point (the printed figure compares consecutive raw points, which drops nearly
// every sample of a dense pen stroke). The first point is always kept.
Polygon resample(const std::vector<Vec2>& points, double irc_px);

// Shoelace area, positive for counter-clockwise in a y-up frame.
double signed_area(const Polygon& polygon);

struct Crossing {
  std::size_t edge_a, edge_b;  // edge i joins point i and point i+1 (mod n); edge_a < edge_b
  Vec2 point;
};

// Proper crossings between non-adjacent edges of the closed polygon, ordered by
// (edge_a, edge_b): a sweep over the edges' boxes, n log n plus the pairs whose boxes meet.
std::vector<Crossing> self_crossings(const Polygon& polygon);

// Splits a self-crossing polygon at its crossings into simple loops. Each crossing point
// becomes a vertex of both loops it separates.
std::vector<Polygon> split_at_crossings(const Polygon& polygon);

// Where the loops cross the horizontal line y = `at` (or, with `vertical`, the line
// x = `at`): the other coordinate of every crossing, sorted. Half-open per edge, so a
// vertex on the line counts once; an even–odd scan of the loops.
void line_crossings(const std::vector<Polygon>& loops, double at, bool vertical, std::vector<double>& out);

// line_crossings for many parallel lines at once — a grid's or a canvas's rows: line k is
// y = at[k] (with `vertical`, x = at[k]), `at` ascending. Each edge is visited once, for
// the lines between its ends, so scanning L lines of a loop of E edges costs
// O(E + crossings + L) instead of O(L · E). Line k's values are line_crossings(loops,
// at[k], vertical)'s, the same doubles.
class LineCrossings {
 public:
  LineCrossings(const std::vector<Polygon>& loops, std::span<const double> at, bool vertical);
  std::size_t lines() const { return start_.size() - 1; }
  // Line k's crossings, sorted.
  std::span<const double> line(std::size_t k) const { return {xs_.data() + start_[k], start_[k + 1] - start_[k]}; }

 private:
  std::vector<std::size_t> start_;  // line k's crossings are xs_[start_[k], start_[k + 1])
  std::vector<double> xs_;
};

// What a region's or a domain's crossings(at, …) gives for each line of `at` (ascending),
// in order: each(k, ends) with the sorted ends of line k's inside intervals.
using EachLine = std::function<void(std::size_t k, const std::vector<double>& ends)>;

// True when `p` is strictly inside `polygon` (even-odd rule).
bool contains(const Polygon& polygon, Vec2 p);

// A region of the plane: the union of its loops' insides — or, `even_odd`, the even-odd
// fill of all its loops together (an outline inside another is a hole).
struct Region {
  std::vector<Polygon> loops;
  bool even_odd = false;
  // Where the line y = `at` (with `vertical`, x = `at`) enters and leaves the region: the
  // sorted ends of its inside intervals (an even count; touching intervals merged).
  void crossings(double at, bool vertical, std::vector<double>& out) const;
  // The same for many lines (LineCrossings).
  void crossings(std::span<const double> at, bool vertical, const EachLine& each) const;
  bool contains(Vec2 p) const;
};

// The union of `add` minus the union of `sub`, plus the union of `islands` (parts inside
// holes): the domain a drawing's parts fill.
struct Domain {
  std::vector<const Region*> add, sub, islands;
  void crossings(double at, bool vertical, std::vector<double>& out) const;  // as Region's
  void crossings(std::span<const double> at, bool vertical, const EachLine& each) const;
  bool contains(Vec2 p) const;
  Box bounds() const;  // of the added parts' and the islands' loops (the holes lie inside them)
};

// True when a vertex of `a` lies strictly inside `b` or the other way round; vertices the
// two share (a crossing point that became a vertex of both) do not count.
bool loops_overlap(const Polygon& a, const Polygon& b);

}  // namespace sketch
