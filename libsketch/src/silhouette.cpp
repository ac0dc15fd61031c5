#include "sketch/silhouette.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "sketch/inflate.hpp"

namespace sketch {

CanvasMapping canvas_mapping(const DeviceInfo* device, CanvasSize canvas) {
  CanvasMapping m;
  const double W = canvas.width, H = canvas.height;
  if (device && device->width_mm && device->height_mm) {
    const double px_per_mm = std::min(W / *device->width_mm, H / *device->height_mm);
    m.scale_x = *device->width_mm * px_per_mm;
    m.scale_y = *device->height_mm * px_per_mm;
    m.offset_x = 0.5 * (W - m.scale_x);
    m.offset_y = 0.5 * (H - m.scale_y);
  } else if (device && device->x_max > 0 && device->y_max > 0 && !device->ranges_estimated) {
    // No size, but the range of its units, which are square (a tablet's are, and the
    // viewer's pad counts canvas pixels): the drawing keeps its proportions, centred.
    const double k = std::min(W / double(device->x_max), H / double(device->y_max));
    m.scale_x = double(device->x_max) * k;
    m.scale_y = double(device->y_max) * k;
    m.offset_x = 0.5 * (W - m.scale_x);
    m.offset_y = 0.5 * (H - m.scale_y);
  } else {
    m.scale_x = W;
    m.scale_y = H;
  }
  return m;
}

std::optional<double> mm_per_pixel(const DeviceInfo* device, CanvasSize canvas) {
  if (!device || !device->width_mm || !device->height_mm || !(*device->width_mm > 0) || !(*device->height_mm > 0))
    return std::nullopt;
  return 1 / std::min(canvas.width / *device->width_mm, canvas.height / *device->height_mm);
}

std::optional<double> drawn_mm_per_pixel(const Session& session, CanvasSize canvas) {
  for (const Stroke& s : session.strokes)
    if (s.phase == Phase::silhouette) return mm_per_pixel(session.device(s.device), canvas);
  return std::nullopt;
}

std::vector<std::vector<Vec2>> silhouette_outlines(const Session& session, CanvasSize canvas,
                                                   double join_px) {
  std::vector<std::vector<Vec2>> outlines;
  for (const Stroke& st : session.strokes) {
    if (st.phase != Phase::silhouette || st.tool != Tool::pen || st.samples.empty()) continue;
    const CanvasMapping map = canvas_mapping(session.device(st.device), canvas);
    std::vector<Vec2> pts;
    pts.reserve(st.samples.size());
    for (const Sample& s : st.samples) pts.push_back(map(s.x, s.y));
    // A pen lifted mid-outline: continue the open outline when the new stroke starts
    // near where it stopped.
    if (!outlines.empty()) {
      auto& cur = outlines.back();
      const bool open = distance(cur.front(), cur.back()) > join_px;
      if (open && distance(cur.back(), pts.front()) <= join_px) {
        cur.insert(cur.end(), pts.begin(), pts.end());
        continue;
      }
    }
    outlines.push_back(std::move(pts));
  }
  return outlines;
}

const char* to_string(StrokeRole r) {
  switch (r) {
    case StrokeRole::outline: return "outline";
    case StrokeRole::joined: return "joined";
    case StrokeRole::attached: return "attached";
    case StrokeRole::tube: return "tube";
    case StrokeRole::raised: return "raised";
    case StrokeRole::hole: return "hole";
    case StrokeRole::groove: return "groove";
    case StrokeRole::dot: return "dot";
  }
  return "?";
}

const char* to_string(PartKind k) {
  switch (k) {
    case PartKind::outline: return "outline";
    case PartKind::attached: return "attached";
    case PartKind::tube: return "tube";
    case PartKind::raised: return "raised";
    case PartKind::hole: return "hole";
    case PartKind::filler: return "filler";
  }
  return "?";
}

namespace {

double length_of(const std::vector<Vec2>& pts) {
  double l = 0;
  for (std::size_t k = 1; k < pts.size(); ++k) l += distance(pts[k - 1], pts[k]);
  return l;
}

// Resampling of an open stroke: as resample(), and the last point is kept too (an open
// stroke's end is where it ends).
std::vector<Vec2> resample_open(const std::vector<Vec2>& pts, double irc) {
  std::vector<Vec2> out;
  for (const Vec2& p : pts)
    if (out.empty() || distance(out.back(), p) >= irc) out.push_back(p);
  if (!pts.empty() && out.size() > 1 && distance(out.back(), pts.back()) > 1e-9) {
    if (distance(out.back(), pts.back()) < 0.5 * irc) out.back() = pts.back();
    else out.push_back(pts.back());
  } else if (!pts.empty() && out.size() == 1 && distance(out.front(), pts.back()) > 0) {
    out.push_back(pts.back());
  }
  return out;
}

// Proper crossing of segments p0p1 and q0q1: the parameter along p and the point.
std::optional<std::pair<double, Vec2>> segment_crossing(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  const Vec2 r = p1 - p0, s = q1 - q0;
  const double den = cross(r, s);
  if (std::abs(den) < 1e-12) return std::nullopt;
  const double t = cross(q0 - p0, s) / den, u = cross(q0 - p0, r) / den;
  if (t <= 0 || t >= 1 || u <= 0 || u >= 1) return std::nullopt;
  return std::make_pair(t, p0 + t * r);
}

// One stroke or a chain of joined strokes, on its way to a part.
struct Piece {
  std::vector<int> ids;     // session stroke ids, in chain order
  std::vector<Vec2> pts;    // resampled, mesh frame
  bool eraser = false;
  bool closed = false;
  bool gap_closed = false;  // closed by a straight edge between its ends
  std::vector<std::string> notes;
};

// Closes a piece whose ends meet, nearly meet or overshoot each other: an overshoot (the
// stroke crosses its own beginning near both ends) is trimmed at the crossing; a gap of
// up to max(2·IRC, 20 % of the stroke's length) is closed by a straight edge — up to 35 %
// (`generous`, once no other stroke continues it) if that edge cuts through nothing.
void try_close(Piece& p, double irc, bool generous) {
  const std::size_t n = p.pts.size();
  if (n < 3) return;
  const double L = length_of(p.pts);
  // Arc length at each point, to tell "near the start" and "near the end".
  std::vector<double> at(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) at[k] = at[k - 1] + distance(p.pts[k - 1], p.pts[k]);
  const double reach = 0.3 * L;
  std::optional<std::tuple<std::size_t, std::size_t, Vec2>> best;
  for (std::size_t i = 0; i + 1 < n && at[i] <= reach; ++i)
    for (std::size_t j = n - 2; j > i + 1 && at[j + 1] >= L - reach; --j)
      if (auto x = segment_crossing(p.pts[i], p.pts[i + 1], p.pts[j], p.pts[j + 1])) {
        if (!best || (j - i) > (std::get<1>(*best) - std::get<0>(*best))) best = std::make_tuple(i, j, x->second);
        break;  // the outermost crossing for this i
      }
  if (best) {
    const auto [i, j, x] = *best;
    std::vector<Vec2> loop{x};
    for (std::size_t k = i + 1; k <= j; ++k) loop.push_back(p.pts[k]);
    const double trimmed = at[i] + (L - at[j + 1]);
    p.pts = std::move(loop);
    p.closed = true;
    if (trimmed > irc) p.notes.push_back(fmt::format("overshoot of {:.0f} px trimmed", trimmed));
    return;
  }
  // A gap: closed when small against the stroke (a U's mouth is a third of it; an arc,
  // a C or a V stays open) and the closing edge does not cut through the stroke.
  const double gap = distance(p.pts.front(), p.pts.back());
  if (gap > std::max(2 * irc, (generous ? 0.35 : 0.2) * L)) return;
  if (gap > std::max(2 * irc, 0.2 * L))
    for (std::size_t k = 1; k + 2 < n; ++k)
      if (segment_crossing(p.pts.back(), p.pts.front(), p.pts[k], p.pts[k + 1])) return;
  p.closed = true;
  p.gap_closed = gap > irc;
  if (gap > irc) p.notes.push_back(fmt::format("gap of {:.0f} px closed", gap));
}

// Where the end portions of two strokes cross (a roof line drawn past a wall, a wing
// over the body's line): the crossing's segment in each and the point. `a_end`: A's last
// portion (else its first); `b_start`: B's first portion (else its last).
struct EndCrossing {
  std::size_t ia, ib;
  Vec2 at;
};
std::optional<EndCrossing> end_crossing(const std::vector<Vec2>& A, bool a_end, const std::vector<Vec2>& B,
                                        bool b_start, double reach) {
  auto portion = [&](const std::vector<Vec2>& P, bool at_end) {
    // Segment indices k (P[k]→P[k+1]) within `reach` of the end, nearest to the end first.
    std::vector<std::size_t> ks;
    double walked = 0;
    const std::size_t n = P.size();
    for (std::size_t q = 0; q + 1 < n && walked <= reach; ++q) {
      const std::size_t k = at_end ? n - 2 - q : q;
      ks.push_back(k);
      walked += distance(P[k], P[k + 1]);
    }
    return ks;
  };
  const auto ka = portion(A, a_end), kb = portion(B, b_start);
  for (std::size_t i : ka)
    for (std::size_t j : kb)
      if (auto x = segment_crossing(A[i], A[i + 1], B[j], B[j + 1])) return EndCrossing{i, j, x->second};
  return std::nullopt;
}

// The nearest point on the region's outline to p.
Vec2 nearest_on(const Region& r, Vec2 p, double* dist = nullptr) {
  double best = std::numeric_limits<double>::max();
  Vec2 out = p;
  for (const Polygon& l : r.loops)
    for (std::size_t k = 0, n = l.size(); k < n; ++k) {
      const Vec2 a = l[k], d = l[(k + 1) % n] - a;
      const double len2 = d.x * d.x + d.y * d.y;
      const double t = len2 > 0 ? std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / len2, 0.0, 1.0) : 0.0;
      const Vec2 q = a + t * d;
      const double dd = distance(p, q);
      if (dd < best) best = dd, out = q;
    }
  if (dist) *dist = best;
  return out;
}

// A point `depth` inside the region from its outline point nearest to p (toward the
// region's side), so a stroke ending on or near a part reaches into it.
Vec2 into(const Region& r, Vec2 p, double depth) {
  if (r.contains(p)) return p;
  const Vec2 q = nearest_on(r, p);
  Vec2 d = q - p;
  double len = std::hypot(d.x, d.y);
  if (len < 1e-9) {  // on the outline: step toward the region's centre of mass
    Vec2 c{0, 0};
    std::size_t m = 0;
    for (const auto& l : r.loops)
      for (const Vec2& v : l) c = c + v, ++m;
    c = (1.0 / double(std::max<std::size_t>(m, 1))) * c;
    d = c - q;
    len = std::max(std::hypot(d.x, d.y), 1e-9);
  }
  return q + (depth / len) * d;
}

// A tube around a polyline: one capsule (a rectangle with round ends, 20 points) per
// segment, their union the region.
Region tube_region(const std::vector<Vec2>& line, double r) {
  Region out;
  auto capsule = [&](Vec2 a, Vec2 b) {
    Polygon c;
    Vec2 d = b - a;
    const double len = std::hypot(d.x, d.y);
    const double ang = len > 1e-9 ? std::atan2(d.y, d.x) : 0.0;
    for (int k = 0; k <= 9; ++k) {  // the cap around b, then around a
      const double t = ang - M_PI / 2 + M_PI * k / 9;
      c.push_back({b.x + r * std::cos(t), b.y + r * std::sin(t)});
    }
    for (int k = 0; k <= 9; ++k) {
      const double t = ang + M_PI / 2 + M_PI * k / 9;
      c.push_back({a.x + r * std::cos(t), a.y + r * std::sin(t)});
    }
    out.loops.push_back(std::move(c));
  };
  if (line.size() == 1) capsule(line[0], line[0]);
  for (std::size_t k = 0; k + 1 < line.size(); ++k) capsule(line[k], line[k + 1]);
  return out;
}

double region_area(const Region& r) {
  double a = 0;
  for (const auto& l : r.loops) a += std::abs(signed_area(l));
  return a;
}

std::string id_list(const std::vector<int>& ids, const char* sep) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : sep) + std::to_string(id);
  return s;
}

