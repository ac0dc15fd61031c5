#include "sketch/inflate.hpp"
#include "sketch/budget.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace sketch {

SweepAxis choose_sweep_axis(const std::vector<Polygon>& loops) {
  double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& loop : loops)
    for (const Vec2& p : loop) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  return (x1 - x0) >= (y1 - y0) ? SweepAxis::x : SweepAxis::y;
}

double section_height(double l, double d, const InflateParams& p) {
  if (p.ic > 0) return p.ic * std::sqrt(std::max(0.0, l * l - d * d));  // Eq. 3.3
  // IC = 0 would make both halves coincide: a slab of the given thickness whose rim is
  // rounded with radius thickness/2, so the front still meets the back at the silhouette.
  const double r = 0.5 * p.thickness_px;
  const double inset = std::max(0.0, r - (l - std::abs(d)));
  return std::sqrt(std::max(0.0, r * r - inset * inset));
}

namespace {

// A slab edge (Fig. 3.7) in the sweep frame: u along the sweep, v along the line.
struct Chord {
  double u, v_lo, v_hi;
  double length() const { return v_hi - v_lo; }
};

struct ChordVertices {
  std::vector<std::uint32_t> front, back;  // index 0 and last are the shared rim vertices
};

class LoopMesher {
 public:
  LoopMesher(const Polygon& loop, SweepAxis axis, const InflateParams& p, IndexedMesh* out)
      : axis_(axis), p_(p), out_(out) {
    uv_.reserve(loop.size());
    for (const Vec2& q : loop) uv_.push_back(axis == SweepAxis::x ? q : Vec2{q.y, q.x});
  }

  // The slab edges of this loop (Eq. 3.1/3.2), or why the sweep cannot mesh it.
  std::optional<std::string> plan(std::vector<Chord>& chords) const {
    double u_min = std::numeric_limits<double>::max(), u_max = -u_min;
    for (const Vec2& q : uv_) u_min = std::min(u_min, q.x), u_max = std::max(u_max, q.x);
    const double span = u_max - u_min;
    if (!(span > 1e-6)) return "silhouette has no extent along the sweep axis";

    // Lines SLS apart from the minimum; the last regular line keeps at least a quarter
    // SLS from the maximum so the closing slab is not a sliver.
    chords.clear();
    chords.push_back(end_chord(u_min));
    std::optional<std::string> refusal;
    for (long k = 1;; ++k) {
      double u = u_min + static_cast<double>(k) * p_.sls_px;
      if (u >= u_max - 0.25 * p_.sls_px) break;
      if ((refusal = interior_chord(u, chords))) return refusal;
    }
    if (chords.size() == 1 && (refusal = interior_chord(u_min + 0.5 * span, chords))) return refusal;
    chords.push_back(end_chord(u_max));
    return std::nullopt;
  }

  void build(const std::vector<Chord>& chords) {
    // Exact sizes up front: the mesh of a large silhouette is tens of megabytes, and
    // growing it by doubling costs more than building it.
    std::size_t n_vertices = 0, n_triangles = 0;
    std::vector<long> segments(chords.size());
    for (std::size_t i = 0; i < chords.size(); ++i) {
      segments[i] = segment_count(chords[i]);
      n_vertices += segments[i] == 0 ? 1 : 2 * static_cast<std::size_t>(segments[i]);
      if (i > 0) n_triangles += 2 * static_cast<std::size_t>(segments[i - 1] + segments[i]);
    }
    n_triangles += 2 * static_cast<std::size_t>(segments.front() + segments.back());  // caps
    out_->reserve(out_->vertices.size() + n_vertices, out_->triangles.size() + n_triangles);

    std::vector<ChordVertices> verts;
    verts.reserve(chords.size());
    for (const Chord& c : chords) verts.push_back(make_vertices(c));

    cap(chords.front(), verts.front(), -1.0);
    for (std::size_t i = 0; i + 1 < verts.size(); ++i) {
      zip(verts[i].front, verts[i + 1].front, +1.0);
      zip(verts[i].back, verts[i + 1].back, -1.0);
    }
    cap(chords.back(), verts.back(), +1.0);
  }

 private:
  Vec3 to_mesh(double u, double v, double z) const {
    return axis_ == SweepAxis::x ? Vec3(u, v, z) : Vec3(v, u, z);
  }

