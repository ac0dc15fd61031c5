#include "sketch/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace sketch {

double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

Polygon resample(const std::vector<Vec2>& points, double irc_px) {
  Polygon kept;
  for (const Vec2& p : points) {
    if (kept.empty() || distance(kept.back(), p) >= irc_px) kept.push_back(p);
  }
  // The polygon closes itself; a last point that nearly repeats the first is noise.
  while (kept.size() > 3 && distance(kept.back(), kept.front()) < 0.5 * irc_px) kept.pop_back();
  return kept;
}

double signed_area(const Polygon& poly) {
  double a = 0;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) a += cross(poly[i], poly[(i + 1) % n]);
  return 0.5 * a;
}

namespace {

// Proper intersection of segments p0p1 and q0q1 (interiors cross); returns the point.
std::optional<Vec2> proper_intersection(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  Vec2 r = p1 - p0, s = q1 - q0;
  double denom = cross(r, s);
  if (std::abs(denom) < 1e-12 * (1 + std::abs(cross(r, r)) + std::abs(cross(s, s)))) {
    return std::nullopt;  // parallel or collinear: not a proper crossing
  }
  double t = cross(q0 - p0, s) / denom;
  double u = cross(q0 - p0, r) / denom;
  constexpr double eps = 1e-9;
  if (t <= eps || t >= 1 - eps || u <= eps || u >= 1 - eps) return std::nullopt;
  return p0 + t * r;
}

}  // namespace

std::vector<Crossing> self_crossings(const Polygon& poly) {
  std::vector<Crossing> out;
  const std::size_t n = poly.size();
  if (n < 4) return out;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (auto x = proper_intersection(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]))
        out.push_back({i, j, *x});
    }
  }
  return out;
}

std::vector<Polygon> split_at_crossings(const Polygon& poly) {
  std::vector<Polygon> done;
  std::vector<Polygon> todo{poly};
  // Each split removes one crossing from each part; bound the work for adversarial input.
  std::size_t budget = 4 * poly.size() + 16;
  while (!todo.empty()) {
    Polygon p = std::move(todo.back());
    todo.pop_back();
    auto xs = self_crossings(p);
    if (xs.empty() || budget == 0) {
      done.push_back(std::move(p));
      continue;
    }
    --budget;
    const Crossing& c = xs.front();
    const std::size_t n = p.size();
    Polygon a{c.point}, b{c.point};
    for (std::size_t k = c.edge_a + 1; k <= c.edge_b; ++k) a.push_back(p[k]);
    for (std::size_t k = c.edge_b + 1; k != c.edge_a + 1 + n; ++k) b.push_back(p[k % n]);
    todo.push_back(std::move(a));
    todo.push_back(std::move(b));
  }
  return done;
}

void line_crossings(const std::vector<Polygon>& loops, double at, bool vertical, std::vector<double>& out) {
  out.clear();
  for (const Polygon& l : loops)
    for (std::size_t k = 0, n = l.size(); k < n; ++k) {
      Vec2 a = l[k], b = l[(k + 1) % n];
      if (vertical) std::swap(a.x, a.y), std::swap(b.x, b.y);
      if ((a.y > at) != (b.y > at)) out.push_back(a.x + (at - a.y) / (b.y - a.y) * (b.x - a.x));
    }
  std::sort(out.begin(), out.end());
}

bool contains(const Polygon& poly, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, n = poly.size(), j = n - 1; i < n; j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      double x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

bool loops_overlap(const Polygon& a, const Polygon& b) {
  auto any_inside = [](const Polygon& p, const Polygon& q) {
    for (const Vec2& v : p) {
      bool shared = false;
      for (const Vec2& w : q) shared = shared || distance(v, w) < 1e-6;
      if (!shared && contains(q, v)) return true;
    }
    return false;
  };
  return any_inside(a, b) || any_inside(b, a);
}

}  // namespace sketch
