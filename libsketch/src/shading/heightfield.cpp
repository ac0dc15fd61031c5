#include "sketch/shading/heightfield.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <tuple>

#include "../group_by.hpp"
#include "../halves.hpp"
#include "../internal.hpp"

namespace sketch {

namespace {

// The pixels whose centres lie inside: each row's scanline through the pixel centres, in
// the mesh frame (y up) — `crossings(at, each)` gives every row's crossings at once.
// Over the window's pixels only (clipped to the canvas): pixel (x, y) of the mask is canvas
// pixel (window.x0 + x, window.y0 + y).
template <class Crossings>
Image mask_of(CanvasSize canvas, PixelBox window, Crossings crossings) {
  window = clipped(window, canvas.width, canvas.height);
  if (window.x1 < window.x0 || window.y1 < window.y0) return {};
  Image mask(window.x1 - window.x0 + 1, window.y1 - window.y0 + 1, 0.0f);
  // The scanlines ascending (bottom row first), as the crossings want them.
  std::vector<double> at(std::size_t(mask.height));
  for (int row = window.y0; row <= window.y1; ++row) at[std::size_t(window.y1 - row)] = canvas.height - (row + 0.5);
  crossings(std::span<const double>(at), [&](std::size_t line, const std::vector<double>& xs) {
    const int row = window.y1 - static_cast<int>(line) - window.y0;
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int x0 = std::max(window.x0, static_cast<int>(std::ceil(xs[k] - 0.5)));
      const int x1 = std::min(window.x1, static_cast<int>(std::floor(xs[k + 1] - 0.5)));
      for (int x = x0; x <= x1; ++x) mask.at(x - window.x0, row) = 1.0f;
    }
  });
  return mask;
}

}  // namespace

Image silhouette_mask(const std::vector<Polygon>& loops, CanvasSize canvas) {
  return mask_of(canvas, {0, 0, canvas.width - 1, canvas.height - 1}, [&](std::span<const double> at, const EachLine& each) {
    const LineCrossings lines(loops, at, false);
    std::vector<double> xs;
    for (std::size_t k = 0; k < lines.lines(); ++k) {
      const std::span<const double> c = lines.line(k);
      xs.assign(c.begin(), c.end());
      each(k, xs);
    }
  });
}

Image silhouette_mask(const std::vector<DrawingPart>& parts, CanvasSize canvas) {
  return silhouette_mask(parts, canvas, {0, 0, canvas.width - 1, canvas.height - 1});
}

Image silhouette_mask(const std::vector<DrawingPart>& parts, CanvasSize canvas, PixelBox window) {
  Domain d;
  for (const auto& p : parts) (p.kind == PartKind::hole ? d.sub : d.add).push_back(&p.region);
  return mask_of(canvas, window, [&](std::span<const double> at, const EachLine& each) { d.crossings(at, false, each); });
}

namespace {

// 1D squared distance transform of f (Felzenszwalb & Huttenlocher 2012, "Distance
// Transforms of Sampled Functions"); f here is finite (squared column distances).

void dt1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  constexpr double lo = -1e13, hi = 1e13;  // beyond any parabola intersection here
  int k = 0;
  v[0] = 0;
  z[0] = lo;
  z[1] = hi;
  auto meet = [&](int q, int r) { return ((f[q] + double(q) * q) - (f[r] + double(r) * r)) / (2.0 * (q - r)); };
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) s = meet(q, v[--k]);
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = hi;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