// Parts that cross each other enclose gaps nobody drew: a wing over a body, two tubes
// crossing. Holes of the domain (the union of the solid parts less the holes drawn on
// purpose) smaller than max((3·IRC)², (5 % of the drawing)²) are filled by a part of
// their own, grown into the parts around it so the surface passes over the gap.
void fill_small_holes(Silhouette& s, double irc, double D) {
  Domain d;
  for (const auto& p : s.parts) {
    if (p.kind == PartKind::hole) d.sub.push_back(&p.region);
    else if (p.kind != PartKind::raised) d.add.push_back(&p.region);
  }
  if (d.add.empty()) return;  // only raised parts and holes of parts that are not there
  double lx = std::numeric_limits<double>::max(), ly = lx, hx = -lx, hy = -lx;
  for (const Region* r : d.add)
    for (const auto& l : r->loops)
      for (const Vec2& v : l) lx = std::min(lx, v.x), ly = std::min(ly, v.y), hx = std::max(hx, v.x), hy = std::max(hy, v.y);
  if (!(hx >= lx && hy >= ly)) return;
  const double h = std::max(1.0, 0.25 * irc);  // raster spacing
  const int nx = static_cast<int>((hx - lx) / h) + 3, ny = static_cast<int>((hy - ly) / h) + 3;
  if (std::size_t(nx) * std::size_t(ny) > 64u << 20) return;  // absurd extents: leave it
  const double x0 = lx - h, y0 = ly - h;
  std::vector<std::uint8_t> in(std::size_t(nx) * ny, 0);
  std::vector<double> rows(static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j) rows[std::size_t(j)] = y0 + (j + 0.5) * h;
  d.crossings(rows, false, [&](std::size_t j, const std::vector<double>& xs) {
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int a = std::max(0, static_cast<int>(std::ceil((xs[k] - x0) / h - 0.5)));
      const int b = std::min(nx - 1, static_cast<int>(std::floor((xs[k + 1] - x0) / h - 0.5)));
      for (int i = a; i <= b; ++i) in[j * std::size_t(nx) + std::size_t(i)] = 1;
    }
  });
  // The background's pieces (4-connected, so a diagonal pinch of the parts keeps two
  // gaps apart); a piece that does not reach the raster's border is a hole. The piece
  // that reaches it (most of the raster) is flooded first from the border and never
  // listed: only the holes' cells are.
  const double limit = std::max(9 * irc * irc, 0.0025 * D * D);
  std::vector<std::uint8_t> seen(in.size(), 0);
  std::vector<std::size_t> stack, cells;
  auto flood = [&](std::size_t start, std::vector<std::size_t>* list) {
    stack.assign(1, start);
    seen[start] = 1;
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      if (list) list->push_back(k);
      const int i = static_cast<int>(k % nx), j = static_cast<int>(k / nx);
      const int ni[4] = {i + 1, i - 1, i, i}, nj[4] = {j, j, j + 1, j - 1};
      for (int q = 0; q < 4; ++q) {
        if (ni[q] < 0 || nj[q] < 0 || ni[q] >= nx || nj[q] >= ny) continue;
        const std::size_t m = std::size_t(nj[q]) * nx + ni[q];
        if (!in[m] && !seen[m]) seen[m] = 1, stack.push_back(m);
      }
    }
  };
  {
    // The piece at the border, by runs: each row's runs of background, joined (union–find)
    // to the runs of the row above that share a column with them.
    struct Run {
      int j, a, b;  // row, first and last column
    };
    std::vector<Run> runs;
    std::vector<std::size_t> parent, row_start(std::size_t(ny) + 1, 0);
    auto root = [&](std::size_t r) {
      while (parent[r] != r) r = parent[r] = parent[parent[r]];
      return r;
    };
    for (int j = 0; j < ny; ++j) {
      row_start[std::size_t(j)] = runs.size();
      const std::uint8_t* row = in.data() + std::size_t(j) * nx;
      for (int i = 0; i < nx;) {
        if (row[i]) {
          ++i;
          continue;
        }
        int e = i;
        while (e + 1 < nx && !row[e + 1]) ++e;
        runs.push_back({j, i, e});
        parent.push_back(parent.size());
        i = e + 1;
      }
    }
    row_start[std::size_t(ny)] = runs.size();
    for (std::size_t j = 1; j < std::size_t(ny); ++j)
      for (std::size_t r = row_start[j], u = row_start[j - 1]; r < row_start[j + 1]; ++r) {
        while (u < row_start[j] && runs[u].b < runs[r].a) ++u;
        for (std::size_t v = u; v < row_start[j] && runs[v].a <= runs[r].b; ++v) parent[root(r)] = root(v);
      }
    std::vector<std::uint8_t> at_border(runs.size(), 0);
    for (std::size_t r = 0; r < runs.size(); ++r)
      if (runs[r].j == 0 || runs[r].j == ny - 1 || runs[r].a == 0 || runs[r].b == nx - 1) at_border[root(r)] = 1;
    for (std::size_t r = 0; r < runs.size(); ++r)
      if (at_border[root(r)])
        std::fill_n(&seen[std::size_t(runs[r].j) * nx + std::size_t(runs[r].a)], runs[r].b - runs[r].a + 1, 1);
  }
  for (std::size_t start = 0; start < in.size(); ++start) {
    if (in[start] || seen[start]) continue;
    cells.clear();
    flood(start, &cells);
    const double area = double(cells.size()) * h * h;
    if (area >= limit) {
      // A larger area is filled only when open strokes alone enclose it (a house drawn as
      // lines: its walls and roof); one an outline helps enclose (a mug's handle) is a hole.
      bool only_tubes = true;
      std::size_t probes = 0;
      for (std::size_t q = 0; q < cells.size() && only_tubes; q += 1 + cells.size() / 256) {
        const std::size_t k = cells[q];
        const int i = static_cast<int>(k % nx), j = static_cast<int>(k / nx);
        const int ni[4] = {i + 1, i - 1, i, i}, nj[4] = {j, j, j + 1, j - 1};
        for (int e = 0; e < 4 && only_tubes; ++e) {
          if (ni[e] < 0 || nj[e] < 0 || ni[e] >= nx || nj[e] >= ny || !in[std::size_t(nj[e]) * nx + ni[e]]) continue;
          const Vec2 c{x0 + (ni[e] + 0.5) * h, y0 + (nj[e] + 0.5) * h};
          for (const auto& part : s.parts)
            if (part.kind != PartKind::tube && part.kind != PartKind::filler && part.kind != PartKind::hole &&
                part.region.contains(c))
              only_tubes = false;
          ++probes;
        }
      }
      if (!only_tubes || probes == 0) continue;
      ++s.report.enclosed_areas;
    }
    // A hole drawn on purpose is not a gap.
    const std::size_t mid = cells[cells.size() / 2];
    const Vec2 c{x0 + (double(mid % nx) + 0.5) * h, y0 + (double(mid / nx) + 0.5) * h};
    bool drawn = false;
    for (const Region* r : d.sub) drawn = drawn || r->contains(c);
    if (drawn) continue;
    // The gap's rows as rectangles, grown by m into the parts around.
    const double m = std::clamp(0.5 * std::sqrt(area), 2 * h, std::max(2 * h, 0.03 * D));
    std::sort(cells.begin(), cells.end());
    DrawingPart filler;
    filler.kind = PartKind::filler;
    for (std::size_t k = 0; k < cells.size();) {
      std::size_t e = k;
      while (e + 1 < cells.size() && cells[e + 1] == cells[e] + 1 && cells[e + 1] / nx == cells[k] / nx) ++e;
      const double ax = x0 + double(cells[k] % nx) * h - m, bx = x0 + double(cells[e] % nx + 1) * h + m;
      const double ay = y0 + double(cells[k] / nx) * h - m, by = ay + h + 2 * m;
      filler.region.loops.push_back({{ax, ay}, {bx, ay}, {bx, by}, {ax, by}});
      k = e + 1;
    }
    s.parts.push_back(std::move(filler));
    ++s.report.filled_gaps;
  }
}

