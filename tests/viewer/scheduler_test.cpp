// The viewer's model scheduler (core/scheduler.hpp), driven as the window drives it: a
// document changed stroke by stroke and tick() each "frame". What it shows must be what
// build_model makes of the same drawing, whatever path it took there (a preview while the
// outline is drawn, the full build on a kept thread, ink fed sample by sample).
#include "core/scheduler.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/document.hpp"
#include "sketch/model.hpp"
#include "support/shapes.hpp"

using namespace sketch;
using namespace sketch::viewer;

namespace {

// Records what the scheduler told the screen, in order.
struct Recorder final : Screen {
  int models = 0, vertex_updates = 0, previews = 0, nothing = 0, ink = 0;
  std::size_t last_preview_triangles = 0;
  void show_model(const LiveModel&) override { ++models; }
  void show_vertices(const LiveModel&, const std::vector<std::uint32_t>& moved) override {
    EXPECT_FALSE(moved.empty());
    ++vertex_updates;
  }
  void show_preview(const Model& m) override { ++previews, last_preview_triangles = m.mesh.triangles.size(); }
  void show_nothing() override { ++nothing; }
  void ink_changed() override { ++ink; }
};

ModelParams small_params() {
  ModelParams p;
  p.canvas = {256, 192};
  p.inflate.sls_px = p.inflate.tec_px = 2;
  return p;
}

// Ticks until `done` (a frame every 2 ms), at most a minute: the builds run on other
// threads, on a machine that may be busy.
template <class F>
bool tick_until(ModelScheduler& m, const Document& d, Recorder& r, F done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    m.tick(d, r);
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

void draw(Document& d, const std::vector<Vec2>& pts, Tool tool = Tool::pen) {
  d.begin_stroke(tool, d.pad_sample(pts.front(), 1.0, 0));
  for (std::size_t i = 1; i < pts.size(); ++i) d.extend_stroke(d.pad_sample(pts[i], 1.0, std::int64_t(i) * 1000));
  d.end_stroke();
}

// The pen down on pts[0] and through the rest, a frame (tick) after each sample and then
// `each()`, as the window feeds the scheduler; the pen stays down.
template <class F>
void draw_ticking(Document& d, ModelScheduler& m, Recorder& r, const std::vector<Vec2>& pts, F each) {
  d.begin_stroke(Tool::pen, d.pad_sample(pts.front(), 1.0, 0));
  for (std::size_t i = 1; i < pts.size(); ++i) {
    d.extend_stroke(d.pad_sample(pts[i], 1.0, std::int64_t(i) * 1000));
    m.tick(d, r);
    each();
  }
}
void draw_ticking(Document& d, ModelScheduler& m, Recorder& r, const std::vector<Vec2>& pts) {
  draw_ticking(d, m, r, pts, [] {});
}

void expect_same_mesh(const IndexedMesh& a, const IndexedMesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.vertices.size(); ++k) worst = std::max(worst, (a.vertices[k] - b.vertices[k]).norm());
  // The live model equals a rebuild to 1e-6 px (LiveModel's own tests); the scheduler adds
  // nothing of its own to that.
  EXPECT_LT(worst, 1e-6);
}

}  // namespace

TEST(ModelScheduler, AnOutlineShowsItsPreviewThenTheFullModel) {
  Document d({256, 192});
  ModelScheduler m(small_params());
  Recorder r;
  // The outline, half drawn: the preview comes while the pen is still down.
  const auto ring = test::circle({128, 96}, 70);
  draw_ticking(d, m, r, ring);
  ASSERT_TRUE(tick_until(m, d, r, [&] { return r.previews > 0; })) << "no preview while drawing";
  EXPECT_GT(r.last_preview_triangles, 0u);
  EXPECT_EQ(r.models, 0);
  EXPECT_EQ(m.model(), nullptr);
  // The pen lifts: the full model, equal to build_model's of the drawing.
  d.end_stroke();
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready(); }));
  EXPECT_EQ(r.models, 1);
  EXPECT_EQ(m.preview(), nullptr);  // the preview gave way
  EXPECT_TRUE(m.error().empty());
  const Model want = build_model(d.to_session(), small_params());
  expect_same_mesh(m.model()->model().mesh, want.mesh);
}

