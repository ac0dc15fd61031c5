#include "normal_map.hpp"

#include <algorithm>
#include <cmath>

#include "sketch/trimesh.hpp"

namespace sketch {

std::vector<std::array<float, 3>> float_normals(const IndexedMesh& m);  // export.cpp

int half_of(const IndexedMesh& m, const Triangle& t) {
  for (std::uint32_t v : t)
    if (m.side.size() == m.vertices.size() && m.side[v] != 0) return m.side[v] > 0 ? 1 : -1;
  const Vec3 n = OpenMesh::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]);
  return n[2] >= 0 ? 1 : -1;
}

namespace {

using F3 = std::array<float, 3>;

F3 normalized(F3 a) {
  const float l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return l > 0 ? F3{a[0] / l, a[1] / l, a[2] / l} : F3{0, 0, 1};
}
F3 cross(const F3& a, const F3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
float dot(const F3& a, const F3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The full mesh's interpolated normal at each texel, front and back. Fitting a file to a
// budget bakes against the same full mesh many times: the last one is kept (per thread),
// known by its address, its size, a few of its vertices and the map's size.
struct DetailNormals {
  const IndexedMesh* mesh = nullptr;
  std::size_t vertices = 0, triangles = 0;
  Vec3 first{0, 0, 0}, middle{0, 0, 0}, last{0, 0, 0};
  int w = 0, h = 0;
  double upp = 0;
  std::array<std::vector<F3>, 2> normal;
  std::array<std::vector<std::uint8_t>, 2> covered;
};

const DetailNormals& detail_normals(const IndexedMesh& detail, int w, int h, double upp) {
  thread_local DetailNormals cache;
  const std::size_t nv = detail.vertices.size();
  auto at = [&](std::size_t i) { return nv ? detail.vertices[std::min(i, nv - 1)] : Vec3(0, 0, 0); };
  if (cache.mesh == &detail && cache.vertices == nv && cache.triangles == detail.triangles.size() && cache.first == at(0) &&
      cache.middle == at(nv / 2) && cache.last == at(nv ? nv - 1 : 0) && cache.w == w && cache.h == h && cache.upp == upp)
    return cache;
  cache = DetailNormals{&detail, nv, detail.triangles.size(), at(0), at(nv / 2), at(nv ? nv - 1 : 0), w, h, upp, {}, {}};
  const auto detail_n = float_normals(detail);
  const std::size_t texels = std::size_t(w) * std::size_t(h);
  for (int side = 0; side < 2; ++side) {
    cache.normal[std::size_t(side)].assign(texels, F3{0, 0, 0});
    cache.covered[std::size_t(side)].assign(texels, 0);
  }
  for (const Triangle& t : detail.triangles) {
    const std::size_t side = half_of(detail, t) > 0 ? 0 : 1;
    auto& nd = cache.normal[side];
    auto& have = cache.covered[side];
    const F3 &n0 = detail_n[t[0]], &n1 = detail_n[t[1]], &n2 = detail_n[t[2]];
    for_each_texel(detail.vertices[t[0]], detail.vertices[t[1]], detail.vertices[t[2]], w, h, upp,
              [&](std::size_t k, float l0, float l1, float l2) {
                nd[k] = normalized({l0 * n0[0] + l1 * n1[0] + l2 * n2[0], l0 * n0[1] + l1 * n1[1] + l2 * n2[1],
                                    l0 * n0[2] + l1 * n1[2] + l2 * n2[2]});
                have[k] = 1;
              });
  }
  return cache;
}

}  // namespace

NormalMaps bake_normal_maps(const IndexedMesh& low, const std::vector<std::array<float, 3>>& low_n, const IndexedMesh& detail,
                            int w, int h, double upp) {
  NormalMaps out;
  out.width = w, out.height = h;
  // The tangent: the canvas's x direction made perpendicular to the vertex normal (y's
  // where the normal is nearly x).
  out.tangents.resize(low.vertices.size());
  std::vector<F3> bitangent(low.vertices.size());
  for (std::size_t v = 0; v < low.vertices.size(); ++v) {
    const F3& n = low_n[v];
    F3 axis = std::abs(n[0]) < 0.99f ? F3{1, 0, 0} : F3{0, 1, 0};
    const float d = dot(axis, n);
    const F3 t = normalized({axis[0] - d * n[0], axis[1] - d * n[1], axis[2] - d * n[2]});
    out.tangents[v] = {t[0], t[1], t[2], 1.0f};
    bitangent[v] = normalized(cross(n, t));
  }
  const std::size_t texels = std::size_t(w) * std::size_t(h);
  const DetailNormals& dn = detail_normals(detail, w, h, upp);
  for (int half : {1, -1}) {
    const std::vector<F3>& nd = dn.normal[half > 0 ? 0 : 1];
    const std::vector<std::uint8_t>& have = dn.covered[half > 0 ? 0 : 1];
    // The frame a renderer interpolates at barycentrics (l0, l1, l2) of triangle t.
    struct Frame {
      F3 T, B, N;
    };
    auto frame = [&](const Triangle& t, float l0, float l1, float l2) {
      auto mix = [&](const F3& a, const F3& b, const F3& c) {
        return normalized({l0 * a[0] + l1 * b[0] + l2 * c[0], l0 * a[1] + l1 * b[1] + l2 * c[1], l0 * a[2] + l1 * b[2] + l2 * c[2]});
      };
      const auto &ta = out.tangents[t[0]], &tb = out.tangents[t[1]], &tc = out.tangents[t[2]];
      return Frame{mix({ta[0], ta[1], ta[2]}, {tb[0], tb[1], tb[2]}, {tc[0], tc[1], tc[2]}),
                   mix(bitangent[t[0]], bitangent[t[1]], bitangent[t[2]]), mix(low_n[t[0]], low_n[t[1]], low_n[t[2]])};
    };
    // In the simplified mesh's frame there.
    std::vector<std::uint8_t> rgb(texels * 3, 0);
    std::vector<std::uint8_t> set(texels, 0);
    float worst = 1;  // the least cos(angle) between the two normals
    for (const Triangle& t : low.triangles) {
      if (half_of(low, t) != half) continue;
      for_each_texel(low.vertices[t[0]], low.vertices[t[1]], low.vertices[t[2]], w, h, upp, [&](std::size_t k, float l0, float l1, float l2) {
        if (!have[k]) return;
        const auto [T, B, N] = frame(t, l0, l1, l2);
        worst = std::min(worst, dot(N, nd[k]));
        // [T B N] m = n by Cramer's rule; the frame is nearly orthonormal, so the
        // determinant is near 1.
        const float det = dot(T, cross(B, N));
        F3 m{0, 0, 1};
        if (std::abs(det) > 1e-4f) m = normalized({dot(nd[k], cross(B, N)) / det, dot(T, cross(nd[k], N)) / det, dot(T, cross(B, nd[k])) / det});
        for (int q = 0; q < 3; ++q) rgb[k * 3 + std::size_t(q)] = static_cast<std::uint8_t>(std::lround((m[std::size_t(q)] + 1) * 127.5f));
        set[k] = 1;
      });
    }
    if (worst > std::cos(1.0f * float(M_PI) / 180.0f)) continue;  // no detail to carry
    // Texels no triangle covers take their nearest covered neighbour's (four rounds), so
    // filtering at the silhouette blends nothing in from outside; the rest are "flat".
    for (int round = 0; round < 4; ++round) {
      std::vector<std::uint8_t> next = set;
      for (int r = 0; r < h; ++r)
        for (int i = 0; i < w; ++i) {
          const std::size_t k = std::size_t(r) * std::size_t(w) + std::size_t(i);
          if (set[k]) continue;
          for (auto [di, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            const int ii = i + di, rr = r + dr;
            if (ii < 0 || rr < 0 || ii >= w || rr >= h) continue;
            const std::size_t q = std::size_t(rr) * std::size_t(w) + std::size_t(ii);
            if (!set[q]) continue;
            std::copy_n(&rgb[q * 3], 3, &rgb[k * 3]);
            next[k] = 1;
            break;
          }
        }
      set.swap(next);
    }
    for (std::size_t k = 0; k < texels; ++k)
      if (!set[k]) rgb[k * 3] = 128, rgb[k * 3 + 1] = 128, rgb[k * 3 + 2] = 255;
    out.rgb[half > 0 ? 0 : 1] = std::move(rgb);
  }
  return out;
}

}  // namespace sketch