// Computed on the inside pixels' bounding box grown by one pixel (clamped to the canvas):
// every pixel beyond it is outside, and for a pixel in the box the nearest outside pixel
// is never farther than that ring (clamping any outside pixel's coordinates to the ring
// brings it no farther away), so the result is the whole canvas's transform, exactly.
Image distance_to_outside(const Image& mask) {
  const int W = mask.width, H = mask.height;
  int bx0 = W, by0 = H, bx1 = -1, by1 = -1;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (mask.pixels[std::size_t(y) * W + x] > 0.5f)
        bx0 = std::min(bx0, x), bx1 = std::max(bx1, x), by0 = std::min(by0, y), by1 = std::max(by1, y);
  Image out(W, H, 0.0f);
  if (bx1 < bx0) return out;
  bx0 = std::max(0, bx0 - 1), by0 = std::max(0, by0 - 1), bx1 = std::min(W - 1, bx1 + 1), by1 = std::min(H - 1, by1 + 1);
  const int w = bx1 - bx0 + 1, h = by1 - by0 + 1;
  // Columns first. On a mask the 1D transform is the squared distance to the column's
  // nearest outside pixel (pixels beyond the box count as outside), found by a pass down
  // and a pass up over whole rows at a time (Meijster et al. 2000's first phase): the same
  // integers as dt1d's envelope would give, in row order rather than down each column.
  std::vector<double> grid(std::size_t(w) * h);
  std::vector<int> run(std::size_t(w), 0);  // rows since the last outside pixel, going down
  for (int y = 0; y < h; ++y) {
    const float* m = &mask.pixels[std::size_t(y + by0) * W + bx0];
    for (int x = 0; x < w; ++x) run[x] = m[x] > 0.5f ? run[x] + 1 : 0;
    for (int x = 0; x < w; ++x) grid[std::size_t(y) * w + x] = run[x];
  }
  std::fill(run.begin(), run.end(), 0);
  for (int y = h - 1; y >= 0; --y) {
    double* g = &grid[std::size_t(y) * w];
    for (int x = 0; x < w; ++x) {
      run[x] = g[x] > 0 ? run[x] + 1 : 0;
      const double near = std::min(g[x], double(run[x]));
      g[x] = near * near;
    }
  }
  // Then rows, on those squared distances. Pixels beyond the canvas count as outside: pad
  // with one zero (f's ends, which the rows never write).
  std::vector<double> f(std::size_t(w) + 2, 0.0), d(std::size_t(w) + 2), z(std::size_t(w) + 3);
  std::vector<int> v(std::size_t(w) + 2);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) f[x + 1] = grid[std::size_t(y) * w + x];
    dt1d(f, d, v, z);
    for (int x = 0; x < w; ++x) out.pixels[std::size_t(y + by0) * W + x + bx0] = static_cast<float>(std::sqrt(d[x + 1]));
  }
  return out;
}

std::shared_ptr<const Image> blank_depth(CanvasSize c, const SfsParams& sfs) {
  struct Entry {
    CanvasSize c;
    SfsParams sfs;
    std::shared_ptr<const Image> z;
  };
  static std::mutex mutex;
  static std::vector<Entry> cache;  // the last few, newest last
  const std::lock_guard<std::mutex> lock(mutex);
  for (const Entry& e : cache)
    if (e.c.width == c.width && e.c.height == c.height && e.sfs == sfs) return e.z;
  // Blank paper is uniform, and so is every sweep of it: row 0 and column 0 are their own
  // neighbours (p = q = 0) and every other pixel's neighbours have its own value, so p and
  // q stay exactly 0 and each pixel runs the same recurrence. One row of it, long enough
  // for the vectorized loop and its remainder, gives the canvas's value (checked: every
  // pixel of the row the same, or the whole canvas is solved).
  std::shared_ptr<const Image> z;
  const Image row = SfsSolver{}.solve(Image(67, 1, 1.0f), sfs);
  if (std::all_of(row.pixels.begin(), row.pixels.end(), [&](float v) { return v == row.pixels[0]; }))
    z = std::make_shared<const Image>(c.width, c.height, row.pixels[0]);
  else
    z = std::make_shared<const Image>(SfsSolver{}.solve(Image(c.width, c.height, 1.0f), sfs));
  if (cache.size() >= 4) cache.erase(cache.begin());
  cache.push_back({c, sfs, z});
  return z;
}

