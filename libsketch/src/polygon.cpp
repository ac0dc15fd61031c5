#include "sketch/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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
  // Edges i < j, neither the same nor neighbours (the closing edge's too).
  auto test = [&](std::size_t i, std::size_t j) {
    if (i > j) std::swap(i, j);
    if (j < i + 2 || (i == 0 && j == n - 1)) return;
    if (auto x = proper_intersection(poly[i], poly[i + 1], poly[j], poly[(j + 1) % n])) out.push_back({i, j, *x});
  };
  bool finite = true;
  for (const Vec2& v : poly) finite = finite && std::isfinite(v.x) && std::isfinite(v.y);
  if (!finite) {  // no order to sweep in: every pair
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) test(i, j);
    return out;
  }
  // A crossing lies in both edges' boxes, so only edges whose boxes overlap are tested:
  // swept left to right, each edge against those whose x range reaches its left end
  // (n log n for an outline; a 4K canvas's resampled loop has thousands of edges).
  struct Box {
    double x0, x1, y0, y1;
  };
  std::vector<Box> box(n);
  std::vector<std::size_t> order(n), open;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % n];
    box[k] = {std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y)};
    order[k] = k;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return box[a].x0 < box[b].x0; });
  for (const std::size_t k : order) {
    const Box& c = box[k];
    std::erase_if(open, [&](std::size_t o) { return box[o].x1 < c.x0; });
    for (const std::size_t o : open)
      if (box[o].y1 >= c.y0 && c.y1 >= box[o].y0) test(o, k);
    open.push_back(k);
  }
  // In the order of the pairs, as split_at_crossings takes the first.
  std::sort(out.begin(), out.end(), [](const Crossing& a, const Crossing& b) {
    return a.edge_a != b.edge_a ? a.edge_a < b.edge_a : a.edge_b < b.edge_b;
  });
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

namespace {

// Sorted interval ends (pairs) → their union, touching intervals merged.
void merge_intervals(std::vector<std::pair<double, double>>& iv, std::vector<double>& out) {
  std::sort(iv.begin(), iv.end());
  out.clear();
  for (const auto& [a, b] : iv) {
    if (!(b > a)) continue;
    if (!out.empty() && a <= out.back())
      out.back() = std::max(out.back(), b);
    else
      out.push_back(a), out.push_back(b);
  }
}

}  // namespace

LineCrossings::LineCrossings(const std::vector<Polygon>& loops, std::span<const double> at, bool vertical)
    : start_(at.size() + 1, 0) {
  // Each edge's lines: those with lo <= at < hi, which is line_crossings' test
  // (a.y > at) != (b.y > at) for finite ends. An edge with a non-finite end is tested
  // against every line, as line_crossings would.
  auto each_edge = [&](auto&& visit) {
    for (const Polygon& l : loops)
      for (std::size_t k = 0, n = l.size(); k < n; ++k) {
        Vec2 a = l[k], b = l[(k + 1) % n];
        if (vertical) std::swap(a.x, a.y), std::swap(b.x, b.y);
        std::size_t first = 0, last = at.size();
        if (std::isfinite(a.y) && std::isfinite(b.y)) {
          const double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
          const auto from = std::lower_bound(at.begin(), at.end(), lo);
          first = static_cast<std::size_t>(from - at.begin());
          last = static_cast<std::size_t>(std::lower_bound(from, at.end(), hi) - at.begin());
        }
        for (std::size_t q = first; q < last; ++q)
          if ((a.y > at[q]) != (b.y > at[q])) visit(q, a.x + (at[q] - a.y) / (b.y - a.y) * (b.x - a.x));
      }
  };
  each_edge([&](std::size_t q, double) { ++start_[q + 1]; });
  for (std::size_t q = 0; q < at.size(); ++q) start_[q + 1] += start_[q];
  xs_.resize(start_.back());
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  each_edge([&](std::size_t q, double x) { xs_[fill[q]++] = x; });
  for (std::size_t q = 0; q < at.size(); ++q)
    std::sort(xs_.begin() + std::ptrdiff_t(start_[q]), xs_.begin() + std::ptrdiff_t(start_[q + 1]));
}

namespace {

// A region's crossings with one line from its loops' (given by `loop_crossings(l, xs)`:
// loop l's sorted crossings; with l = kAllLoops, all loops' together): the one rule, for one
// line (line_crossings) and for many (LineCrossings).
constexpr std::size_t kAllLoops = static_cast<std::size_t>(-1);
template <class LoopCrossings>
void region_crossings(const Region& r, LoopCrossings&& loop_crossings, std::vector<double>& out,
                      std::vector<std::pair<double, double>>& iv, std::vector<double>& xs) {
  if (r.even_odd || r.loops.size() == 1) {
    loop_crossings(kAllLoops, out);
    if (out.size() % 2) out.pop_back();  // cannot happen for closed loops; keep pairs whole
    return;
  }
  iv.clear();
  for (std::size_t l = 0; l < r.loops.size(); ++l) {
    loop_crossings(l, xs);
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) iv.push_back({xs[k], xs[k + 1]});
  }
  merge_intervals(iv, out);
}