  const char* line_name() const { return axis_ == SweepAxis::x ? "x" : "y"; }

  Chord end_chord(double u_end) const {
    const double tol = 1e-9 * (1.0 + std::abs(u_end));
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (const Vec2& q : uv_)
      if (std::abs(q.x - u_end) <= tol) lo = std::min(lo, q.y), hi = std::max(hi, q.y);
    return {u_end, lo, hi};
  }

  // Appends the slab edge on the line at u, or says why there is none.
  std::optional<std::string> interior_chord(double u, std::vector<Chord>& chords) const {
    for (int attempt = 0; attempt < 3; ++attempt) {
      double vs[2];
      int count = 0;
      for (std::size_t i = 0, n = uv_.size(); i < n; ++i) {
        const Vec2 a = uv_[i], b = uv_[(i + 1) % n];
        // Half-open rule: a line through a vertex counts it once, or not at all at an
        // extremum, so a monotone polygon gives exactly two crossings.
        if ((a.x <= u && u < b.x) || (b.x <= u && u < a.x)) {
          double v = a.y + (u - a.x) / (b.x - a.x) * (b.y - a.y);
          if (count < 2) vs[count] = v;
          ++count;
        }
      }
      if (count != 2)
        return fmt::format(
            "silhouette is not monotone along the sweep axis: the sweep line {} = {:.1f} "
            "crosses it {} times (the sweep method needs exactly 2)",
            line_name(), u, count);
      Chord c{u, std::min(vs[0], vs[1]), std::max(vs[0], vs[1])};
      if (c.length() > 1e-7) {
        chords.push_back(c);
        return std::nullopt;
      }
      u += 1e-3 * p_.sls_px;  // the line grazes a pinch point: move it off
    }
    return fmt::format("silhouette pinches to zero width at {} = {:.1f}", line_name(), u);
  }

  // Points TEC apart (Fig. 3.9), spread evenly so no end segment is short; at least one
  // interior point so front and back never share a triangle. 0 for a tip.
  long segment_count(const Chord& c) const {
    return c.length() <= 1e-9 ? 0 : std::max(2L, std::lround(c.length() / p_.tec_px));
  }

  ChordVertices make_vertices(const Chord& c) {
    ChordVertices cv;
    const double len = c.length();
    const long m = segment_count(c);
    if (m == 0) {  // the tip of the silhouette: one rim vertex
      std::uint32_t v = out_->add_vertex(to_mesh(c.u, c.v_lo, 0.0), 0, true);
      cv.front = cv.back = {v};
      return cv;
    }
    const double mid = 0.5 * (c.v_lo + c.v_hi), half = 0.5 * len;
    cv.front.resize(m + 1);
    cv.back.resize(m + 1);
    for (long j = 0; j <= m; ++j) {
      const double v = j == m ? c.v_hi : c.v_lo + len * static_cast<double>(j) / m;
      if (j == 0 || j == m) {
        cv.front[j] = cv.back[j] = out_->add_vertex(to_mesh(c.u, v, 0.0), 0, true);
        continue;
      }
      const double z = section_height(half, v - mid, p_);
      cv.front[j] = out_->add_vertex(to_mesh(c.u, v, z), +1, false);
      cv.back[j] = out_->add_vertex(to_mesh(c.u, v, -z), -1, false);
    }
    return cv;
  }

  // Adds a triangle whose normal points along `want` (front: +z seen in projection).
  void add_oriented(std::uint32_t a, std::uint32_t b, std::uint32_t c, const Vec3& want) {
    const Vec3& pa = out_->vertices[a];
    Vec3 n = OpenMesh::cross(out_->vertices[b] - pa, out_->vertices[c] - pa);
    if (OpenMesh::dot(n, want) < 0) std::swap(b, c);
    out_->triangles.push_back({a, b, c});
  }

