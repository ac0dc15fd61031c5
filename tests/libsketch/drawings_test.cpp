// Drawings as people make them: what each silhouette stroke becomes, and that
// every drawing gives one closed, oriented 2-manifold per group of touching parts with no
// accidental hole. Real drawings: tests/data/human-drawings (Quick, Draw!, CC BY 4.0;
// timing and pressure synthesized by sketch/quickdraw.hpp, libsketch).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <random>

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
  // Under ASan + UBSan every third drawing (a different third per category): the release
  // build judges every drawing's model; the sanitizers judge the code paths, which a third
  // of 200 drawings covers at a third of CI's time (the 200 took 8 CPU-minutes there).
#ifdef SKETCH_SANITIZED
  const std::size_t stride = 3, first = std::hash<std::string>{}(GetParam()) % 3;
#else
  const std::size_t stride = 1, first = 0;
#endif
  for (std::size_t k = first; k < drawings.size(); k += stride) {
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

// ---- each rule, on drawings of our own (canvas pixels, y down)

namespace {

struct Drawn {
  std::vector<std::vector<Vec2>> strokes;
  std::vector<Tool> tools;
  Drawn& add(std::vector<Vec2> s, Tool t = Tool::pen) {
    strokes.push_back(std::move(s)), tools.push_back(t);
    return *this;
  }
};

Model model_of(const Drawn& d, ModelParams p = params()) {
  test::SessionBuilder b;
  for (std::size_t k = 0; k < d.strokes.size(); ++k) b.stroke(d.strokes[k], Phase::silhouette, d.tools[k]);
  return build_model(b.session, p);
}

std::vector<StrokeRole> roles(const Model& m) {
  std::vector<StrokeRole> r;
  for (const auto& s : m.strokes) r.push_back(s.role);
  return r;
}

// A polyline through points, open (a pen stroke from the first to the last).
std::vector<Vec2> line(const std::vector<Vec2>& pts) { return test::polyline(pts, false); }

// A cat's face: a head, two ears drawn over it, two eyes and a mouth inside.
Drawn cat_face() {
  const auto ear = [](double x) { return test::polyline({{x - 70, 300}, {x, 150}, {x + 70, 300}}); };
  return Drawn{}
      .add(test::circle({512, 420}, 200))
      .add(ear(400))
      .add(ear(624))
      .add(test::circle({440, 380}, 28))
      .add(test::circle({584, 380}, 28))
      .add(line({{450, 500}, {512, 530}, {574, 500}}));
}

// An arc of the circle (centre c, radius r) from angle a0 to a1 (radians, y down).
std::vector<Vec2> arc(Vec2 c, double r, double a0, double a1) {
  std::vector<Vec2> out;
  const int n = std::max(8, static_cast<int>(std::abs(a1 - a0) * r / 0.5));
  for (int k = 0; k <= n; ++k) {
    const double a = a0 + (a1 - a0) * k / n;
    out.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return out;
}

// The front surface's height above (x, y) canvas px: the largest z of the triangles over it.
double front_height(const Model& m, Vec2 canvas_pt, CanvasSize c = {}) {
  const Vec2 p = canvas_to_mesh(canvas_pt, c);
  double best = -1e300;
  for (const auto& t : m.mesh.triangles) {
    const auto a = m.mesh.vertices[t[0]], b = m.mesh.vertices[t[1]], d = m.mesh.vertices[t[2]];
    const double den = (b[1] - d[1]) * (a[0] - d[0]) + (d[0] - b[0]) * (a[1] - d[1]);
    if (std::abs(den) < 1e-12) continue;
    const double l1 = ((b[1] - d[1]) * (p.x - d[0]) + (d[0] - b[0]) * (p.y - d[1])) / den;
    const double l2 = ((d[1] - a[1]) * (p.x - d[0]) + (a[0] - d[0]) * (p.y - d[1])) / den;
    const double l3 = 1 - l1 - l2;
    if (l1 < -1e-9 || l2 < -1e-9 || l3 < -1e-9) continue;
    best = std::max(best, l1 * a[2] + l2 * b[2] + l3 * d[2]);
  }
  return best;
}

}  // namespace

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// An apple and its stem: the stem, an open stroke with one end on the apple, is a tube
// attached to it; one piece, no hole.
TEST(Drawings, AppleWithAStem) {
  const Model m = model_of(Drawn{}.add(test::circle({512, 420}, 180)).add(line({{512, 250}, {520, 200}, {540, 160}})));
  EXPECT_THAT(roles(m), ElementsAre(StrokeRole::outline, StrokeRole::tube));
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_EQ(m.parts[1].kind, PartKind::tube);
  EXPECT_EQ(m.parts[1].parent, 0);
  test::expect_closed_manifold(m.mesh, 1, 0);
  // The stem stands above the apple's outline: there is surface at its tip.
  EXPECT_GT(front_height(m, {535, 170}), 0.0);
}

// A cat's face: ears drawn over the head (overlapping outlines: one piece), eyes inside
// (raised parts: the surface is higher there than beside them), a mouth inside (a groove:
// lower there than beside it).
TEST(Drawings, CatFaceWithEarsEyesAndMouth) {
  const Model m = model_of(cat_face());
  EXPECT_THAT(roles(m), ElementsAre(StrokeRole::outline, StrokeRole::outline, StrokeRole::outline, StrokeRole::raised,
                                    StrokeRole::raised, StrokeRole::groove));
  test::expect_closed_manifold(m.mesh, 1, 0);
  EXPECT_GT(front_height(m, {440, 380}), front_height(m, {440, 440}));  // an eye stands out
  EXPECT_LT(front_height(m, {512, 530}), front_height(m, {512, 560}));  // the mouth is cut in
  EXPECT_GT(front_height(m, {400, 170}), 0.0);                          // an ear's tip is there
}

// A change of IC (keeping its sign) or of the thickness at IC = 0 moves the heights alone
// (reheight, what the live model does): each vertex's u does not depend on them, so the
// mesh is the one inflating again gives, bit for bit — on a drawing of overlapping
// outlines, raised parts and a groove, whose heights are combined from its parts', and on
// the hand. IC to or from 0, or another SLS, leaves the mesh as it was.
TEST(Drawings, IcAndThicknessChangesMoveTheHeightsAlone) {
  const Drawn cat = cat_face();
  const Drawn hand = Drawn{}.add(test::polyline({{380, 700}, {640, 700}, {660, 420}, {760, 330}, {730, 300},
                                                 {640, 370}, {640, 150}, {600, 150}, {590, 350}, {570, 110},
                                                 {530, 110}, {520, 340}, {500, 120}, {460, 120}, {460, 350},
                                                 {430, 170}, {390, 170}, {400, 420}}));
  for (const Drawn* d : {&cat, &hand}) {
    const char* name = d == &cat ? "cat" : "hand";
    ModelParams p = params();
    Model m = model_of(*d, p);
    ASSERT_EQ(m.vertex_u.size(), m.mesh.vertices.size()) << name;
    InflateParams from = p.inflate;
    auto to = [&](double ic, double thickness) {
      InflateParams q = from;
      q.ic = ic, q.thickness_px = thickness;
      return q;
    };
    for (const InflateParams& q : {to(0.2, 2), to(1.0, 2), to(0.6, 2), to(0, 10), to(0, 25)}) {
      const std::string what = std::string(name) + " IC " + std::to_string(q.ic) + " thickness " + std::to_string(q.thickness_px);
      ModelParams pq = p;
      pq.inflate = q;
      const Model full = model_of(*d, pq);
      if ((q.ic > 0) != (from.ic > 0)) {
        const auto before = m.mesh.vertices;
        EXPECT_FALSE(reheight(m.mesh, m.vertex_u, from, q)) << what;
        EXPECT_EQ(m.mesh.vertices, before) << what;
        m = full, from = q;  // inflated again, as the live model does
        continue;
      }
      ASSERT_TRUE(reheight(m.mesh, m.vertex_u, from, q)) << what;
      from = q;
      EXPECT_EQ(m.mesh.triangles, full.mesh.triangles) << what;
      ASSERT_EQ(m.mesh.vertices.size(), full.mesh.vertices.size()) << what;
      for (std::size_t i = 0; i < full.mesh.vertices.size(); ++i)
        ASSERT_EQ(m.mesh.vertices[i], full.mesh.vertices[i]) << what << ": vertex " << i;
    }
    InflateParams coarser = from;
    coarser.sls_px = 3;
    EXPECT_FALSE(reheight(m.mesh, m.vertex_u, from, coarser)) << name;
  }
}

// A snowman: two overlapping balls are one piece whose volume is less than the two balls'
// (they share the overlap) and more than either alone.
TEST(Drawings, SnowmanOfTwoOverlappingBalls) {
  const Model both = model_of(Drawn{}.add(test::circle({512, 520}, 160)).add(test::circle({512, 290}, 110)));
  const Model low = model_of(Drawn{}.add(test::circle({512, 520}, 160)));
  const Model high = model_of(Drawn{}.add(test::circle({512, 290}, 110)));
  EXPECT_THAT(roles(both), ElementsAre(StrokeRole::outline, StrokeRole::outline));
  const double v = test::expect_closed_manifold(both.mesh, 1, 0).volume;
  const double v_low = analyze(low.mesh).volume, v_high = analyze(high.mesh).volume;
  EXPECT_GT(v, v_low);
  EXPECT_LT(v, v_low + v_high);
}

// A hand left open at the wrist: closed by a straight edge across the wrist (the gap is
// small against the outline), one piece, no hole.
TEST(Drawings, HandOpenAtTheWrist) {
  const std::vector<Vec2> corners = {{640, 700}, {660, 420}, {760, 330}, {730, 300}, {640, 370}, {640, 150},
                                     {600, 150}, {590, 350}, {570, 110}, {530, 110}, {520, 340}, {500, 120},
                                     {460, 120}, {460, 350}, {430, 170}, {390, 170}, {400, 420}, {380, 700}};
  const Model m = model_of(Drawn{}.add(line(corners)));
  EXPECT_THAT(roles(m), ElementsAre(StrokeRole::outline));
  EXPECT_THAT(m.strokes[0].note, HasSubstr("gap of 260 px closed"));
  test::expect_closed_manifold(m.mesh, 1, 0);
}

// A leaf with a stem sticking out of its tip and a vein inside.
TEST(Drawings, LeafWithAStemAndAVein) {
  const auto leaf = test::dense_curve(
      [](double t) {
        const double a = 2 * M_PI * t;
        return Vec2{512 + 260 * std::cos(a), 384 + 110 * std::sin(a) * std::abs(std::sin(a))};
      },
      1400);
  const Model m = model_of(Drawn{}.add(leaf).add(line({{760, 384}, {860, 360}})).add(line({{300, 384}, {700, 384}})));
  EXPECT_THAT(roles(m), ElementsAre(StrokeRole::outline, StrokeRole::tube, StrokeRole::groove));
  test::expect_closed_manifold(m.mesh, 1, 0);
}

// An outline drawn in four strokes with gaps of up to 16 px between them: one part.
TEST(Drawings, OutlineInFourStrokesWithGaps) {
  const Vec2 c{512, 384};
  Drawn d;
  d.add(arc(c, 200, 0.05, 1.5)).add(arc(c, 200, 1.6, 3.1)).add(arc(c, 200, 3.18, 4.65)).add(arc(c, 200, 4.72, 6.2));
  const Model m = model_of(d);
  EXPECT_THAT(roles(m), ElementsAre(StrokeRole::joined, StrokeRole::joined, StrokeRole::joined, StrokeRole::joined));
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].strokes.size(), 4u);
  test::expect_closed_manifold(m.mesh, 1, 0);
  // The disk, not a piece of it: its area within the polygon's inscribed sag and the gaps.
  const double area = std::abs(signed_area(m.parts[0].region.loops[0]));
  EXPECT_NEAR(area, M_PI * 200 * 200, 0.02 * M_PI * 200 * 200);
}