// What the stages of extract_silhouette share: the options, the drawing's size, the
// result so far and what each stroke became.
struct Reading {
  const SilhouetteOptions& opt;
  double irc = 0;
  double D = 1;  // the drawing's size (its bounding box's diagonal), px
  Silhouette& out;
  std::vector<StrokeMeaning> meaning;
  std::map<int, std::size_t> slot;  // stroke id → index in `meaning`
};

// A silhouette stroke in the mesh frame.
struct Raw {
  int id;
  bool eraser;
  std::vector<Vec2> pts;
};

// The silhouette strokes, mesh frame, and the drawing's size D.
std::vector<Raw> silhouette_strokes(const Session& session, CanvasSize canvas, SilhouetteReport& report, double& D) {
  std::vector<Raw> raws;
  double lx = std::numeric_limits<double>::max(), ly = lx, hx = -lx, hy = -lx;
  for (const Stroke& st : session.strokes) {
    if (st.phase != Phase::silhouette || st.samples.empty()) continue;
    const CanvasMapping map = canvas_mapping(session.device(st.device), canvas);
    Raw r{st.id, st.tool == Tool::eraser, {}};
    r.pts.reserve(st.samples.size());
    for (const Sample& smp : st.samples) {
      const Vec2 c = map(smp.x, smp.y);
      if (!std::isfinite(c.x) || !std::isfinite(c.y)) throw ModelError("silhouette has a non-finite coordinate");
      const Vec2 m = canvas_to_mesh(c, canvas);
      r.pts.push_back(m);
      lx = std::min(lx, m.x), ly = std::min(ly, m.y), hx = std::max(hx, m.x), hy = std::max(hy, m.y);
    }
    report.raw_points += r.pts.size();
    raws.push_back(std::move(r));
  }
  report.strokes = raws.size();
  if (raws.empty()) throw ModelError("session has no silhouette stroke");
  D = std::max(1.0, std::hypot(hx - lx, hy - ly));

  return raws;
}

