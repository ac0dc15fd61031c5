// The viewer's window-free logic: phases, undo/redo, pressure mapping, replay timing,
// camera math, layout and buttons.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/camera.hpp"
#include "core/document.hpp"
#include "core/replay.hpp"
#include "core/files.hpp"
#include "core/gizmo.hpp"
#include "core/guide.hpp"
#include "core/layout.hpp"
#include "core/pen_input.hpp"
#include "core/take_home.hpp"
#include "sketch/model.hpp"
#include "support/shapes.hpp"

using namespace sketch;
using namespace sketch::viewer;

namespace {
void draw(Document& d, const std::vector<Vec2>& pts, Tool tool = Tool::pen, double pressure = 1.0) {
  d.begin_stroke(tool, d.pad_sample(pts.front(), pressure, 0));
  for (std::size_t i = 1; i < pts.size(); ++i) d.extend_stroke(d.pad_sample(pts[i], pressure, std::int64_t(i) * 1000));
  d.end_stroke();
}
}  // namespace

TEST(Document, PhasesFollowTheThesisFlow) {
  Document d;
  EXPECT_EQ(d.phase(), Phase::silhouette);  // draw the silhouette first
  draw(d, test::circle({512, 384}, 200));
  d.toggle_phase();  // one action: key, button or barrel button
  EXPECT_EQ(d.phase(), Phase::shading);
  draw(d, test::polyline({{400, 380}, {600, 390}}, false));
  draw(d, test::polyline({{450, 300}, {460, 450}}, false), Tool::eraser);  // the eraser removes shading
  ASSERT_EQ(d.strokes().size(), 3u);
  EXPECT_EQ(d.strokes()[1].phase, Phase::shading);
  EXPECT_EQ(d.strokes()[2].tool, Tool::eraser);
  EXPECT_EQ(d.silhouette_strokes(), 1u);
  // The eraser end in the silhouette phase draws nothing.
  d.set_phase(Phase::silhouette);
  draw(d, test::polyline({{0, 0}, {10, 10}}, false), Tool::eraser);
  EXPECT_EQ(d.strokes().size(), 3u);
}

TEST(Document, UndoRedoClear) {
  Document d;
  const auto r0 = d.revision();
  draw(d, test::circle({512, 384}, 100));
  draw(d, test::circle({200, 200}, 50));
  EXPECT_GT(d.revision(), r0);
  d.undo();
  EXPECT_EQ(d.strokes().size(), 1u);
  EXPECT_TRUE(d.can_redo());
  d.redo();
  EXPECT_EQ(d.strokes().size(), 2u);
  d.undo();
  draw(d, test::circle({700, 400}, 40));  // a new stroke drops the redo history
  EXPECT_FALSE(d.can_redo());
  d.clear();
  EXPECT_TRUE(d.strokes().empty());
  EXPECT_FALSE(d.can_undo());
  EXPECT_EQ(d.phase(), Phase::silhouette);
}

TEST(Document, SessionRoundTripAndModel) {
  Document d;
  draw(d, test::circle({512, 384}, 150), Tool::pen, 0.7);
  d.toggle_phase();
  draw(d, test::polyline({{450, 380}, {580, 390}}, false), Tool::pen, 0.5);
  const Session s = d.to_session();
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_EQ(s.strokes[1].phase, Phase::shading);
  EXPECT_DOUBLE_EQ(s.strokes[0].samples[0].pressure, 0.7);
  const auto path = std::filesystem::temp_directory_path() / ("viewer-doc-" + std::to_string(::getpid()) + ".jsonl");
  d.save(path.string());
  Document back;
  back.load(read_session_file(path.string()));
  std::filesystem::remove(path);
  ASSERT_EQ(back.strokes().size(), 2u);
  EXPECT_NEAR(back.canvas_point(back.strokes()[0].samples[10]).x, d.canvas_point(d.strokes()[0].samples[10]).x, 1e-9);
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 4;
  EXPECT_TRUE(analyze(build_model(back.to_session(), p).mesh).closed_manifold());
}

TEST(Document, PressureDrivesLineWidth) {
  EXPECT_DOUBLE_EQ(line_width(1.0, 3.0), 6.0);
  EXPECT_DOUBLE_EQ(line_width(0.0, 3.0), 1.5);
  EXPECT_LT(line_width(0.3, 3.0), line_width(0.6, 3.0));
  EXPECT_DOUBLE_EQ(line_width(0.0, 0.5), 1.0);  // never thinner than a pixel
}

