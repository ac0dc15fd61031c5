// Drawings as people make them (issue 19): what each silhouette stroke becomes, and that
// every drawing gives one closed, oriented 2-manifold per group of touching parts with no
// accidental hole. Real drawings: tests/data/human-drawings (Quick, Draw!, CC BY 4.0;
// timing and pressure synthesized by sketch/quickdraw.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "sketch/model.hpp"
#include "sketch/quickdraw.hpp"
#include "support/mesh_checks.hpp"
#include "support/shapes.hpp"

using namespace sketch;

namespace {

const std::filesystem::path kDrawings = std::filesystem::path(SKETCH_SOURCE_DIR) / "tests/data/human-drawings";

ModelParams params(double sls = 2) {
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = sls;
  p.shading.enabled = false;
  return p;
}

// The topology of the drawing's domain (the union of its solid parts less its holes) on
// the nodes the general mesher uses (spacing SLS, the same origin): its pieces — nodes
// 4-connected, and diagonally where the cell's centre is inside — and the holes in them
// (the background, connected the complementary way, not reaching the border). Found from
// the drawing, not the mesh: a height-field solid over the domain has one closed surface
// per piece and a handle per hole. Pieces and holes of fewer than 4 nodes are at the
// grid's resolution (a tentacle's tip past a neck thinner than the spacing, a node the
// mesher snaps onto the outline): the mesh may have them or not.
struct Topology {
  std::size_t pieces = 0, holes = 0, small_pieces = 0, small_holes = 0;
};
Topology domain_topology(const std::vector<DrawingPart>& parts, double h) {
  Domain d;
  for (const auto& p : parts) {
    if (p.kind == PartKind::hole) d.sub.push_back(&p.region);
    else if (p.kind != PartKind::raised) d.add.push_back(&p.region);
  }
  double lx = 1e300, ly = 1e300, hx = -1e300, hy = -1e300;
  for (const Region* r : d.add)
    for (const auto& l : r->loops)
      for (const Vec2& v : l) lx = std::min(lx, v.x), ly = std::min(ly, v.y), hx = std::max(hx, v.x), hy = std::max(hy, v.y);
  const double x0 = std::floor(lx / h) * h - h - 1e-7 * h, y0 = std::floor(ly / h) * h - h - 1.3e-7 * h;
  const int nx = static_cast<int>(std::ceil((hx - x0) / h)) + 2, ny = static_cast<int>(std::ceil((hy - y0) / h)) + 2;
  std::vector<std::uint8_t> in(std::size_t(nx) * ny, 0);
  std::vector<double> xs;
  for (int j = 0; j < ny; ++j) {
    d.crossings(y0 + j * h, false, xs);
    std::size_t c = 0;
    for (int i = 0; i < nx; ++i) {
      while (c < xs.size() && xs[c] < x0 + i * h) ++c;
      in[std::size_t(j) * nx + i] = c % 2;
    }
  }
  auto at = [&](int i, int j) { return i >= 0 && j >= 0 && i < nx && j < ny && in[std::size_t(j) * nx + i]; };
  std::vector<std::uint8_t> seen(in.size(), 0);
  Topology t;
  for (std::size_t start = 0; start < in.size(); ++start) {
    if (seen[start]) continue;
    const bool value = in[start];
    bool border = false;
    std::vector<std::size_t> stack{start};
    seen[start] = 1;
    std::size_t nodes = 0;
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      ++nodes;
      const int i = static_cast<int>(k % nx), j = static_cast<int>(k / nx);
      if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1) border = true;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (!di && !dj) continue;
          const int a = i + di, b = j + dj;
          if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
          const std::size_t q = std::size_t(b) * nx + a;
          if (seen[q] || bool(in[q]) != value) continue;
          if (di && dj) {
            // A diagonal step: through the cell only where the two other corners differ
            // from us (a saddle) and its centre is on our side.
            if (at(i + di, j) == value || at(i, j + dj) == value) continue;  // reached the 4-connected way
            const bool centre = d.contains({x0 + (i + 0.5 * di) * h, y0 + (j + 0.5 * dj) * h});
            if (centre != value) continue;
          }
          seen[q] = 1, stack.push_back(q);
        }
    }
    if (value) ++(nodes >= 4 ? t.pieces : t.small_pieces);
    else if (!border) ++(nodes >= 4 ? t.holes : t.small_holes);
  }
  return t;
}

}  // namespace

class HumanDrawings : public ::testing::TestWithParam<std::string> {};

// Every drawing gives a model: a closed manifold with the topology of the drawing's
// domain (its pieces, and a handle per hole that the parts enclose — a mug's handle);
// every stroke has a meaning.
TEST_P(HumanDrawings, EveryDrawingIsAClosedManifoldWithItsParts) {
  const auto drawings = read_quickdraw_file((kDrawings / (GetParam() + ".ndjson")).string());
  ASSERT_EQ(drawings.size(), 25u);
  std::map<StrokeRole, std::size_t> roles;
  std::size_t pieces = 0, holes = 0, with_holes = 0;
  for (std::size_t k = 0; k < drawings.size(); ++k) {
    const auto& d = drawings[k];
    SCOPED_TRACE(GetParam() + " #" + std::to_string(k) + " (" + d.key_id + ")");
    Model m;
    try {
      m = build_model(d.session, params());
    } catch (const ModelError& e) {
      ADD_FAILURE() << "no model: " << e.what();
      continue;
    }
    ASSERT_EQ(m.strokes.size(), d.session.strokes.size());
    for (const auto& s : m.strokes) ++roles[s.role];
    const Topology want = domain_topology(m.parts, params().inflate.sls_px);
    const MeshReport r = test::expect_closed_manifold_any(m.mesh);
    const long genus = (2 * static_cast<long>(r.components) - r.euler) / 2;
    EXPECT_GE(r.components, want.pieces) << m.interpretation;
    EXPECT_LE(r.components, want.pieces + want.small_pieces) << m.interpretation;
    EXPECT_GE(genus, static_cast<long>(want.holes)) << m.interpretation;
    EXPECT_LE(genus, static_cast<long>(want.holes + want.small_holes)) << m.interpretation;
    pieces += r.components, holes += static_cast<std::size_t>(genus), with_holes += genus > 0;
  }
  std::string summary;
  for (const auto& [role, n] : roles) summary += std::string(" ") + to_string(role) + " " + std::to_string(n);
  std::printf("%s: strokes:%s; %zu pieces, %zu holes (in %zu drawings)\n", GetParam().c_str(), summary.c_str(), pieces,
              holes, with_holes);
}

INSTANTIATE_TEST_SUITE_P(QuickDraw, HumanDrawings,
                         ::testing::Values("airplane", "bird", "butterfly", "flower", "house", "mug", "octopus", "tree"));