// An outline that overshoots its start by a quarter turn: trimmed at the crossing, one
// part, no sliver, no hole.
TEST(Drawings, OutlineOvershootingItsStart) {
  const Model m = model_of(Drawn{}.add(arc({512, 384}, 200, 0, 2 * M_PI + 1.6)));
  EXPECT_THAT(roles(m), ElementsAre(StrokeRole::outline));
  EXPECT_THAT(m.strokes[0].note, HasSubstr("overshoot"));
  test::expect_closed_manifold(m.mesh, 1, 0);
  EXPECT_NEAR(std::abs(signed_area(m.parts[0].region.loops[0])), M_PI * 200 * 200, 0.02 * M_PI * 200 * 200);
}

// A small loop where an egg's outline crosses itself: it fills (the union of the loops),
// never a hole; a tap is ignored with a note.
TEST(Drawings, TinyLoopAtACrossingAndADot) {
  std::vector<Vec2> egg = arc({512, 384}, 200, 0, 2 * M_PI);
  // A little curl of radius 12 px on the right side.
  for (const Vec2& p : arc({700, 384}, 12, M_PI, 3 * M_PI)) egg.insert(egg.begin() + 1, p);
  const Model m = model_of(Drawn{}.add(egg).add({{900, 100}, {901, 101}}));
  EXPECT_THAT(roles(m), ElementsAre(StrokeRole::outline, StrokeRole::dot));
  EXPECT_THAT(m.strokes[1].note, HasSubstr("ignored"));
  test::expect_closed_manifold(m.mesh, 1, 0);
}