TEST(Replay, StrokesAppearWithTheirOriginalTiming) {
  test::SessionBuilder b;  // samples 1 ms apart
  b.stroke(test::circle({512, 384}, 50));
  const std::size_t n = b.session.strokes[0].samples.size();
  Document d;
  SessionPlayer p(b.session, 2.0);  // twice as fast
  EXPECT_EQ(p.duration_us(), static_cast<std::int64_t>((n - 1) * 1000 / 2));
  p.advance(d, 0);
  EXPECT_TRUE(d.drawing());
  p.advance(d, 50'000);  // 50 ms at ×2 = 100 samples
  EXPECT_EQ(d.current()->samples.size(), 101u);
  EXPECT_FALSE(p.advance(d, 10'000'000));
  EXPECT_FALSE(d.drawing());
  EXPECT_EQ(d.strokes().size(), 1u);
}

TEST(Camera, FrontViewMapsTheCanvasOntoTheViewport) {
  Camera c;
  Bounds b;
  b.lo = Vec3(0, 0, -100);
  b.hi = Vec3(1024, 768, 100);
  c.frame(b, View::front, 1.0);
  const Mat4 m = multiply(c.projection(1024, 768), c.view_matrix());
  const Vec3 lo = transform(m, Vec3(0, 0, 0)), hi = transform(m, Vec3(1024, 768, 0));
  EXPECT_NEAR(lo[0], -1, 1e-5);
  EXPECT_NEAR(lo[1], -1, 1e-5);
  EXPECT_NEAR(hi[0], 1, 1e-5);
  EXPECT_NEAR(hi[1], 1, 1e-5);
  // Side view at the same scale: z runs horizontally (the front, +z, on the left).
  c.frame(b, View::side, 1.0);
  const Mat4 s = multiply(c.projection(1024, 768), c.view_matrix());
  EXPECT_NEAR(transform(s, Vec3(512, 384, 0))[0], 0, 1e-5);
  // Same scale as the front view: 384 px of depth is 384 of the 512 half-width pixels.
  EXPECT_NEAR(transform(s, Vec3(512, 384, 384))[0] - transform(s, Vec3(512, 384, 0))[0], -0.75, 1e-5);
}

TEST(Camera, OrbitZoomPan) {
  Camera c;
  Bounds b;
  b.lo = Vec3(-1, -1, -1), b.hi = Vec3(1, 1, 1);
  c.frame(b, View::iso);
  const double d0 = c.distance();
  c.zoom(2);
  EXPECT_DOUBLE_EQ(c.distance(), d0 / 2);
  c.orbit(0, 10);  // pitch is clamped short of the pole
  EXPECT_LE(c.pitch(), 1.5);
  const Vec3 before = c.eye();
  c.pan(100, 0, 500);
  EXPECT_GT((c.eye() - before).norm(), 0);
  // The view matrix stays orthonormal.
  const Mat4 v = c.view_matrix();
  for (int r = 0; r < 3; ++r) {
    const double len = std::sqrt(v[r] * v[r] + v[4 + r] * v[4 + r] + v[8 + r] * v[8 + r]);
    EXPECT_NEAR(len, 1, 1e-5);
  }
  c.reset();
  EXPECT_DOUBLE_EQ(c.distance(), d0);
}

TEST(Layout, PadAndModelShareTheWorkArea) {
  const Rect work{0, 20, 980, 680};
  const Areas a = split_areas(work, Layout::side_by_side);
  EXPECT_EQ(a.pad.w + a.model.w, 980);
  EXPECT_EQ(a.pad.y, 20);
  EXPECT_EQ(a.model.x, a.pad.x + a.pad.w);
  EXPECT_EQ(split_areas(work, Layout::model_only).pad.w, 0);
  EXPECT_EQ(split_areas(work, Layout::model_only).model.w, 980);
  EXPECT_EQ(split_areas(work, Layout::sketch_only).model.w, 0);
  EXPECT_DOUBLE_EQ(next_brush(kBrushSmall), kBrushMedium);
  EXPECT_DOUBLE_EQ(next_brush(kBrushLarge), kBrushSmall);
}

// The status line tells a newcomer what to do next, step by step.
TEST(Guide, SaysWhatToDoNext) {
  GuideState g;
  EXPECT_EQ(guide(g), "Draw the outline of an object with the mouse");
  g.pen = true;
  EXPECT_EQ(guide(g), "Draw the outline of an object with the pen");
  g.drawing = true;
  EXPECT_NE(guide(g).find("Close the outline"), std::string::npos);
  g.drawing = false, g.outline_strokes = 1, g.has_model = true;
  EXPECT_NE(guide(g).find("press TAB"), std::string::npos);
  g.phase = Phase::shading;
  EXPECT_NE(guide(g).find("Shade inside the outline"), std::string::npos);
  g.kiosk = true;
  EXPECT_NE(guide(g).find("press SHADE"), std::string::npos);
  g.shading_strokes = 3;
  EXPECT_NE(guide(g).find("NEW"), std::string::npos);
  g.model_error = "silhouette encloses no area";
  EXPECT_NE(guide(g).find("cannot be modelled: silhouette encloses no area"), std::string::npos);
  for (auto* state : {&g}) EXPECT_EQ(guide(*state).find('\n'), std::string::npos);
  // The kiosk's code on screen, and the attract loop inviting a visitor.
  g.model_error.clear(), g.take_home = true;
  EXPECT_NE(guide(g).find("Scan the code"), std::string::npos);
  g.attract = true;
  EXPECT_NE(guide(g).find("Touch the screen"), std::string::npos);
  EXPECT_EQ(guide(g).find("Keep shading"), std::string::npos);
}

// The take-home settings an operator gives: refused with the reason when they cannot work.
TEST(TakeHome, SettingsThatCannotWorkAreRefused) {
  const auto dir = (std::filesystem::temp_directory_path() / ("sketch-take-home-" + std::to_string(::getpid()))).string();
  auto refused = [&](TakeHomeSettings s, const std::string& why) {
    try {
      check_take_home(s);
      ADD_FAILURE() << "accepted: " << s.dir << " " << s.url;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused({dir, "", 3, 1}, "--take-home-url");
  refused({dir, "ftp://host/x", 3, 1}, "must be http://");
  refused({dir, "http://host:8080/a b", 3, 1}, "must be http://");
  refused({dir, "http://host:8080", 0.1, 1}, "--take-home-after");
  refused({"/proc/sketch-no-such-folder", "http://host:8080", 3, 1}, "not a folder this user can write");
  EXPECT_NO_THROW(check_take_home({dir, "http://192.168.1.20:8080", 3, 1}));
  EXPECT_NO_THROW(check_take_home({dir, "https://kiosk.example/models/", 3, 1}));
  std::filesystem::remove_all(dir);
}

// A QR code as ISO/IEC 18004 draws one: 17 + 4·version modules a side, the three finder
// patterns (7×7: a dark ring, a light ring, a dark 3×3 core) in three corners.
TEST(TakeHome, QrCodeHasTheStandardsShape) {
  const QrCode q = make_qr("http://192.168.1.20:8080/m/visit-20261220-041500-12");
  ASSERT_GT(q.size, 21);
  EXPECT_EQ((q.size - 17) % 4, 0);
  for (auto [ox, oy] : {std::pair{0, 0}, std::pair{q.size - 7, 0}, std::pair{0, q.size - 7}})
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 7; ++x) {
        const int ring = std::max(std::abs(x - 3), std::abs(y - 3));
        EXPECT_EQ(q.at(ox + x, oy + y), ring != 2) << "finder at " << ox << "," << oy << " module " << x << "," << y;
      }
  // The fourth corner is data, not a finder.
  int dark = 0;
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 7; ++x) dark += q.at(q.size - 7 + x, q.size - 7 + y);
  EXPECT_LT(dark, 49);
  EXPECT_THROW(make_qr(std::string(8000, 'a')), std::invalid_argument);  // more than a QR code holds
}

// What a visitor takes home: every file whole, the record last and naming them; saved
// again under the same name it replaces them, with nothing temporary left.
TEST(TakeHome, SavesWholeFilesAndTheRecordLast) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sketch-keepsake-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  TakeHomeSettings s{dir.string(), "http://127.0.0.1:8080/", 3, 3'000'000};
  check_take_home(s);
  Document d;
  draw(d, test::circle({512, 384}, 150));
  Keepsake k;
  k.name = visitor_name(0, 7);
  EXPECT_TRUE(k.name.starts_with("visit-19700101-") || k.name.starts_with("visit-1969")) << k.name;  // local time
  EXPECT_TRUE(k.name.ends_with("-7")) << k.name;
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 4;
  const Model m = build_model(d.to_session(), p);
  k.mesh = m.mesh, k.canvas = m.canvas, k.canvas_size = d.canvas(), k.session = d.to_session(), k.params = p;
  k.poster_w = 4, k.poster_h = 3, k.poster_rgba.assign(4 * 3 * 4, 200);
  const std::string url = save_keepsake(s, k);
  EXPECT_EQ(url, "http://127.0.0.1:8080/m/" + k.name);
  for (const char* ext : {".glb", ".png", ".session.jsonl", ".json"}) EXPECT_TRUE(fs::exists(dir / (k.name + ext))) << ext;
  const auto record_time = fs::last_write_time(dir / (k.name + ".json"));
  for (const char* ext : {".glb", ".png", ".session.jsonl"}) EXPECT_LE(fs::last_write_time(dir / (k.name + ext)), record_time);
  std::ifstream rec(dir / (k.name + ".json"));
  const std::string text((std::istreambuf_iterator<char>(rec)), {});
  EXPECT_NE(text.find("\"ok\": true"), std::string::npos) << text;
  EXPECT_NE(text.find("\"closed\": true"), std::string::npos) << text;
  EXPECT_NE(text.find(k.name + ".glb"), std::string::npos) << text;
  // The saved drawing is the drawing.
  EXPECT_EQ(read_session_file((dir / (k.name + ".session.jsonl")).string()).strokes.size(), 1u);
  draw(d, test::circle({300, 300}, 50));
  k.session = d.to_session();
  EXPECT_EQ(save_keepsake(s, k), url);
  EXPECT_EQ(read_session_file((dir / (k.name + ".session.jsonl")).string()).strokes.size(), 2u);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  EXPECT_EQ(files, 4);
  fs::remove_all(dir);
}