// Dots and taps: smaller than IRC or 1.5 % of the drawing.
std::vector<Piece> drop_dots(const std::vector<Raw>& raws, Reading& rd) {
  const double irc = rd.irc, D = rd.D;
  const SilhouetteOptions& opt = rd.opt;
  Silhouette& out = rd.out;
  auto& meaning = rd.meaning;
  auto& slot = rd.slot;
  std::vector<Piece> pieces;
  for (const Raw& r : raws) {
    double bx = std::numeric_limits<double>::max(), by = bx, tx = -bx, ty = -bx;
    for (const Vec2& p : r.pts) bx = std::min(bx, p.x), by = std::min(by, p.y), tx = std::max(tx, p.x), ty = std::max(ty, p.y);
    const double size = std::hypot(tx - bx, ty - by);
    if (size < std::max(irc, 0.015 * D)) {
      auto& m = meaning[slot[r.id]];
      m.role = StrokeRole::dot;
      m.note = fmt::format("a dot of {:.0f} px: ignored", size);
      continue;
    }
    Piece p;
    p.ids = {r.id};
    p.eraser = r.eraser;
    p.pts = resample_open(r.pts, irc);
    out.report.resampled_points += p.pts.size();
    try_close(p, irc, false);
    if (opt.close_last && &r == &raws.back() && p.pts.size() >= 3) p.closed = true;
    pieces.push_back(std::move(p));
  }

  return pieces;
}