// Holes on purpose: an outline drawn with the eraser end inside a part, or any outline
// inside a part with --inner holes (unless it is smaller than a brush).
TEST(Drawings, HolesOnlyOnPurpose) {
  const Drawn ring = Drawn{}.add(test::circle({512, 384}, 250)).add(test::circle({512, 384}, 110));
  EXPECT_THAT(roles(model_of(ring)), ElementsAre(StrokeRole::outline, StrokeRole::raised));
  test::expect_closed_manifold(model_of(ring).mesh, 1, 0);
  ModelParams holes = params();
  holes.silhouette.inner_holes = true;
  const Model with = model_of(ring, holes);
  EXPECT_THAT(roles(with), ElementsAre(StrokeRole::outline, StrokeRole::hole));
  test::expect_closed_manifold(with.mesh, 1, 1);
  const Drawn speck = Drawn{}.add(test::circle({512, 384}, 250)).add(test::circle({512, 384}, 12));
  EXPECT_THAT(roles(model_of(speck, holes)), ElementsAre(StrokeRole::outline, StrokeRole::raised));
  const Drawn erased = Drawn{}.add(test::circle({512, 384}, 250)).add(test::circle({512, 384}, 110), Tool::eraser);
  EXPECT_THAT(roles(model_of(erased)), ElementsAre(StrokeRole::outline, StrokeRole::hole));
}