// A domain's crossings with one line from its regions' (`crossings_of(r, xs)`).
template <class RegionCrossings>
void domain_crossings(const Domain& d, RegionCrossings&& crossings_of, std::vector<double>& out) {
  if (d.add.size() == 1 && d.sub.empty() && d.islands.empty()) return crossings_of(d.add.front(), out);
  std::vector<std::pair<double, double>> iv;
  std::vector<double> xs, plus, minus;
  for (const Region* r : d.add) {
    crossings_of(r, xs);
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) iv.push_back({xs[k], xs[k + 1]});
  }
  merge_intervals(iv, plus);
  if (d.sub.empty() && d.islands.empty()) {
    out = plus;
    return;
  }
  iv.clear();
  for (const Region* r : d.sub) {
    crossings_of(r, xs);
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) iv.push_back({xs[k], xs[k + 1]});
  }
  merge_intervals(iv, minus);
  // plus minus minus, interval by interval.
  out.clear();
  std::size_t m = 0;
  for (std::size_t k = 0; k + 1 < plus.size(); k += 2) {
    double a = plus[k];
    const double b = plus[k + 1];
    while (m + 1 < minus.size() && minus[m + 1] <= a) m += 2;
    std::size_t q = m;
    for (; q + 1 < minus.size() && minus[q] < b; q += 2) {
      if (minus[q] > a) out.push_back(a), out.push_back(minus[q]);
      a = std::max(a, minus[q + 1]);
    }
    if (a < b) out.push_back(a), out.push_back(b);
  }
  if (d.islands.empty()) return;
  iv.clear();
  for (std::size_t k = 0; k + 1 < out.size(); k += 2) iv.push_back({out[k], out[k + 1]});
  for (const Region* r : d.islands) {
    crossings_of(r, xs);
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) iv.push_back({xs[k], xs[k + 1]});
  }
  merge_intervals(iv, out);
}

// A region's loops' crossings with many lines: one table for all its loops, or one per
// loop where the region is their union.
struct RegionLines {
  const Region* region;
  std::vector<LineCrossings> tables;
  RegionLines(const Region& r, std::span<const double> at, bool vertical) : region(&r) {
    if (r.even_odd || r.loops.size() == 1) {
      tables.emplace_back(r.loops, at, vertical);
    } else {
      for (const Polygon& l : r.loops) tables.emplace_back(std::vector<Polygon>{l}, at, vertical);
    }
  }
  void line(std::size_t k, std::vector<double>& out, std::vector<std::pair<double, double>>& iv,
            std::vector<double>& xs) const {
    auto loop = [&](std::size_t l, std::vector<double>& v) {
      const std::span<const double> c = tables[l == kAllLoops ? 0 : l].line(k);
      v.assign(c.begin(), c.end());
    };
    region_crossings(*region, loop, out, iv, xs);
  }
};

}  // namespace

void Region::crossings(double at, bool vertical, std::vector<double>& out) const {
  std::vector<std::pair<double, double>> iv;
  std::vector<double> xs;
  auto loop = [&](std::size_t l, std::vector<double>& v) {
    if (l == kAllLoops) line_crossings(loops, at, vertical, v);
    else line_crossings(std::vector<Polygon>{loops[l]}, at, vertical, v);
  };
  region_crossings(*this, loop, out, iv, xs);
}

void Region::crossings(std::span<const double> at, bool vertical, const EachLine& each) const {
  const RegionLines lines(*this, at, vertical);
  std::vector<std::pair<double, double>> iv;
  std::vector<double> xs, out;
  for (std::size_t k = 0; k < at.size(); ++k) {
    lines.line(k, out, iv, xs);
    each(k, out);
  }
}

bool Region::contains(Vec2 p) const {
  bool in = false;
  for (const Polygon& l : loops) {
    const bool c = sketch::contains(l, p);
    if (even_odd)
      in = in != c;
    else if (c)
      return true;
  }
  return in;
}

void Domain::crossings(double at, bool vertical, std::vector<double>& out) const {
  domain_crossings(*this, [&](const Region* r, std::vector<double>& xs) { r->crossings(at, vertical, xs); }, out);
}

void Domain::crossings(std::span<const double> at, bool vertical, const EachLine& each) const {
  std::vector<RegionLines> lines;
  for (const auto* regions : {&add, &sub, &islands})
    for (const Region* r : *regions) lines.emplace_back(*r, at, vertical);
  auto of = [&](const Region* r) -> const RegionLines& {
    return *std::find_if(lines.begin(), lines.end(), [r](const RegionLines& l) { return l.region == r; });
  };
  std::vector<std::pair<double, double>> iv;
  std::vector<double> xs, out;
  for (std::size_t k = 0; k < at.size(); ++k) {
    domain_crossings(*this, [&](const Region* r, std::vector<double>& v) { of(r).line(k, v, iv, xs); }, out);
    each(k, out);
  }
}

Box Domain::bounds() const {
  Box b;
  for (const auto* regions : {&add, &islands})
    for (const Region* r : *regions) b.add(r->loops);
  return b;
}

bool Domain::contains(Vec2 p) const {
  for (const Region* r : islands)
    if (r->contains(p)) return true;
  bool in = false;
  for (const Region* r : add) in = in || r->contains(p);
  if (!in) return false;
  for (const Region* r : sub)
    if (r->contains(p)) return false;
  return true;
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