// Open strokes whose ends meet are one outline drawn in several strokes: join the
// closest ends first, up to max(2·IRC, min(8 % of the drawing, 30 % of the shorter));
// ends that cross each other (overshoots) join at the crossing, their tails trimmed.
void join_ends(std::vector<Piece>& pieces, double irc, double D) {
  // closest ends first, up to max(2·IRC, min(8 % of the drawing, 30 % of the shorter));
  // ends that cross each other (overshoots) join at the crossing, their tails trimmed.
  while (true) {
    double best = std::numeric_limits<double>::max();
    std::size_t ba = 0, bb = 0;
    bool a_end = true, b_start = true;
    std::optional<EndCrossing> bx;
    for (std::size_t a = 0; a < pieces.size(); ++a)
      for (std::size_t b = a + 1; b < pieces.size(); ++b) {
        const Piece &A = pieces[a], &B = pieces[b];
        if (A.closed || B.closed || A.eraser != B.eraser || A.pts.size() < 2 || B.pts.size() < 2) continue;
        const double la = length_of(A.pts), lb = length_of(B.pts);
        const double tol = std::max(2 * irc, std::min(0.08 * D, 0.3 * std::min(la, lb)));
        for (bool ae : {true, false})
          for (bool bs : {true, false}) {
            const double d = distance(ae ? A.pts.back() : A.pts.front(), bs ? B.pts.front() : B.pts.back());
            if (d <= tol && d < best) best = d, ba = a, bb = b, a_end = ae, b_start = bs, bx.reset();
            // Ends that reach a closed outline are on it (a handle's end over a mug's side),
            // not continuing one another.
            auto near_closed = [&](Vec2 e) {
              for (const Piece& q : pieces)
                if (q.closed)
                  for (const Vec2& v : q.pts)
                    if (distance(v, e) <= std::max(2 * irc, 0.04 * D)) return true;
              return false;
            };
            if (best > 0 && !near_closed(ae ? A.pts.back() : A.pts.front()) &&
                !near_closed(bs ? B.pts.front() : B.pts.back())) {
              const double reach = std::min({0.25 * la, 0.25 * lb, 0.1 * D});
              if (auto x = end_crossing(A.pts, ae, B.pts, bs, reach)) best = 0, ba = a, bb = b, a_end = ae, b_start = bs, bx = x;
            }
          }
      }
    if (best == std::numeric_limits<double>::max()) break;
    Piece& A = pieces[ba];
    Piece B = std::move(pieces[bb]);
    pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(bb));
    if (bx) {  // trim both at the crossing: A up to its segment, then the point, then B from its segment on
      std::vector<Vec2> a_pts = a_end ? std::vector<Vec2>(A.pts.begin(), A.pts.begin() + static_cast<std::ptrdiff_t>(bx->ia + 1))
                                      : std::vector<Vec2>(A.pts.rbegin(), A.pts.rend() - static_cast<std::ptrdiff_t>(bx->ia + 1));
      std::vector<Vec2> b_pts = b_start ? std::vector<Vec2>(B.pts.begin() + static_cast<std::ptrdiff_t>(bx->ib + 1), B.pts.end())
                                        : std::vector<Vec2>(B.pts.rbegin() + static_cast<std::ptrdiff_t>(B.pts.size() - 1 - bx->ib), B.pts.rend());
      if (!a_end) std::reverse(A.ids.begin(), A.ids.end());
      if (!b_start) std::reverse(B.ids.begin(), B.ids.end());
      a_pts.push_back(bx->at);
      a_pts.insert(a_pts.end(), b_pts.begin(), b_pts.end());
      A.pts = std::move(a_pts);
      A.notes.push_back("joined where they cross");
    } else {
      if (!a_end) std::reverse(A.pts.begin(), A.pts.end()), std::reverse(A.ids.begin(), A.ids.end());
      if (!b_start) std::reverse(B.pts.begin(), B.pts.end()), std::reverse(B.ids.begin(), B.ids.end());
      A.pts.insert(A.pts.end(), B.pts.begin(), B.pts.end());
      if (best > irc) A.notes.push_back(fmt::format("joined across {:.0f} px", best));
    }
    A.ids.insert(A.ids.end(), B.ids.begin(), B.ids.end());
    for (auto& n : B.notes) A.notes.push_back(std::move(n));
    try_close(A, irc, false);
  }
  for (Piece& p : pieces)
    if (!p.closed) try_close(p, irc, true);

}