// The light gizmo: a disc point and back, always in front of the drawing plane.
TEST(Gizmo, LightOnTheDiscAndBack) {
  for (const Light l : {Light{0, 0, 1}, Light{0.3, -0.2, 0.9}, Light{-0.7, 0.1, 0.3}}) {
    const Vec2 d = light_to_disc(l);
    const Light back = disc_to_light(d);
    const double n = std::sqrt(l.x * l.x + l.y * l.y + l.z * l.z);
    EXPECT_NEAR(back.x, l.x / n, 1e-12);
    EXPECT_NEAR(back.y, l.y / n, 1e-12);
    EXPECT_NEAR(back.z, l.z / n, 1e-12);
  }
  const Light edge = disc_to_light({3, 4});  // far outside: onto the rim, still lit from the front
  EXPECT_GE(edge.z, 0.05 - 1e-12);
  EXPECT_NEAR(edge.x * edge.x + edge.y * edge.y + edge.z * edge.z, 1, 1e-12);
  EXPECT_NEAR(edge.y / edge.x, 4.0 / 3.0, 1e-12);
}

// The open dialog lists folders first, then sessions and traces; opening a trace decodes it.
TEST(Files, ListsDrawingsAndOpensTraces) {
  const auto entries = list_folder(std::string(SKETCH_SOURCE_DIR) + "/examples");
  ASSERT_FALSE(entries.empty());
  EXPECT_EQ(entries.front().name, "..");
  bool json = false, trace = false;
  for (const auto& e : entries) {
    EXPECT_TRUE(e.folder || e.name.find(".jsonl") != std::string::npos || e.name.find(".txt") != std::string::npos) << e.name;
    json = json || e.name == "almond.jsonl", trace = trace || e.name == "almond.hid.txt";
  }
  EXPECT_TRUE(json && trace);
  const Session from_trace = open_drawing(std::string(SKETCH_SOURCE_DIR) + "/examples/almond.hid.txt");
  const Session from_session = open_drawing(std::string(SKETCH_SOURCE_DIR) + "/examples/almond.jsonl");
  EXPECT_EQ(from_trace.strokes.size(), from_session.strokes.size());
  EXPECT_THROW(open_drawing(std::string(SKETCH_SOURCE_DIR) + "/README.md.txt"), std::exception);
  EXPECT_EQ(with_extension("a", ".jsonl"), "a.jsonl");
  EXPECT_EQ(with_extension("a.JSONL", ".jsonl"), "a.JSONL");
}