FieldWindow height_field_window(const Image& canvas, const SfsParams& sfs, PixelBox ink) {
  FieldWindow out;
  ink = clipped(ink, canvas.width, canvas.height);
  // The ink's own bounding box, inside the one given.
  int x0 = canvas.width, y0 = canvas.height, x1 = -1, y1 = -1;
  for (int y = ink.y0; y <= ink.y1; ++y)
    for (int x = ink.x0; x <= ink.x1; ++x) {
      const float v = canvas.at(x, y);
      if (!(v >= 0.0f && v <= 1.0f)) throw SfsError("brightness must be in [0, 1] (NaN or out of range found)");
      if (v < 1.0f) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
  if (x1 < 0 || sfs.iterations == 0) return out;
  // Only a window of the canvas can differ from blank paper, whose depth is one value
  // everywhere (blank_depth): each sweep reads a pixel's left and upper neighbours, so ink
  // reaches `iterations` pixels right and down, and nothing left of it or above. Blank
  // columns left of the ink and rows above it stay at blank paper's value, which is what
  // the window's own column 0 and row 0 (p = q = 0) do too: the window solved alone, from
  // one pixel left of and above the ink, gives the depth the whole canvas's solve gives
  // there — for a small drawing on a 4K canvas, a fraction of its time and memory.
  const int wx0 = std::max(0, x0 - 1), wy0 = std::max(0, y0 - 1);
  const int wx1 = std::min(canvas.width - 1, x1 + sfs.iterations), wy1 = std::min(canvas.height - 1, y1 + sfs.iterations);
  const int ww = wx1 - wx0 + 1, wh = wy1 - wy0 + 1;
  Image e(ww, wh, 1.0f);
  for (int y = 0; y < wh; ++y)
    std::copy_n(&canvas.pixels[std::size_t(wy0 + y) * canvas.width + wx0], ww, &e.pixels[std::size_t(y) * ww]);
  SfsSolver solver;
  const Image& z = solver.solve(e, sfs);
  const float z_blank = blank_depth({1, 1}, sfs)->pixels[0];
  double signed_sum = 0;
  for (std::size_t i = 0; i < z.pixels.size(); ++i)
    if (e.pixels[i] < 1.0f) signed_sum += double(z.pixels[i]) - z_blank;
  const double sign = signed_sum < 0 ? -1.0 : 1.0;
  double peak = 0;
  // The signed response in place of the brightness, which is not needed any more.
  for (std::size_t i = 0; i < e.pixels.size(); ++i) {
    e.pixels[i] = static_cast<float>(sign * (double(z.pixels[i]) - z_blank));
    if (std::isfinite(e.pixels[i])) peak = std::max(peak, double(e.pixels[i]));
  }
  for (float& v : e.pixels) v = peak > 0 && std::isfinite(v) ? static_cast<float>(std::clamp(v / peak, 0.0, 1.0)) : 0.0f;
  out.h = std::move(e), out.x0 = wx0, out.y0 = wy0;
  return out;
}

Image FieldWindow::whole(CanvasSize canvas) const {
  Image full(canvas.width, canvas.height, 0.0f);
  for (int y = 0; y < h.height; ++y)
    std::copy_n(&h.pixels[std::size_t(y) * h.width], h.width, &full.pixels[std::size_t(y0 + y) * canvas.width + x0]);
  return full;
}

Image height_field(const Image& canvas, const SfsParams& sfs) {
  return height_field_window(canvas, sfs, {0, 0, canvas.width - 1, canvas.height - 1})
      .whole({canvas.width, canvas.height});
}

std::vector<Vec3> vertex_normals(const IndexedMesh& mesh) {
  std::vector<Vec3> n;
  vertex_normals(mesh, n);
  return n;
}

void vertex_normals(const IndexedMesh& mesh, std::vector<Vec3>& n, Halves* given) {
  const std::size_t nv = mesh.vertices.size();
  n.resize(nv);
  // By halves of the vertices on two threads: each half reads every triangle and adds the
  // face normals of those at its own vertices, in the triangles' order — each vertex's sum
  // is the one a single pass makes, bit for bit.
  const bool large = mesh.triangles.size() >= (std::size_t(1) << 16);
  std::optional<Halves> own;
  Halves& team = given ? *given : own.emplace(large);
  auto job = [&](int half) {
    std::size_t v0 = 0, v1 = 0;  // (not a structured binding: the lambda below captures them)
    std::tie(v0, v1) = half_of(nv, half);
    std::fill(n.begin() + static_cast<std::ptrdiff_t>(v0), n.begin() + static_cast<std::ptrdiff_t>(v1), Vec3(0, 0, 0));
    auto mine = [&](std::uint32_t v) { return v >= v0 && v < v1; };
    for (const auto& t : mesh.triangles) {
      if (!mine(t[0]) && !mine(t[1]) && !mine(t[2])) continue;
      const Vec3& a = mesh.vertices[t[0]];
      const Vec3 fn = OpenMesh::cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a);  // 2 × area
      for (auto v : t)
        if (mine(v)) n[v] += fn;
    }
    for (std::size_t i = v0; i < v1; ++i) {
      const double len = n[i].norm();
      if (len > 0) n[i] /= len;
    }
  };
  run_halves(team, large, job);
}

namespace {

// Face normal (not normalized).
Vec3 face_normal(const MeshVector<Vec3>& v, const Triangle& t) {
  return OpenMesh::cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]);
}

// A displaced triangle has turned over when its normal's projection on the silhouette
// plane changed sign (both halves are graphs over it) or, for the vertical caps of flat
// ends, when its normal turned by more than 90°.
bool turned_over(const Vec3& before, const Vec3& after) {
  const double len = before.norm();
  if (len == 0) return false;
  if (std::abs(before[2]) > 1e-6 * len) return before[2] * after[2] <= 0;
  return OpenMesh::dot(before, after) <= 0;
}

}  // namespace