// The closed pieces as regions, and the open ones.
struct Shapes {
  struct Closed {
    std::size_t piece;
    Region region;
    double area;
  };
  std::vector<Closed> closed;
  std::vector<std::size_t> open;
  std::map<std::size_t, std::size_t> outline_loops_of;  // piece → loops before the bridges
};

// Closed pieces → regions: split at self-crossings into simple loops, the union of
// which is the part (a curl or a loop at a crossing fills, never punches a hole);
// slivers below max(IRC², 1 % of the largest loop) dropped.
Shapes closed_regions(std::vector<Piece>& pieces, Reading& rd) {
  const double irc = rd.irc, D = rd.D;
  Silhouette& out = rd.out;
  // which is the part (a curl or a loop at a crossing fills, never punches a hole);
  // slivers below max(IRC², 1 % of the largest loop) dropped.
  Shapes shapes;
  auto& closed = shapes.closed;
  auto& open = shapes.open;
  auto& outline_loops_of = shapes.outline_loops_of;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    Piece& p = pieces[k];
    if (!p.closed) {
      open.push_back(k);
      continue;
    }
    Polygon poly = p.pts;
    while (poly.size() > 3 && distance(poly.back(), poly.front()) < 0.5 * irc) poly.pop_back();
    out.report.crossings += self_crossings(poly).size();
    auto loops = split_at_crossings(poly);
    double largest = 0;
    for (const auto& l : loops) largest = std::max(largest, std::abs(signed_area(l)));
    Region r;
    for (auto& l : loops) {
      if (l.size() >= 3 && std::abs(signed_area(l)) >= std::max(irc * irc, 0.01 * largest))
        r.loops.push_back(std::move(l));
      else
        ++out.report.dropped_loops;
    }
    if (r.loops.empty()) {  // a closed scribble with no area: a line after all
      p.closed = false;
      open.push_back(k);
      continue;
    }
    // Loops of one stroke that meet only at a crossing (an octopus's tentacles drawn in one
    // line, a figure eight) are one object: a small disk at the crossing joins them.
    const double bridge = std::max(0.5 * irc, 0.01 * D);
    const std::size_t simple = r.loops.size();
    outline_loops_of[k] = simple;
    for (std::size_t i = 0; i < simple; ++i)
      for (std::size_t j = i + 1; j < simple; ++j) {
        if (loops_overlap(r.loops[i], r.loops[j])) continue;
        for (const Vec2& v : r.loops[i]) {
          bool shared = false;
          for (const Vec2& w : r.loops[j]) shared = shared || distance(v, w) < 1e-6;
          if (!shared) continue;
          Polygon disk;
          for (int q = 0; q < 16; ++q)
            disk.push_back({v.x + bridge * std::cos(2 * M_PI * q / 16), v.y + bridge * std::sin(2 * M_PI * q / 16)});
          r.loops.push_back(std::move(disk));
          break;
        }
      }
    const double area = region_area(r);
    closed.push_back({k, std::move(r), area});
  }

  return shapes;
}

// Closed outlines by containment: the smallest larger outline holding 90 % of one's
// points is the part it is in (a raised part, or a hole when drawn with the eraser or
// with --inner holes — unless smaller than a brush: then raised).
void parts_by_containment(std::vector<Piece>& pieces, Shapes& shapes, Reading& rd) {
  const double irc = rd.irc, D = rd.D;
  const SilhouetteOptions& opt = rd.opt;
  Silhouette& out = rd.out;
  auto& meaning = rd.meaning;
  auto& slot = rd.slot;
  auto& closed = shapes.closed;
  auto& outline_loops_of = shapes.outline_loops_of;
  // points is the part it is in (a raised part, or a hole when drawn with the eraser or
  // with --inner holes — unless smaller than a brush: then raised).
  std::vector<std::size_t> by_area(closed.size());
  for (std::size_t k = 0; k < by_area.size(); ++k) by_area[k] = k;
  std::stable_sort(by_area.begin(), by_area.end(), [&](std::size_t a, std::size_t b) { return closed[a].area > closed[b].area; });
  std::vector<int> part_of_closed(closed.size(), -1);
  const double brush = std::max(3 * irc, 0.03 * D);
  for (std::size_t rank = 0; rank < by_area.size(); ++rank) {
    const std::size_t c = by_area[rank];
    const Shapes::Closed& C = closed[c];
    int container = -1;
    for (std::size_t r2 = 0; r2 < rank; ++r2) {
      const std::size_t o = by_area[r2];
      if (part_of_closed[o] < 0) continue;
      std::size_t total = 0, in = 0;
      for (const auto& l : C.region.loops)
        for (const Vec2& v : l) ++total, in += closed[o].region.contains(v);
      if (in >= 0.9 * double(total) && (container < 0 || closed[o].area < closed[static_cast<std::size_t>(container)].area))
        container = static_cast<int>(o);
    }
    Piece& P = pieces[C.piece];
    DrawingPart part;
    part.region = C.region;
    part.strokes = P.ids;
    part.outline_loops = outline_loops_of.count(C.piece) ? outline_loops_of[C.piece] : C.region.loops.size();
    PartKind kind = PartKind::outline;
    if (container >= 0) {
      const DrawingPart& host = out.parts[static_cast<std::size_t>(part_of_closed[static_cast<std::size_t>(container)])];
      if (host.kind == PartKind::hole) {
        // An island in a hole stands on its own; an eraser outline in a hole cuts its part.
        kind = P.eraser ? PartKind::hole : PartKind::outline;
        part.parent = P.eraser ? host.parent : part_of_closed[static_cast<std::size_t>(container)];
      } else {
        const bool small = C.area < brush * brush;
        kind = P.eraser || (opt.inner_holes && !small) ? PartKind::hole : PartKind::raised;
        part.parent = part_of_closed[static_cast<std::size_t>(container)];
      }
    } else if (P.gap_closed && !P.eraser) {
      // Closed by a straight edge whose ends are both on a larger part: a leg, an ear
      // closed against that part (the edge lies on it).
      const double touch_px = std::max(2 * irc, 0.04 * D);
      for (std::size_t r2 = 0; r2 < rank && kind == PartKind::outline; ++r2) {
        const int q = part_of_closed[by_area[r2]];
        if (q < 0 || out.parts[static_cast<std::size_t>(q)].kind != PartKind::outline) continue;
        const Region& host = out.parts[static_cast<std::size_t>(q)].region;
        double da = 0, db = 0;
        if (!host.contains(P.pts.front())) nearest_on(host, P.pts.front(), &da);
        if (!host.contains(P.pts.back())) nearest_on(host, P.pts.back(), &db);
        if (da <= touch_px && db <= touch_px) kind = PartKind::attached, part.parent = q;
      }
    } else if (P.eraser) {
      for (int id : P.ids) {
        auto& m = meaning[slot[id]];
        m.role = StrokeRole::dot;
        m.note = "an eraser outline on no part: ignored";
      }
      continue;
    }
    part.kind = kind;
    part_of_closed[c] = static_cast<int>(out.parts.size());
    if (kind == PartKind::attached) P.notes.push_back(fmt::format("closed against part {}", part.parent));
    const int index = static_cast<int>(out.parts.size());
    for (int id : P.ids) {
      auto& m = meaning[slot[id]];
      m.part = index;
      m.role = kind == PartKind::hole       ? StrokeRole::hole
               : kind == PartKind::raised   ? StrokeRole::raised
               : kind == PartKind::attached ? StrokeRole::attached
               : P.ids.size() > 1           ? StrokeRole::joined
                                            : StrokeRole::outline;
      std::vector<std::string> notes = P.notes;
      if (P.ids.size() > 1) notes.insert(notes.begin(), "strokes " + id_list(P.ids, "+") + " joined");
      if (kind == PartKind::raised || kind == PartKind::hole) notes.push_back(fmt::format("in part {}", part.parent));
      for (const auto& n : notes) m.note += (m.note.empty() ? "" : "; ") + n;
    }
    out.parts.push_back(std::move(part));
  }
}