// The pad works the viewer: button 1 toggles the phase on press (not on release, not on
// the auto-repeat the decoder already removed), buttons 2-5 and the dials become the
// app's actions in order; strips do nothing yet.
TEST(PenInput, PadButtonsAndDialsBindToActions) {
  Document doc;
  PenInput in;
  EXPECT_FALSE(in.pad_seen());
  const Phase start = doc.phase();
  auto button = [](int k, int v) { return Event{PadEvent{1, 0, PadControl::button, k, v, 1}}; };
  EXPECT_TRUE(in.apply(button(0, 1), doc));
  EXPECT_NE(doc.phase(), start);
  EXPECT_FALSE(in.apply(button(0, 0), doc));
  EXPECT_NE(doc.phase(), start);
  in.apply(button(1, 1), doc);
  in.apply(button(2, 1), doc);
  in.apply(button(3, 1), doc);
  in.apply(button(4, 1), doc);
  in.apply(button(7, 1), doc);  // unbound
  in.apply(Event{PadEvent{1, 0, PadControl::dial, 0, 1, 0}}, doc);
  in.apply(Event{PadEvent{1, 0, PadControl::dial, 0, -1, 0}}, doc);
  in.apply(Event{PadEvent{1, 0, PadControl::strip, 0, 3, 0}}, doc);
  EXPECT_TRUE(in.pad_seen());
  const std::vector<PadAction> want = {PadAction::toggle_phase, PadAction::undo,         PadAction::redo,
                                       PadAction::next_brush,   PadAction::new_drawing,  PadAction::brush_larger,
                                       PadAction::brush_smaller};
  EXPECT_EQ(in.take_pad_actions(), want);
  EXPECT_TRUE(in.take_pad_actions().empty());
  EXPECT_STREQ(describe(PadAction::undo), "undo");
}

