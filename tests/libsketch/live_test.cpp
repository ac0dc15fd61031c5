// The live model (sketch/live.hpp) equals a full rebuild: after every shading stroke of
// gallery examples fed sample by sample, and after undo and redo, every vertex is where
// build_model of the same session puts it (to 1e-6 px), and so are the canvas and the
// height field.
#include "sketch/live.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stop_token>

#include "sketch/shading/canvas.hpp"
#include "support/shapes.hpp"

using namespace sketch;

namespace {

// The session with only its first `shading` shading strokes.
Session prefix(const Session& s, std::size_t shading) {
  Session out = s;
  out.strokes.clear();
  std::size_t n = 0;
  for (const Stroke& st : s.strokes) {
    if (st.phase == Phase::shading && n++ >= shading) continue;
    out.strokes.push_back(st);
  }
  return out;
}

void expect_same(const Model& live, const Model& full, const std::string& where) {
  ASSERT_EQ(live.mesh.vertices.size(), full.mesh.vertices.size()) << where;
  double worst = 0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < full.mesh.vertices.size(); ++i) {
    const double d = (live.mesh.vertices[i] - full.mesh.vertices[i]).norm();
    if (d > worst) worst = d, at = i;
  }
  EXPECT_LE(worst, 1e-6) << where << ": vertex " << at << " off by " << worst << " (live " << live.mesh.vertices[at] << ", full " << full.mesh.vertices[at] << ")";
  ASSERT_EQ(live.height_field.pixels.size(), full.height_field.pixels.size()) << where;
  for (std::size_t i = 0; i < full.height_field.pixels.size(); ++i)
    ASSERT_EQ(live.height_field.pixels[i], full.height_field.pixels[i]) << where << ": pixel " << i;
  ASSERT_EQ(live.canvas.pixels, full.canvas.pixels) << where;
}

}  // namespace

class LiveEqualsRebuild : public ::testing::TestWithParam<std::string> {};

TEST_P(LiveEqualsRebuild, AfterEveryStrokeAndUndo) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/" + GetParam() + ".jsonl");
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 2;
  if (GetParam() == "leaf") p.inflate.ic = 0, p.inflate.thickness_px = 24;
  LiveModel live(p);
  live.set_session(prefix(s, 0));
  const auto strokes = shading_strokes(s, p.canvas);
  ASSERT_GT(strokes.size(), 3u);
  std::size_t k = 0, renormalized_whole = 0, renormalized_part = 0;
  for (const InkStroke& ink : strokes) {
    live.begin_ink(ink.eraser, ink.points[0], ink.pressure[0]);
    for (std::size_t i = 1; i < ink.points.size(); ++i) {
      live.extend_ink(ink.points[i], ink.pressure[i]);
      if (live.last().renormalized)
        ++(live.last().vertices >= live.model().mesh.vertices.size() / 10 ? renormalized_whole : renormalized_part);
    }
    live.end_ink();
    ++k;
    expect_same(live.model(), build_model(prefix(s, k), p), GetParam() + " after stroke " + std::to_string(k));
    if (::testing::Test::HasFatalFailure()) return;
  }
  // Both ways a renormalization is redone were taken and checked above: over the vertices
  // of the depth box, and over the whole mesh when they are a tenth of it or more (the
  // leaf's all fall on less).
  EXPECT_GT(renormalized_part, 0u);
  if (GetParam() != "leaf") {
    EXPECT_GT(renormalized_whole, 0u);
  }
  // Undo two strokes, then redo one: the whole drawing again, the outline's mesh kept.
  live.set_session(prefix(s, k - 2));
  expect_same(live.model(), build_model(prefix(s, k - 2), p), GetParam() + " after undo");
  live.set_session(prefix(s, k - 1));
  expect_same(live.model(), build_model(prefix(s, k - 1), p), GetParam() + " after redo");
}

INSTANTIATE_TEST_SUITE_P(Gallery, LiveEqualsRebuild, ::testing::Values("almond", "fish", "leaf", "dress"));