// An open stroke whose both ends are on a part is closed against it (a leg, an ear): one
// piece with the part, no hole where it meets the part.
TEST(Drawings, OpenStrokeWithBothEndsOnAPartIsClosedAgainstIt) {
  const Model m = model_of(Drawn{}.add(test::circle({512, 384}, 180)).add(line({{640, 510}, {760, 640}, {560, 700}, {540, 560}})));
  EXPECT_THAT(roles(m), ElementsAre(StrokeRole::outline, StrokeRole::attached));
  test::expect_closed_manifold(m.mesh, 1, 0);
}

// The model does not depend on how the drawing is turned: an ellipse upright and turned
// by 30° have the same volume within 1 % (the sweep's was 12 % apart).
TEST(Drawings, TurningTheDrawingDoesNotChangeTheModel) {
  const auto ellipse = [](double turn) {
    return test::dense_curve(
        [=](double t) {
          const double a = 2 * M_PI * t, x = 260 * std::cos(a), y = 120 * std::sin(a);
          return Vec2{512 + x * std::cos(turn) - y * std::sin(turn), 384 + x * std::sin(turn) + y * std::cos(turn)};
        },
        1300);
  };
  ModelParams p = params(1);
  const double upright = analyze(model_of(Drawn{}.add(ellipse(0)), p).mesh).volume;
  const double turned = analyze(model_of(Drawn{}.add(ellipse(M_PI / 6)), p).mesh).volume;
  EXPECT_NEAR(turned / upright, 1.0, 0.01);
}

// A smooth outline gives a smooth surface: along the line across a circle's model (IC 1:
// a sphere), the mesh's vertex normals stay within 2° of the exact sphere's inside 80 %
// of the radius, whatever the grid (a cut-cell grid's error is O(h/r)); the sweep's ribs
// put its normals several degrees off.
TEST(Drawings, SmoothOutlineSmoothSurface) {
  ModelParams p = params(1);
  p.inflate.ic = 1.0;
  const Drawn disk = Drawn{}.add(test::circle({512, 384}, 200));
  auto spread = [&](InflateMethod method) {
    p.method = method;
    const Model m = model_of(disk, p);
    std::vector<Vec3> n(m.mesh.vertices.size(), Vec3(0, 0, 0));
    for (const auto& t : m.mesh.triangles) {
      const Vec3 a = m.mesh.vertices[t[0]], b = m.mesh.vertices[t[1]], c = m.mesh.vertices[t[2]];
      const Vec3 f = OpenMesh::cross(b - a, c - a);  // area-weighted
      for (int q = 0; q < 3; ++q) n[t[q]] += f;
    }
    double worst = 0;
    const Vec2 centre = canvas_to_mesh({512, 384}, {});
    for (std::size_t k = 0; k < m.mesh.vertices.size(); ++k) {
      const Vec3 v = m.mesh.vertices[k];
      const double dx = v[0] - centre.x, dy = v[1] - centre.y;
      if (v[2] <= 0 || std::abs(dy) > 3 || std::hypot(dx, dy) > 0.8 * 200) continue;
      const Vec3 exact = (v - Vec3(centre.x, centre.y, 0)).normalized();
      worst = std::max(worst, std::acos(std::clamp(double(OpenMesh::dot(n[k].normalized(), exact)), -1.0, 1.0)) * 180 / M_PI);
    }
    return worst;
  };
  const double general = spread(InflateMethod::automatic), sweep = spread(InflateMethod::sweep);
  EXPECT_LT(general, 2.0);
  EXPECT_GT(sweep, general);
  std::printf("normals off the sphere's: auto (general) %.2f°, sweep %.2f°\n", general, sweep);
}