// Open strokes: inside a part (80 % of the points) a groove; with both ends on a part,
// an attached part closed against it; with one end or none, a tube.
void open_strokes(std::vector<Piece>& pieces, const std::vector<std::size_t>& open, Reading& rd) {
  const double irc = rd.irc, D = rd.D;
  Silhouette& out = rd.out;
  auto& meaning = rd.meaning;
  auto& slot = rd.slot;
  // an attached part closed against it; with one end or none, a tube.
  const std::size_t solid_parts = out.parts.size();
  const double touch = std::max(2 * irc, 0.04 * D);
  for (std::size_t k : open) {
    Piece& P = pieces[k];
    const double L = length_of(P.pts);
    auto note_all = [&](StrokeRole role, int part, const std::string& note) {
      for (int id : P.ids) {
        auto& m = meaning[slot[id]];
        m.role = role, m.part = part;
        std::string all = P.ids.size() > 1 ? "strokes " + id_list(P.ids, "+") + " joined" : "";
        for (const auto& n : P.notes) all += (all.empty() ? "" : "; ") + n;
        if (!note.empty()) all += (all.empty() ? "" : "; ") + note;
        m.note = all;
      }
    };
    // The innermost part (smallest) holding most of the stroke.
    int host = -1;
    double host_area = std::numeric_limits<double>::max();
    for (std::size_t q = 0; q < solid_parts; ++q) {
      const DrawingPart& part = out.parts[q];
      if (part.kind == PartKind::hole) continue;
      std::size_t in = 0;
      for (const Vec2& v : P.pts) in += part.region.contains(v);
      const double a = region_area(part.region);
      if (in >= 0.8 * double(P.pts.size()) && a < host_area) host = static_cast<int>(q), host_area = a;
    }
    if (host >= 0 && !P.eraser) {
      GrooveLine g;
      g.points = P.pts;
      g.width_px = std::clamp(0.02 * D, 4.0, 16.0);
      out.grooves.push_back(std::move(g));
      note_all(StrokeRole::groove, host, fmt::format("a groove on part {}", host));
      continue;
    }
    if (P.eraser) {
      note_all(StrokeRole::dot, -1, "an open eraser stroke: ignored (an eraser outline makes a hole)");
      continue;
    }
    // Which part each end is on or near.
    auto end_on = [&](Vec2 e) {
      int best = -1;
      double best_d = touch;
      for (std::size_t q = 0; q < solid_parts; ++q) {
        const DrawingPart& part = out.parts[q];
        if (part.kind == PartKind::hole) continue;
        double d = 0;
        if (part.region.contains(e)) d = 0;
        else nearest_on(part.region, e, &d);
        if (d <= best_d) best = static_cast<int>(q), best_d = d;
      }
      return best;
    };
    const int a = end_on(P.pts.front()), b = end_on(P.pts.back());
    const double r = std::clamp(0.05 * L, 4.0, std::max(4.0, 0.025 * D));
    if (a >= 0 && a == b) {
      // Closed against the part (Monster Mash): the stroke and the straight edge between
      // its ends, which lies on the part; the ends reach into the part.
      const Region& host_region = out.parts[static_cast<std::size_t>(a)].region;
      Polygon loop;
      loop.push_back(into(host_region, P.pts.front(), r));
      loop.insert(loop.end(), P.pts.begin(), P.pts.end());
      loop.push_back(into(host_region, P.pts.back(), r));
      Region region;
      for (auto& l : split_at_crossings(loop))
        if (l.size() >= 3 && std::abs(signed_area(l)) >= irc * irc) region.loops.push_back(std::move(l));
      if (!region.loops.empty()) {
        DrawingPart part;
        part.kind = PartKind::attached;
        part.region = std::move(region);
        part.parent = a;
        part.strokes = P.ids;
        note_all(StrokeRole::attached, static_cast<int>(out.parts.size()), fmt::format("closed against part {}", a));
        out.parts.push_back(std::move(part));
        continue;
      }
    }
    // A tube, reaching into the part its end is on.
    std::vector<Vec2> line = P.pts;
    if (a >= 0) line.insert(line.begin(), into(out.parts[static_cast<std::size_t>(a)].region, line.front(), r));
    if (b >= 0) line.push_back(into(out.parts[static_cast<std::size_t>(b)].region, line.back(), r));
    DrawingPart part;
    part.kind = PartKind::tube;
    part.region = tube_region(line, r);
    part.parent = a >= 0 ? a : b;
    part.strokes = P.ids;
    note_all(StrokeRole::tube, static_cast<int>(out.parts.size()),
             part.parent >= 0 ? fmt::format("{:.0f} px thick, from part {}", 2 * r, part.parent)
                              : fmt::format("{:.0f} px thick", 2 * r));
    out.parts.push_back(std::move(part));
  }
}

}  // namespace