TEST(ModelScheduler, InkGoesIntoTheLiveModelSampleBySample) {
  Document d({256, 192});
  ModelScheduler m(small_params());
  Recorder r;
  draw(d, test::circle({128, 96}, 70));
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready(); }));
  const int models = r.models;
  d.set_phase(Phase::shading);
  const auto line = test::polyline({{90, 96}, {166, 100}}, false);
  draw_ticking(d, m, r, line);
  d.end_stroke();
  m.tick(d, r);
  // The ink moved the model in place: no full build was due for it.
  EXPECT_FALSE(m.due());
  EXPECT_GT(r.vertex_updates + (r.models - models), 0);
  EXPECT_GT(r.ink, 0);
  const Model want = build_model(d.to_session(), small_params());
  ASSERT_GT(want.shading.moved, 0u);
  expect_same_mesh(m.model()->model().mesh, want.mesh);
}

TEST(ModelScheduler, UndoParametersAndErrorsRebuild) {
  Document d({256, 192});
  ModelScheduler m(small_params());
  Recorder r;
  draw(d, test::circle({128, 96}, 70));
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready(); }));
  const std::size_t triangles = m.model()->model().mesh.triangles.size();
  // A second outline beside the first, then undone: the first model again.
  draw(d, test::circle({40, 40}, 20));
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready() && m.model()->model().mesh.triangles.size() != triangles; }));
  d.undo();
  m.rebuild();
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready(); }));
  EXPECT_EQ(m.model()->model().mesh.triangles.size(), triangles);
  // A new IC: rebuilt with it.
  ModelParams flatter = small_params();
  flatter.inflate.ic = 0.3;
  m.set_params(flatter);
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready(); }));
  expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), flatter).mesh);
  // Parameters no model can be built with: the error, and the last model stays.
  ModelParams bad = flatter;
  bad.inflate.ic = -1;
  m.set_params(bad);
  ASSERT_TRUE(tick_until(m, d, r, [&] { return !m.due(); }));
  EXPECT_NE(m.error().find("IC"), std::string::npos) << m.error();
  ASSERT_NE(m.model(), nullptr);
  expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), flatter).mesh);
  // No outline left: nothing to show.
  m.set_params(flatter);
  d.clear();
  m.rebuild();
  ASSERT_TRUE(tick_until(m, d, r, [&] { return r.nothing > 0; }));
  EXPECT_EQ(m.model(), nullptr);
  EXPECT_TRUE(m.error().empty());
}