namespace {

// A pixel of a whole canvas-sized image (0 beyond it), or of one held over a window.
float pixel(const Image& im, int x, int y) {
  return (x < 0 || y < 0 || x >= im.width || y >= im.height) ? 0.0f : im.at(x, y);
}
float pixel(const ImageView& v, int x, int y) { return v.at(x, y); }

// Eq. 3.4's Δ at a point of the mesh frame: D · the mean of the 3×3 height-field
// neighbourhood at (⌊x⌋, ⌊y⌋) on the canvas, times the fade from the rim. For whole
// images (the live model's) and windows (a build's) alike.
template <class Field>
double height_delta(double x, double y, const Field& h, const Field& rim_distance, CanvasSize canvas,
                    const ApplyParams& p) {
  const double cx = x, cy = canvas.height - y;
  const int fx = static_cast<int>(std::floor(cx)), fy = static_cast<int>(std::floor(cy));
  double sum = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) sum += pixel(h, fx + dx, fy + dy);
  const double mean = sum / 9.0;
  if (mean <= 0) return 0;
  double w = 1.0;
  if (p.fade_px > 0) {
    const double t = std::clamp(pixel(rim_distance, fx, fy) / p.fade_px, 0.0, 1.0);
    w = t * t * (3 - 2 * t);
  }
  return std::max(0.0, p.depth_px * mean * w);
}

// Along z: outward is +z on the front, −z on the back; carving never takes a vertex past
// 10 % of its height.
double z_offset(double delta, double z, int side, const ApplyParams& p) {
  double dz = (p.emboss ? 1.0 : -1.0) * delta * side;
  if (!p.emboss) dz = side > 0 ? std::max(dz, -0.9 * z) : std::min(dz, -0.9 * z);
  return dz;
}

template <class Field>
Vec3 offset_of(const IndexedMesh& mesh, std::size_t i, const Field& h, bool blank, const Field& rim_distance,
               CanvasSize canvas, const ApplyParams& p, const std::vector<Vec3>* normals) {
  const int side = mesh.side[i];
  if (p.depth_px == 0 || blank || mesh.on_rim[i] || side == 0 || (side < 0 && !p.both_sides)) return Vec3(0, 0, 0);
  const Vec3& v = mesh.vertices[i];
  const double delta = height_delta(v[0], v[1], h, rim_distance, canvas, p);
  if (delta <= 0) return Vec3(0, 0, 0);
  if (p.displace == Displace::z) return Vec3(0, 0, z_offset(delta, v[2], side, p));
  return ((p.emboss ? 1.0 : -1.0) * delta) * (*normals)[i];
}

}  // namespace

Vec3 height_offset(const IndexedMesh& mesh, std::size_t i, const Image& h, const Image& rim_distance, CanvasSize canvas,
                   const ApplyParams& p, const std::vector<Vec3>* normals) {
  return offset_of(mesh, i, h, h.pixels.empty(), rim_distance, canvas, p, normals);
}

Vec3 height_offset(const IndexedMesh& mesh, std::size_t i, const ImageView& h, const ImageView& rim_distance,
                   CanvasSize canvas, const ApplyParams& p, const std::vector<Vec3>* normals) {
  return offset_of(mesh, i, h, h.empty(), rim_distance, canvas, p, normals);
}

double height_offset_z(double x, double y, double z, int side, const ImageView& h, const ImageView& rim_distance,
                       CanvasSize canvas, const ApplyParams& p) {
  if (p.depth_px == 0 || h.empty() || side == 0 || (side < 0 && !p.both_sides)) return 0;
  const double delta = height_delta(x, y, h, rim_distance, canvas, p);
  if (delta <= 0) return 0;
  // Along the normal, a graph's normal is nearest ±z where the relief matters (away from
  // the rim, where the fade has let it in): its z component, bounded by Δ.
  return p.displace == Displace::z ? z_offset(delta, z, side, p) : (p.emboss ? 1.0 : -1.0) * delta * side;
}

std::size_t limit_turning(MeshVector<Vec3>& vertices, const MeshVector<Vec3>& original, std::vector<Vec3>& offset,
                          const MeshVector<Triangle>& triangles, const std::vector<std::uint32_t>& candidates,
                          const std::vector<std::uint32_t>& moved) {
  TurningBuffers buffers;
  return limit_turning(vertices, original, offset, triangles, candidates, moved, buffers);
}