// A touch ring (Wacom's 72 positions) sizes the brush like a dial: a step per 4
// positions travelled, the short way round across 71 → 0, nothing for a finger that
// just landed or lifted.
TEST(PenInput, RingSizesTheBrush) {
  Document doc;
  PenInput in;
  auto ring = [](int v) { return Event{PadEvent{1, 0, PadControl::ring, 0, v, 71}}; };
  EXPECT_FALSE(in.apply(ring(10), doc));  // landed
  EXPECT_FALSE(in.apply(ring(12), doc));  // 2 < 4
  EXPECT_TRUE(in.apply(ring(15), doc));   // +5 from 10: larger
  EXPECT_TRUE(in.apply(ring(70), doc));   // 15 → 70 is −17 the short way: smaller
  EXPECT_TRUE(in.apply(ring(3), doc));    // 70 → 3 is +5 across the zero: larger
  EXPECT_FALSE(in.apply(ring(-1), doc));  // lifted
  EXPECT_FALSE(in.apply(ring(40), doc));  // landed again: no jump from 3
  const std::vector<PadAction> want = {PadAction::brush_larger, PadAction::brush_smaller, PadAction::brush_larger};
  EXPECT_EQ(in.take_pad_actions(), want);
}

// The default bindings beyond buttons 1-5: the keys pads send as shortcuts (HID usages:
// z 0x1d undo, y 0x1c redo, [ 0x2f and ] 0x30 the brush, = 0x2e and - 0x2d zoom), dial 2
// and ring 2 the zoom, strip 1 the zoom (a step per eighteenth of its length, up = in).
TEST(PenInput, DefaultBindingsOfKeysRingsAndStrips) {
  Document doc;
  PenInput in;
  auto key = [](int usage) { return Event{PadEvent{1, 0, PadControl::button, 256 + usage, 1, 1}}; };
  for (int u : {0x1d, 0x1c, 0x2f, 0x30, 0x2e, 0x2d}) in.apply(key(u), doc);
  in.apply(Event{PadEvent{1, 0, PadControl::dial, 1, 2, 0}}, doc);
  in.apply(Event{PadEvent{1, 0, PadControl::ring, 1, 10, 71}}, doc);
  in.apply(Event{PadEvent{1, 0, PadControl::ring, 1, 5, 71}}, doc);  // −5 ≥ 72/18 = 4: out
  // A strip of 0..4095: steps of 4096/18 = 227 (integer).
  auto strip = [](int v) { return Event{PadEvent{1, 0, PadControl::strip, 0, v, 4095}}; };
  in.apply(strip(1000), doc);  // landed
  in.apply(strip(1200), doc);  // 200 < 227: nothing
  in.apply(strip(1300), doc);  // +300: in
  in.apply(strip(1000), doc);  // −300: out
  in.apply(strip(-1), doc);    // lifted
  in.apply(strip(3000), doc);  // landed: no step
  const std::vector<PadAction> want = {PadAction::undo,    PadAction::redo,     PadAction::brush_smaller,
                                       PadAction::brush_larger, PadAction::zoom_in, PadAction::zoom_out,
                                       PadAction::zoom_in, PadAction::zoom_out, PadAction::zoom_in,
                                       PadAction::zoom_out};
  EXPECT_EQ(in.take_pad_actions(), want);
}