// A parameter change that keeps the outline's mesh (the light, the SFS sweeps, the depth)
// still rebuilds everything that depends on it, the blank paper's depth included: equal to
// build_model with the new parameters.
TEST(LiveModel, ShadingParameterChangeEqualsRebuild) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/almond.jsonl");
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 3;
  LiveModel live(p);
  live.set_session(s);
  expect_same(live.model(), build_model(s, p), "first build");
  p.shading.sfs.light = {0.3, -0.2, 0.93};
  p.shading.sfs.iterations = 3;
  p.shading.apply.depth_px = 9;
  live.set_params(p);
  live.set_session(s);
  expect_same(live.model(), build_model(s, p), "after the light, sweeps and depth changed");
}

// A change of the mesh alone (IC, then the thickness at IC = 0, then the carving depth)
// keeps the canvas, its depth and the height field of the ink drawn stroke by stroke (the
// strokes the viewer fed are the session's own), and the model still equals build_model
// with the new parameters; a new brush paints everything again. A change of IC that keeps
// its sign, or of the thickness at IC = 0, moves the outline mesh's heights alone (no
// solve); IC to or from 0 inflates again.
TEST(LiveModel, MeshOnlyChangesKeepTheInkAndEqualRebuild) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/fish.jsonl");
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 3;
  LiveModel live(p);
  live.set_session(prefix(s, 0));
  for (const InkStroke& ink : shading_strokes(s, p.canvas)) {
    live.begin_ink(ink.eraser, ink.points[0], ink.pressure[0]);
    for (std::size_t i = 1; i < ink.points.size(); ++i) live.extend_ink(ink.points[i], ink.pressure[i]);
    live.end_ink();
  }
  enum Outline { kept_mesh, heights, inflated };
  auto change = [&](const char* what, bool kept, Outline outline) {
    live.set_params(p);
    live.set_session(s);
    EXPECT_EQ(live.last().ink_kept, kept) << what;
    bool solved = false, reheighted = false;
    for (const StageTime& st : live.last().outline) solved |= st.stage == "solve", reheighted |= st.stage == "heights";
    EXPECT_EQ(solved, outline == inflated) << what;
    EXPECT_EQ(reheighted, outline == heights) << what;
    expect_same(live.model(), build_model(s, p), what);
  };
  p.inflate.ic = 0.9;
  change("IC 0.9", true, heights);
  p.inflate.ic = 0, p.inflate.thickness_px = 20;
  change("IC 0, thickness 20", true, inflated);
  p.inflate.thickness_px = 30;
  change("thickness 30", true, heights);
  p.shading.apply.depth_px = 10;
  change("carving depth 10", true, kept_mesh);
  p.shading.brush.radius_px = 5;
  change("brush 5 px", false, kept_mesh);
  p.inflate.ic = 0.6, p.inflate.thickness_px = 0;
  change("IC 0.6 after the brush", true, inflated);
  p.inflate.ic = 0.3;
  change("IC 0.3", true, heights);
}

// The boxes the live model keeps (where the canvas is inked, where the depth differs from
// blank paper's) and its start from blank paper's solve: an eraser across earlier ink
// (the field's peak falls: a renormalization), ink again, then all ink undone and a first
// stroke on blank paper again — each equal to build_model of the same session.
TEST(LiveModel, EraserAndInkOnBlankPaperAgainEqualRebuild) {
  const Session s = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/almond.jsonl");
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 3;
  std::vector<const Stroke*> ink;
  std::uint64_t last_id = 0;
  for (const Stroke& st : s.strokes) {
    if (st.phase == Phase::shading) ink.push_back(&st);
    last_id = std::max<std::uint64_t>(last_id, st.id);
  }
  ASSERT_GE(ink.size(), 3u);
  Session e = prefix(s, 2);
  Stroke eraser = *ink[0];
  eraser.tool = Tool::eraser, eraser.id = static_cast<decltype(eraser.id)>(last_id + 1);
  for (Sample& smp : eraser.samples) smp.stroke = eraser.id;
  e.strokes.push_back(eraser);
  e.strokes.push_back(*ink[2]);

  LiveModel live(p);
  live.set_session(prefix(e, 0));
  const auto strokes = shading_strokes(e, p.canvas);
  ASSERT_EQ(strokes.size(), 4u);
  ASSERT_TRUE(strokes[2].eraser);
  for (std::size_t k = 0; k < strokes.size(); ++k) {
    const InkStroke& st = strokes[k];
    live.begin_ink(st.eraser, st.points[0], st.pressure[0]);
    for (std::size_t i = 1; i < st.points.size(); ++i) live.extend_ink(st.points[i], st.pressure[i]);
    live.end_ink();
    expect_same(live.model(), build_model(prefix(e, k + 1), p), "after stroke " + std::to_string(k + 1));
    if (::testing::Test::HasFatalFailure()) return;
  }
  live.set_session(prefix(e, 0));
  expect_same(live.model(), build_model(prefix(e, 0), p), "all ink undone");
  const InkStroke& first = strokes[0];
  live.begin_ink(false, first.points[0], first.pressure[0]);
  for (std::size_t i = 1; i < first.points.size(); ++i) live.extend_ink(first.points[i], first.pressure[i]);
  live.end_ink();
  expect_same(live.model(), build_model(prefix(e, 1), p), "a first stroke on blank paper again");
}