std::size_t limit_turning(MeshVector<Vec3>& vertices, const MeshVector<Vec3>& original, std::vector<Vec3>& offset,
                          const MeshVector<Triangle>& triangles, const std::vector<std::uint32_t>& candidates,
                          const std::vector<std::uint32_t>& moved, TurningBuffers& buffers) {
  // Never turn a triangle over: where one would, halve the offsets of its corners and try
  // again; after a few rounds put the remaining culprits back where they were (the
  // undisplaced mesh has no turned triangle, so this ends). After the first round only the
  // triangles at a corner that moved again can have turned (or stopped being turned).
  std::vector<Vec3>& before = buffers.before;
  before.resize(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) before[c] = face_normal(original, triangles[candidates[c]]);
  for (std::uint32_t v : moved) vertices[v] = original[v] + offset[v];
  std::vector<std::uint32_t>& culprits = buffers.culprits;
  culprits.clear();
  auto check = [&](std::size_t c) {
    const Triangle& t = triangles[candidates[c]];
    if (turned_over(before[c], face_normal(vertices, t)))
      for (auto v : t) culprits.push_back(v);
  };
  for (std::size_t c = 0; c < candidates.size(); ++c) check(c);
  if (culprits.empty()) return 0;
  // Each moved vertex's candidate triangles (by its place in `moved`).
  constexpr std::uint32_t kNo = UINT32_MAX;
  auto& slot = buffers.slot;
  auto& start = buffers.start;
  auto& around = buffers.around;
  slot.assign(vertices.size(), kNo);
  for (std::size_t k = 0; k < moved.size(); ++k) slot[moved[k]] = static_cast<std::uint32_t>(k);
  group_by(candidates.size(), moved.size(), [&](std::size_t c, auto key) {
    for (auto v : triangles[candidates[c]])
      if (slot[v] != kNo) key(slot[v]);
  }, start, around);
  auto& seen = buffers.seen;
  auto& changed = buffers.changed;
  auto& stamp_of = buffers.stamp_of;
  seen.assign(candidates.size(), 0), stamp_of.assign(moved.size(), 0);
  std::size_t limited = 0;
  for (std::uint32_t round = 0;; ++round) {
    const double scale = round < 6 ? 0.5 : 0.0;
    for (auto v : culprits) offset[v] *= scale;
    limited += culprits.size();
    // The moved ones among them take their new places; their triangles are looked at again.
    changed.clear();
    for (auto v : culprits)
      if (slot[v] != kNo && stamp_of[slot[v]] != round + 1) stamp_of[slot[v]] = round + 1, changed.push_back(v);
    for (auto v : changed) vertices[v] = original[v] + offset[v];
    culprits.clear();
    for (auto v : changed)
      for (std::uint32_t q = start[slot[v]]; q < start[slot[v] + 1]; ++q)
        if (seen[around[q]] != round + 1) seen[around[q]] = round + 1, check(around[q]);
    if (culprits.empty()) break;
  }
  return limited;
}

ApplyReport apply_height_field(IndexedMesh& mesh, const ImageView& h, const ImageView& rim_distance, CanvasSize canvas,
                               const ApplyParams& p) {
  ApplyReport rep;
  if (p.depth_px == 0 || h.empty()) return rep;
  std::vector<Vec3> normals;
  if (p.displace == Displace::normal) normals = vertex_normals(mesh);
  std::vector<Vec3> offset(mesh.vertices.size(), Vec3(0, 0, 0));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    offset[i] = height_offset(mesh, i, h, rim_distance, canvas, p, &normals);
  // Only triangles with a moved corner can turn.
  std::vector<std::uint8_t> moves(mesh.vertices.size(), 0);
  for (std::size_t i = 0; i < offset.size(); ++i) moves[i] = offset[i] != Vec3(0, 0, 0);
  std::vector<std::uint32_t> candidates, moved_ids;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    if (moves[t[0]] | moves[t[1]] | moves[t[2]]) candidates.push_back(static_cast<std::uint32_t>(f));
  }
  for (std::size_t i = 0; i < moves.size(); ++i)
    if (moves[i]) moved_ids.push_back(static_cast<std::uint32_t>(i));
  const MeshVector<Vec3> original = mesh.vertices;
  rep.limited = limit_turning(mesh.vertices, original, offset, mesh.triangles, candidates, moved_ids);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const double d = offset[i].norm();
    if (d == 0) continue;
    ++rep.moved;
    rep.max_displacement = std::max(rep.max_displacement, d);
  }
  return rep;
}

}  // namespace sketch