// A tablet's settings file rebinds its controls when the tablet appears; a file that does
// not parse leaves the defaults and says why; another tablet keeps the defaults.
TEST(PenInput, SettingsFileRebindsThePad) {
  const auto dir = std::filesystem::temp_directory_path() / ("sketch-bindings-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "28bd-0905.json") << R"({"pad": {"button 1": "undo", "key z": "none", "dial 1": "zoom"}})";
    std::ofstream(dir / "256c-006d.json") << "{\n \"pad\": {\"dial 1\": \"undo\"}\n}";
  }
  Document doc;
  PenInput in;
  in.set_bindings_lookup([&](const DeviceInfo& d) { return load_bindings(dir.string(), d.vendor_id, d.product_id); });
  DeviceInfo deco{1, "Deco", 0x28bd, 0x0905, 254.0, 158.75, 8191, 0, 0, "xppen", false};
  DeviceInfo huion{2, "H640P", 0x256c, 0x006d, 160.0, 100.0, 8191, 0, 0, "huion-v2", false};
  DeviceInfo other{3, "Intuos", 0x056a, 0x0374, 152.0, 95.0, 4095, 0, 0, "generic", false};
  for (const auto& d : {deco, huion, other}) in.apply(Event{d}, doc);
  EXPECT_EQ(in.bindings_source(1), "from " + (dir / "28bd-0905.json").string());
  EXPECT_NE(in.bindings_source(2).find("256c-006d.json: line 2: pad: dial 1: \"undo\" is not an action"), std::string::npos)
      << in.bindings_source(2);
  EXPECT_EQ(in.bindings_source(3), "default bindings");
  const Phase start = doc.phase();
  for (int device : {1, 2, 3}) {
    in.apply(Event{PadEvent{device, 0, PadControl::button, 0, 1, 1}}, doc);
    in.apply(Event{PadEvent{device, 0, PadControl::button, 256 + 0x1d, 1, 1}}, doc);
    in.apply(Event{PadEvent{device, 0, PadControl::dial, 0, 1, 0}}, doc);
  }
  // Deco: undo, (z unbound), zoom in; Huion and Intuos: phase, undo, larger brush.
  const std::vector<PadAction> want = {PadAction::undo,         PadAction::zoom_in,      PadAction::toggle_phase,
                                       PadAction::undo,         PadAction::brush_larger, PadAction::toggle_phase,
                                       PadAction::undo,         PadAction::brush_larger};
  EXPECT_EQ(in.take_pad_actions(), want);
  EXPECT_EQ(doc.phase(), start);  // toggled twice
  const auto lines = in.bindings(1).describe();
  EXPECT_NE(std::find(lines.begin(), lines.end(), "button 1: undo"), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "dial 1: zoom"), lines.end());
  EXPECT_EQ(std::find(lines.begin(), lines.end(), "key z: undo"), lines.end());
  std::filesystem::remove_all(dir);
}