// A rebuild of the outline stopped by its stop_token (the viewer's refine, when the pen
// comes down again) throws ModelCancelled and leaves the last model as it was; the next
// set_session builds the drawing as if the stopped one had never started.
TEST(LiveModel, AStoppedOutlineLeavesTheLastModel) {
  const Session fish = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/fish.jsonl");
  const Session leaf = read_session_file(std::string(SKETCH_SOURCE_DIR) + "/examples/leaf.jsonl");
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 3;
  LiveModel live(p);
  live.set_session(fish);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(live.set_session(leaf, stop.get_token()), ModelCancelled);
  expect_same(live.model(), build_model(fish, p), "after the stopped rebuild");
  live.set_session(leaf);
  expect_same(live.model(), build_model(leaf, p), "the next drawing");
  // Ink alone does not stop: the outline is the same, nothing is rebuilt.
  live.set_session(fish);
  EXPECT_NO_THROW(live.set_session(prefix(fish, 1), stop.get_token()));
  expect_same(live.model(), build_model(prefix(fish, 1), p), "ink with a stop requested");
}

// The live grid: as many nodes as `live_pixels` of canvas at SLS 1, never finer than the
// parameters' own, TEC in proportion; the preview's 4 px scaled with it.
TEST(LiveModel, TheLiveGridGrowsWithTheCanvas) {
  ModelParams p;
  p.canvas = {3840, 2160};
  const ModelParams l = live_params(p);
  EXPECT_NEAR(l.inflate.sls_px, std::sqrt(3840.0 * 2160.0 / (1024.0 * 768.0)), 1e-12);  // 3.2476
  EXPECT_NEAR(l.inflate.tec_px, l.inflate.sls_px, 1e-12);
  EXPECT_NEAR(double(p.canvas.width) * p.canvas.height / (l.inflate.sls_px * l.inflate.sls_px), 1024.0 * 768.0, 1e-6);
  EXPECT_NEAR(outline_preview(p).inflate.sls_px, 4 * l.inflate.sls_px, 1e-12);
  // Coarser already, or a canvas no larger than the live one: unchanged.
  p.inflate.sls_px = 5, p.inflate.tec_px = 2;
  EXPECT_EQ(live_params(p).inflate.sls_px, 5);
  EXPECT_EQ(live_params(p).inflate.tec_px, 2);
  p.inflate.sls_px = 2;
  EXPECT_NEAR(live_params(p).inflate.tec_px, 2 * l.inflate.sls_px / 2, 1e-12);  // TEC × (3.25 / 2)
  p.canvas = {1024, 768};
  p.inflate.sls_px = p.inflate.tec_px = 1;
  EXPECT_EQ(live_params(p).inflate.sls_px, 1);
  EXPECT_EQ(outline_preview(p).inflate.sls_px, 4);
  p.canvas = {726, 1026};  // the kiosk's paper on a 1920 × 1080 screen: 745 k px
  EXPECT_EQ(live_params(p).inflate.sls_px, 1);
}