// A canvas with more pixels than the live model's (here a sixteenth of 256 × 192, so the
// live grid is 4 px against the parameters' 2): each lift builds on the live grid, and once
// the drawing has been still a moment the model at 2 px takes its place — each equal to
// build_model's at its own spacing, the ink included.
TEST(ModelScheduler, ALargeCanvasLiftsOnTheLiveGridThenRefines) {
  const double live_pixels = 256.0 * 192.0 / 16;
  const ModelParams fine = small_params();
  const ModelParams coarse = live_params(fine, live_pixels);
  ASSERT_DOUBLE_EQ(coarse.inflate.sls_px, 4.0);  // sqrt(16) px, above the parameters' 2
  ASSERT_DOUBLE_EQ(coarse.inflate.tec_px, 4.0);  // TEC raised with it
  Document d({256, 192});
  ModelScheduler m(fine, live_pixels);
  Recorder r;
  draw(d, test::circle({128, 96}, 70));
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready(); }));
  const bool coarse_first = !m.full_detail();  // (on a machine slow enough, the refine may have come already)
  if (coarse_first) {
    EXPECT_TRUE(m.refine_pending());
    expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), coarse).mesh);
  }
  const int models = r.models;
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.full_detail(); })) << m.refine_error();
  EXPECT_FALSE(m.refine_pending());
  EXPECT_TRUE(m.refine_error().empty());
  if (coarse_first) {
    EXPECT_GT(r.models, models);  // the refined model was shown whole
  }
  expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), fine).mesh);

  // Ink on the refined model goes into it sample by sample: no build, still at 2 px.
  d.set_phase(Phase::shading);
  const auto line = test::polyline({{90, 96}, {166, 100}}, false);
  draw_ticking(d, m, r, line);
  d.end_stroke();
  m.tick(d, r);
  EXPECT_FALSE(m.due());
  EXPECT_TRUE(m.full_detail());
  const Model inked = build_model(d.to_session(), fine);
  ASSERT_GT(inked.shading.moved, 0u);
  expect_same_mesh(m.model()->model().mesh, inked.mesh);

  // A second outline: its lift on the live grid again (the spare, coarse model), then
  // refined with the ink.
  d.set_phase(Phase::silhouette);
  draw(d, test::circle({40, 40}, 20));
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready(); }));
  if (!m.full_detail()) {
    expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), coarse).mesh);
  }
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.full_detail(); })) << m.refine_error();
  expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), fine).mesh);

  // New parameters: rebuilt on the live grid, refined with them (a refine of the old ones
  // never shows).
  ModelParams flatter = fine;
  flatter.inflate.ic = 0.3;
  m.set_params(flatter);
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready() && m.full_detail(); })) << m.refine_error();
  expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), flatter).mesh);
}

// Drawing while a refine is due holds it back; the refine that follows is of the whole
// drawing. A refine that cannot be built (the parameters' grid over its memory budget)
// says why, and the model on the live grid stays.
TEST(ModelScheduler, TheRefineWaitsForThePenAndSaysWhyItFailed) {
  const double live_pixels = 256.0 * 192.0 / 16;
  ModelParams fine = small_params();
  Document d({256, 192});
  ModelScheduler m(fine, live_pixels);
  Recorder r;
  draw(d, test::circle({128, 96}, 70));
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready(); }));
  // A shading stroke at once, its samples a frame apart: no refine starts while the pen
  // is down (each frame here is far within the 300 ms the drawing must be still).
  d.set_phase(Phase::shading);
  const auto line = test::polyline({{100, 80}, {150, 110}}, false);
  draw_ticking(d, m, r, line, [&] {
    if (!m.full_detail()) {
      EXPECT_FALSE(m.refining());
    }
  });
  d.end_stroke();
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready() && m.full_detail(); })) << m.refine_error();
  expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), fine).mesh);

  // A budget the live grid fits in and the parameters' grid does not (2 px: four times the
  // nodes of 4 px): the refine fails with the budget's message, once.
  const auto need = [&](const ModelParams& p) {
    try {
      build_model(d.to_session(), p);
      return std::string();
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
  };
  ModelParams tight = fine;
  tight.inflate.sls_px = tight.inflate.tec_px = 1;  // the live grid stays 4 px
  for (std::size_t budget = std::size_t(1) << 20; budget < (std::size_t(1) << 32); budget *= 2) {
    tight.inflate.memory_budget = budget;
    if (!need(live_params(tight, live_pixels)).empty()) continue;  // not even the live grid fits
    if (need(tight).empty()) {
      GTEST_SKIP() << "no budget between the two grids' needs";
    }
    break;
  }
  m.set_params(tight);
  ASSERT_TRUE(tick_until(m, d, r, [&] { return m.ready() && !m.refine_pending(); }));
  EXPECT_FALSE(m.full_detail());
  EXPECT_NE(m.refine_error().find("is the finest that fits"), std::string::npos) << m.refine_error();
  expect_same_mesh(m.model()->model().mesh, build_model(d.to_session(), live_params(tight, live_pixels)).mesh);
}