Silhouette extract_silhouette(const Session& session, CanvasSize canvas, const SilhouetteOptions& opt) {
  const double irc = opt.irc_px;
  if (!std::isfinite(irc) || irc <= 0) throw ModelError("IRC must be a positive number of pixels");
  Silhouette out;
  double D = 1;
  const std::vector<Raw> raws = silhouette_strokes(session, canvas, out.report, D);
  Reading rd{opt, irc, D, out, {}, {}};
  rd.meaning.resize(raws.size());
  for (std::size_t k = 0; k < raws.size(); ++k) rd.meaning[k].stroke = raws[k].id, rd.slot[raws[k].id] = k;

  std::vector<Piece> pieces = drop_dots(raws, rd);
  join_ends(pieces, irc, D);
  Shapes shapes = closed_regions(pieces, rd);
  parts_by_containment(pieces, shapes, rd);
  open_strokes(pieces, shapes.open, rd);

  fill_small_holes(out, irc, D);
  out.strokes = std::move(rd.meaning);
  if (out.parts.empty()) {
    std::size_t dots = 0;
    for (const auto& m : out.strokes) dots += m.role == StrokeRole::dot;
    throw ModelError(fmt::format("nothing to inflate: the silhouette's {} stroke{} {} dots or ignored eraser strokes",
                                 dots, dots == 1 ? "" : "s", dots == 1 ? "is one of the" : "are all"));
  }
  for (auto& part : out.parts) {
    if (part.outline_loops == 0) part.outline_loops = part.region.loops.size();
    for (std::size_t k = 0; k < part.outline_loops && k < part.region.loops.size(); ++k)
      out.loops.push_back(part.region.loops[k]);
  }
  return out;
}

std::string describe(const Silhouette& s) {
  const std::size_t parts = s.parts.size() - s.report.filled_gaps;
  std::string text = fmt::format("{} stroke{} → {} part{}", s.strokes.size(), s.strokes.size() == 1 ? "" : "s", parts,
                                 parts == 1 ? "" : "s");
  std::string list;
  for (std::size_t k = 0; k < s.parts.size(); ++k)
    if (s.parts[k].kind != PartKind::filler)
      list += fmt::format("{}{} ({})", list.empty() ? ": " : ", ", to_string(s.parts[k].kind),
                          id_list(s.parts[k].strokes, "+"));
  text += list;
  const std::size_t gaps = s.report.filled_gaps - s.report.enclosed_areas;
  if (s.report.enclosed_areas)
    text += fmt::format("; {} area{} the lines enclose filled", s.report.enclosed_areas, s.report.enclosed_areas == 1 ? "" : "s");
  if (gaps) text += fmt::format("; {} gap{} between parts filled", gaps, gaps == 1 ? "" : "s");
  std::vector<int> grooves, dots;
  for (const auto& m : s.strokes) {
    if (m.role == StrokeRole::groove) grooves.push_back(m.stroke);
    if (m.role == StrokeRole::dot) dots.push_back(m.stroke);
  }
  if (!grooves.empty()) text += fmt::format("; {} groove{} ({})", grooves.size(), grooves.size() == 1 ? "" : "s", id_list(grooves, ", "));
  if (!dots.empty()) text += fmt::format("; {} ignored ({})", dots.size(), id_list(dots, ", "));
  return text;
}

std::vector<PartShape> part_shapes(const std::vector<DrawingPart>& parts) {
  std::vector<PartShape> out;
  for (const auto& p : parts) {
    PartShape s;
    s.region = p.region;
    s.kind = p.kind == PartKind::raised ? PartShape::Kind::raised
             : p.kind == PartKind::hole ? PartShape::Kind::hole
                                        : PartShape::Kind::solid;
    // A solid part keeps its parent only when it is an island in a hole.
    const bool island = s.kind == PartShape::Kind::solid && p.parent >= 0 &&
                        parts[static_cast<std::size_t>(p.parent)].kind == PartKind::hole;
    s.parent = s.kind != PartShape::Kind::solid || island ? p.parent : -1;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace sketch