  // Fig. 3.12 improved: walk both slab edges by their arc-length parameter and always
  // advance the side whose next point comes first, so triangles stay well shaped even
  // when the two edges have different numbers of points.
  void zip(const std::vector<std::uint32_t>& A, const std::vector<std::uint32_t>& B, double z_sign) {
    const Vec3 want(0, 0, z_sign);
    const std::size_t ma = A.size() - 1, mb = B.size() - 1;
    std::size_t i = 0, j = 0;
    while (i < ma || j < mb) {
      const double next_a = ma ? double(i + 1) / ma : 2.0;
      const double next_b = mb ? double(j + 1) / mb : 2.0;
      if (j == mb || (i < ma && next_a <= next_b)) {
        add_oriented(A[i], A[i + 1], B[j], want);
        ++i;
      } else {
        add_oriented(A[i], B[j + 1], B[j], want);
        ++j;
      }
    }
  }

  // Closes a flat end of the silhouette (an edge lying on the first or last sweep line):
  // the elevated front arc and mirrored back arc bound a planar cap.
  void cap(const Chord& c, const ChordVertices& cv, double u_sign) {
    if (cv.front.size() < 2) return;  // a tip needs no cap
    const Vec3 want = to_mesh(u_sign, 0, 0);
    const std::size_t m = cv.front.size() - 1;
    (void)c;
    for (std::size_t j = 0; j < m; ++j) {
      std::uint32_t a = cv.front[j], b = cv.front[j + 1], e = cv.back[j + 1], d = cv.back[j];
      if (a == d)
        add_oriented(a, b, e, want);
      else if (b == e)
        add_oriented(a, b, d, want);
      else {
        add_oriented(a, b, e, want);
        add_oriented(a, e, d, want);
      }
    }
  }

  std::vector<Vec2> uv_;
  SweepAxis axis_;
  const InflateParams& p_;
  IndexedMesh* out_;  // null while only planning
};

std::optional<std::string> param_refusal(const InflateParams& p) {
  auto bad = [](double v) { return !std::isfinite(v) || v <= 0; };
  if (bad(p.sls_px)) return "SLS must be a positive number of pixels";
  if (bad(p.tec_px)) return "TEC must be a positive number of pixels";
  if (!std::isfinite(p.ic) || p.ic < 0) return "IC must be a number >= 0";
  if (p.ic == 0 && bad(p.thickness_px)) return "IC = 0 needs a positive --thickness";
  return std::nullopt;
}

// Every loop's slab edges, or the first reason the sweep cannot mesh the loops.
std::optional<std::string> plan_sweep(const std::vector<Polygon>& loops, SweepAxis axis, const InflateParams& params,
                                      std::vector<std::vector<Chord>>& plans) {
  if (auto r = param_refusal(params)) return r;
  if (loops.empty()) return "no silhouette to inflate";
  for (std::size_t i = 0; i < loops.size(); ++i) {
    if (loops[i].size() < 3) return "silhouette has fewer than 3 points after resampling";
    for (std::size_t j = i + 1; j < loops.size(); ++j)
      if (loops_overlap(loops[i], loops[j]))
        return fmt::format(
            "outlines {} and {} overlap or nest: the sweep method cannot make holes or "
            "overlapping parts",
            i + 1, j + 1);
  }
  plans.assign(loops.size(), {});
  for (std::size_t i = 0; i < loops.size(); ++i)
    if (auto r = LoopMesher(loops[i], axis, params, nullptr).plan(plans[i])) return r;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> sweep_refusal(const std::vector<Polygon>& loops, SweepAxis axis,
                                         const InflateParams& params) {
  std::vector<std::vector<Chord>> plans;
  return plan_sweep(loops, axis, params, plans);
}

IndexedMesh inflate_sweep(const std::vector<Polygon>& loops, SweepAxis axis, const InflateParams& params) {
  if (!param_refusal(params)) {  // (bad parameters are plan_sweep's to name)
    // Lines SLS apart across the drawing, points TEC apart along them: refused up front
    // when that many would not fit (sketch/budget.hpp).
    Box b;
    b.add(loops);
    if (!b.empty()) {
      const double along = axis == SweepAxis::x ? b.width() : b.height(), across = axis == SweepAxis::x ? b.height() : b.width();
      check_grid_budget(along, across, params.sls_px, params.tec_px, params.memory_budget);
    }
  }
  std::vector<std::vector<Chord>> plans;
  if (auto refusal = plan_sweep(loops, axis, params, plans)) throw ModelError(*refusal);
  IndexedMesh mesh;
  for (std::size_t i = 0; i < loops.size(); ++i) LoopMesher(loops[i], axis, params, &mesh).build(plans[i]);
  return mesh;
}

}  // namespace sketch