// Random drawings — star-shaped polygons with spikes, circles drawn with a mouse's pixel
// steps and jitter, figure eights, scribbles of one to four strokes, retraced lines — at
// grid spacings 2 to 4: each gives a closed, oriented manifold or one clear sentence.
// (tests/fuzz/fuzz_drawing.cpp does the same with libFuzzer's inputs.)
TEST(Drawings, RandomDrawingsGiveAManifoldOrOneSentence) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> u(0, 1);
  std::size_t models = 0, refused = 0;
  for (int n = 0; n < 120; ++n) {
    Drawn d;
    const int kind = n % 5;
    const Vec2 c{300 + 400 * u(rng), 250 + 250 * u(rng)};
    const double R = 60 + 200 * u(rng);
    if (kind == 0) {  // a star-shaped polygon with spikes
      std::vector<Vec2> corners;
      const int k = 5 + static_cast<int>(u(rng) * 35);
      for (int q = 0; q < k; ++q) {
        const double a = 2 * M_PI * q / k, r = R * (0.3 + 0.7 * u(rng));
        corners.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
      }
      d.add(test::polyline(corners));
    } else if (kind == 1) {  // a circle by mouse: integer pixels, jitter
      std::vector<Vec2> pts;
      for (const Vec2& p : test::circle(c, R))
        pts.push_back({std::round(p.x + 3 * (u(rng) - 0.5)), std::round(p.y + 3 * (u(rng) - 0.5))});
      d.add(pts);
    } else if (kind == 2) {  // a figure eight, possibly with its lobes overlapping
      const double w = 0.5 + u(rng);
      d.add(test::dense_curve([&](double t) {
        const double a = 2 * M_PI * t;
        return Vec2{c.x + R * std::sin(a), c.y + w * 0.5 * R * std::sin(2 * a)};
      }, 4 * R));
    } else if (kind == 3) {  // scribbles: random walks
      const int strokes = 1 + static_cast<int>(u(rng) * 4);
      for (int s = 0; s < strokes; ++s) {
        std::vector<Vec2> walk{{c.x + R * (u(rng) - 0.5), c.y + R * (u(rng) - 0.5)}};
        const int steps = 10 + static_cast<int>(u(rng) * 150);
        double dir = 2 * M_PI * u(rng);
        for (int q = 0; q < steps; ++q) {
          dir += (u(rng) - 0.5) * 1.5;
          walk.push_back({walk.back().x + 6 * std::cos(dir), walk.back().y + 6 * std::sin(dir)});
        }
        d.add(test::polyline(walk, false));
      }
    } else {  // an outline with a line retraced into it and back (a slit)
      auto pts = test::circle(c, R);
      const std::size_t at = pts.size() / 3;
      std::vector<Vec2> slit;
      for (int q = 0; q <= 40; ++q) slit.push_back(pts[at] + (q / 40.0 * 0.6) * (c - pts[at]));
      for (int q = 40; q >= 0; --q) slit.push_back(pts[at] + (q / 40.0 * 0.6) * (c - pts[at]));
      pts.insert(pts.begin() + static_cast<std::ptrdiff_t>(at), slit.begin(), slit.end());
      d.add(pts);
    }
    const double sls = 2 + (n % 3);
    SCOPED_TRACE("drawing " + std::to_string(n) + ", SLS " + std::to_string(sls));
    try {
      const Model m = model_of(d, params(sls));
      test::expect_closed_manifold_any(m.mesh);
      ++models;
    } catch (const ModelError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      ++refused;
    }
  }
  EXPECT_GT(models, 110u) << refused << " refused";
}