// A pen display mapped to a monitor lands where the app's screen mapping says; without a
// connected monitor of that name, onto the canvas like any tablet.
TEST(PenInput, PenDisplayMapsThroughTheMonitor) {
  Document doc;
  PenInput in;
  std::vector<std::string> asked;
  in.set_screen_mapping([&](const std::string& name, double x, double y) -> std::optional<Vec2> {
    asked.push_back(name);
    if (name != "DP-1") return std::nullopt;
    return Vec2{100 + 200 * x, 50 + 100 * y};  // the monitor covers 200 × 100 canvas pixels at (100, 50)
  });
  DeviceInfo display{1, "Kamvas", 0x256c, 0x006b, 409.0, 230.0, 8191, 0, 0, "generic", false};
  display.monitor = "DP-1";
  DeviceInfo unplugged = display;
  unplugged.id = 2, unplugged.monitor = "HDMI-9";
  DeviceInfo desk{3, "Deco", 0x28bd, 0x0905, 254.0, 158.75, 8191, 0, 0, "xppen", false};
  for (const auto& d : {display, unplugged, desk}) in.apply(Event{d}, doc);
  auto draw = [&](int device) {
    Document page;
    in.apply(Event{StrokeBegin{device, 1, 0}}, page);
    Sample s;
    s.device = device, s.stroke = 1, s.x = 0.5, s.y = 0.25, s.pressure = 0.5;
    in.apply(Event{s}, page);
    in.apply(Event{StrokeEnd{device, 1, 0, StrokeEndReason::tip_up}}, page);
    return page;
  };
  const CanvasSize c = doc.canvas();
  const Document a = draw(1);
  ASSERT_EQ(a.strokes().size(), 1u);
  EXPECT_NEAR(a.strokes()[0].samples[0].x * c.width, 200, 1e-9);
  EXPECT_NEAR(a.strokes()[0].samples[0].y * c.height, 75, 1e-9);
  const Vec2 fit = canvas_mapping(&unplugged, c)(0.5, 0.25);
  const Document b = draw(2);
  EXPECT_NEAR(b.strokes()[0].samples[0].x * c.width, fit.x, 1e-9);
  EXPECT_NEAR(b.strokes()[0].samples[0].y * c.height, fit.y, 1e-9);
  draw(3);
  EXPECT_EQ(asked, (std::vector<std::string>{"DP-1", "HDMI-9"}));  // the desk tablet is not a pen display
}

// A tablet maps onto the document's canvas as it is when the pen draws, not as it was when
// the tablet was announced: the kiosk's paper takes the screen's size after sketchd has
// said which tablets there are. A 254 × 158.75 mm tablet on a 726 × 1026 paper fills its
// width: 2.858 px a mm, 453.8 px high, centred (286.1 px above and below).
TEST(PenInput, MapsOntoTheCanvasAsItIsNow) {
  PenInput in;
  Document announced;  // 1024 × 768
  in.apply(Event{DeviceInfo{3, "Deco", 0x28bd, 0x0905, 254.0, 158.75, 8191, 0, 0, "xppen", false}}, announced);
  Document paper(CanvasSize{726, 1026});
  in.apply(Event{StrokeBegin{3, 1, 0}}, paper);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, std::pair{1.0, 1.0}}) {
    Sample s;
    s.device = 3, s.stroke = 1, s.x = x, s.y = y, s.pressure = 0.5;
    in.apply(Event{s}, paper);
  }
  ASSERT_EQ(paper.current()->samples.size(), 2u);
  const double k = std::min(726 / 254.0, 1026 / 158.75), high = 158.75 * k, top = 0.5 * (1026 - high);
  const Vec2 a = paper.canvas_point(paper.current()->samples[0]), b = paper.canvas_point(paper.current()->samples[1]);
  EXPECT_NEAR(a.x, 0, 1e-9);
  EXPECT_NEAR(a.y, top, 1e-9);
  EXPECT_NEAR(b.x, 726, 1e-9);
  EXPECT_NEAR(b.y, top + high, 1e-9);
}

// Hover distance and the pen's identity reach the tablet panel's state.
TEST(PenInput, DistanceAndToolIdentity) {
  Document doc;
  PenInput in;
  in.apply(Event{DeviceInfo{1, "Intuos", 0x056a, 0x0357, 224.0, 148.0, 8191, 44800, 29600, "generic", false}}, doc);
  Sample s;
  s.device = 1, s.x = 0.5, s.y = 0.5, s.flags = kProximityIn | kDistance | kToolId;
  s.distance = 0.25, s.tool_serial = 0xabc, s.tool_type = 0x802;
  in.apply(Event{s}, doc);
  EXPECT_DOUBLE_EQ(in.pen().distance, 0.25);
  EXPECT_EQ(in.pen().tool_serial, 0xabcu);
  EXPECT_EQ(in.pen().tool_type, 0x802u);
  s.flags = 0;
  in.apply(Event{s}, doc);
  EXPECT_LT(in.pen().distance, 0);        // not reported by this sample
  EXPECT_EQ(in.pen().tool_type, 0x802u);  // the pen stays known
}
