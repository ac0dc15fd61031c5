// Headless work: one frame of a session (--render), and the soak (--soak).
#include <epoxy/gl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <fstream>

#include "core/document.hpp"
#include "render/renderer.hpp"
#include "sketch/live.hpp"
#include "sketch/model.hpp"
#include "sketch/shading/canvas.hpp"
#include "sketch/quickdraw.hpp"
#include "proto/elapsed.hpp"
#include "window.hpp"

namespace sketch::viewer {


int render_headless(const Options& o) {
  const auto [w, h] = parse_size(o.size);
  const View view = parse_view(o.view);
  Session session = read_session_file(o.render);
  const ModelParams params = full_params(o);
  Model model = build_model(session, params);
  GLFWwindow* win = make_window(w, h, false, false, "sketch-viewer (headless)");
  {
    Renderer r;
    Offscreen target(w, h);
    r.set_mesh(model.mesh, !o.flat);
    Camera cam;
    frame_camera(cam, view, model.mesh, params.canvas);
    r.begin_frame(w, h, {1, 1, 1, 1});
    Rect model_area{0, 0, w, h};
    if (o.layout == "both") {
      // The sketch beside the model: the pad as the artist saw it, then the result.
      const Rect pad{0, 0, w / 2, h};
      model_area = {w / 2, 0, w - w / 2, h};
      const CanvasSize c = params.canvas;
      r.set_canvas(model.canvas.pixels.empty() ? Image(c.width, c.height, 1.0f) : model.canvas);
      r.draw_canvas(pad, c.width, c.height);
      std::vector<std::vector<float>> outlines;
      for (const auto& outline : silhouette_outlines(session, c, 3 * params.silhouette.irc_px)) {
        std::vector<float> v;
        for (const Vec2& p : outline) v.push_back(float(p.x)), v.push_back(float(p.y));
        outlines.push_back(std::move(v));
      }
      r.draw_lines(pad, c.width, c.height, outlines, 3.0f, {0.05f, 0.05f, 0.1f, 1});
      r.fill_rect({w / 2 - 1, 0, 2, h}, {0.7f, 0.7f, 0.75f, 1});
    } else if (o.layout != "model") {
      throw std::invalid_argument("--layout must be model or both");
    }
    r.draw_mesh(model_area, cam, parse_material(o.material), o.wireframe);
    viewer::write_png(o.screenshot, w, h, r.read_pixels(w, h));
  }
  glfwDestroyWindow(win);
  fmt::print("{}: {}x{} {} view of {} ({} triangles)\n", o.screenshot, w, h, o.view, o.render, model.mesh.triangles.size());
  return 0;
}

namespace {

// The colour each stroke is drawn in on a contact sheet, by what it became.
Color role_colour(StrokeRole r) {
  switch (r) {
    case StrokeRole::outline:
    case StrokeRole::joined: return {0.08f, 0.08f, 0.15f, 1};
    case StrokeRole::attached: return {0.1f, 0.55f, 0.2f, 1};
    case StrokeRole::tube: return {0.9f, 0.5f, 0.05f, 1};
    case StrokeRole::raised: return {0.55f, 0.2f, 0.75f, 1};
    case StrokeRole::hole: return {0.85f, 0.1f, 0.1f, 1};
    case StrokeRole::groove: return {0.1f, 0.6f, 0.8f, 1};
    case StrokeRole::dot: return {0.6f, 0.6f, 0.6f, 1};
  }
  return {0, 0, 0, 1};
}

struct SheetItem {
  std::string label;
  Session session;
};

}  // namespace

// A contact sheet: every session of the files given (session files, or Quick, Draw!
// .ndjson with many drawings each) as a tile — the strokes coloured by what they became,
// and the model — in one PNG. For looking at hundreds of drawings at once.
int bench_upload(const Options& o) {
  using Clock = StageClock;
  auto ms = [](Clock::time_point a) { return ms_since(a); };
  const Session s = read_session_file(o.bench_upload);
  const ModelParams params = full_params(o);
  Session outline = s;
  std::erase_if(outline.strokes, [](const Stroke& st) { return st.phase != Phase::silhouette; });
  LiveModel live(params);
  live.set_session(outline);
  GLFWwindow* win = make_window(64, 64, false, false, "sketch-viewer (benchmark)");
  {
    Renderer r;
    const std::string renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    std::vector<double> full, shade;
    for (int k = 0; k < 10; ++k) {  // the pen lift's upload: every vertex and triangle
      const auto t = Clock::now();
      r.set_mesh(live.model().mesh, live.normals(), true);
      glFinish();
      full.push_back(ms(t));
    }
    live.take_changes();
    std::size_t uploaded = 0;
    for (const InkStroke& ink : shading_strokes(s, params.canvas)) {  // each sample's vertices
      for (std::size_t i = 0; i < ink.points.size(); ++i) {
        if (i == 0) live.begin_ink(ink.eraser, ink.points[0], ink.pressure[0]);
        else live.extend_ink(ink.points[i], ink.pressure[i]);
        const LiveModel::Changes c = live.take_changes();
        const auto t = Clock::now();
        if (c.all) r.set_mesh(live.model().mesh, live.normals(), true);
        else uploaded += r.update_vertices(live.model().mesh, live.normals(), c.vertices);
        glFinish();
        shade.push_back(ms(t));
      }
      live.end_ink();
    }
    auto pct = [](std::vector<double> v, double p) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size() - 1) + 0.5))];
    };
    fmt::print("renderer: {}\n", renderer);
    fmt::print("full model upload: {} vertices, {} triangles: p50 {:.2f} ms, max {:.2f} ms (10 uploads)\n",
               live.model().mesh.vertices.size(), live.model().mesh.triangles.size(), pct(full, 0.5), pct(full, 1));
    fmt::print("shading sample upload: {} samples, {} vertices in all: p50 {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms\n",
               shade.size(), uploaded, pct(shade, 0.5), pct(shade, 0.99), pct(shade, 1));
  }
  glfwDestroyWindow(win);
  return 0;
}

int render_sheet(const Options& o, const std::vector<std::string>& files) {
  std::vector<SheetItem> items;
  for (const auto& f : files) {
    if (f.size() > 7 && f.compare(f.size() - 7, 7, ".ndjson") == 0) {
      std::size_t k = 0;
      for (auto& d : read_quickdraw_file(f)) items.push_back({fmt::format("{} {}", d.word, k++), std::move(d.session)});
    } else {
      items.push_back({f.substr(f.find_last_of('/') + 1), read_session_file(f)});
    }
  }
  if (items.empty()) throw std::invalid_argument("--sheet needs session or .ndjson files");
  const auto [tw, th] = parse_size(o.size);
  const int cols = std::max(1, o.sheet_columns), rows = static_cast<int>((items.size() + cols - 1) / cols);
  const int W = cols * tw, H = rows * th;
  if (W > 16384 || H > 16384) throw std::invalid_argument("--sheet: the sheet would be larger than 16384 px: fewer columns or a smaller --size");
  const ModelParams params = full_params(o);
  GLFWwindow* win = make_window(64, 64, false, false, "sketch-viewer (sheet)");
  std::size_t failed = 0;
  {
    Renderer r;
    Offscreen target(W, H);
    r.begin_frame(W, H, {1, 1, 1, 1});
    const CanvasSize c = params.canvas;
    for (std::size_t k = 0; k < items.size(); ++k) {
      const int x = static_cast<int>(k % cols) * tw, y = static_cast<int>(k / cols) * th;
      const Rect pad{x + 2, y + 14, tw / 3, (tw / 3) * c.height / c.width}, model_area{x + tw / 3, y, tw - tw / 3, th};
      r.fill_rect({x, y, tw, 1}, {0.85f, 0.85f, 0.88f, 1});
      r.fill_rect({x, y, 1, th}, {0.85f, 0.85f, 0.88f, 1});
      try {
        Model m = build_model(items[k].session, params);
        Camera cam;
        frame_camera(cam, View::front, m.mesh, c);
        r.set_mesh(m.mesh, true);
        r.draw_mesh(model_area, cam, parse_material(o.material), false);
        // The strokes, each in its role's colour.
        r.fill_rect(pad, {0.97f, 0.97f, 0.97f, 1});
        for (const Stroke& st : items[k].session.strokes) {
          if (st.phase != Phase::silhouette) continue;
          StrokeRole role = StrokeRole::outline;
          for (const auto& sm : m.strokes)
            if (sm.stroke == st.id) role = sm.role;
          const CanvasMapping map = canvas_mapping(items[k].session.device(st.device), c);
          std::vector<float> v;
          for (const Sample& smp : st.samples) {
            const Vec2 q = map(smp.x, smp.y);
            v.push_back(float(q.x)), v.push_back(float(q.y));
          }
          r.draw_lines(pad, c.width, c.height, {v}, 1.5f, role_colour(role));
        }
      } catch (const ModelError& e) {
        ++failed;
        r.text(x + 4, y + th / 2, e.what(), {0.8f, 0.1f, 0.1f, 1}, 1.0f);
      }
      r.text(x + 3, y + 3, items[k].label, {0.3f, 0.3f, 0.35f, 1}, 1.0f);
    }
    viewer::write_png(o.screenshot, W, H, r.read_pixels(W, H));
  }
  glfwDestroyWindow(win);
  fmt::print("{}: {} drawings, {} without a model, {}x{} px\n", o.screenshot, items.size(), failed, W, H);
  return failed ? 1 : 0;
}

// Thousands of drawings through the document, the model and the GPU: memory and handles
// must not grow (a kiosk runs for weeks).
int soak(const Options& o) {
  const auto [w, h] = parse_size(o.size);
  Session session = read_session_file(o.attract.empty() ? o.open : o.attract);
  GLFWwindow* win = make_window(w, h, false, false, "sketch-viewer (soak)");
  long rss0 = 0, rss1 = 0;
  int fds0 = 0, fds1 = 0;
  {
    Renderer r;
    Offscreen target(w, h);
    Document doc;
    Camera cam;
    const ModelParams params = soak_params(o);
    const int warmup = std::max(1, o.soak / 10);
    for (int i = 0; i < o.soak; ++i) {
      doc.load(session);
      Model m = build_model(doc.to_session(), params);
      r.set_mesh(m.mesh, true);
      r.set_canvas(m.canvas.pixels.empty() ? Image(params.canvas.width, params.canvas.height, 1.0f) : m.canvas);
      frame_camera(cam, View::iso, m.mesh, params.canvas);
      r.begin_frame(w, h, {1, 1, 1, 1});
      r.draw_mesh({0, 0, w, h}, cam, Material::clay, i % 2 == 0);
      r.draw_canvas({0, 0, w / 3, h / 3}, params.canvas.width, params.canvas.height);
      glFinish();
      doc.clear();
      if (i + 1 == warmup) rss0 = resident_kb(), fds0 = open_fds();
    }
    // Measured with the renderer, the document and the window alive: what they hold on
    // to is what a kiosk running for weeks would accumulate.
    rss1 = resident_kb(), fds1 = open_fds();
  }
  glfwDestroyWindow(win);
  fmt::print("soak: {} drawings; resident {} kB after warm-up, {} kB at the end ({:+} kB); open fds {} -> {}\n", o.soak,
             rss0, rss1, rss1 - rss0, fds0, fds1);
  return (rss1 - rss0 > 16 * 1024 || fds1 > fds0) ? 1 : 0;
}

}  // namespace sketch::viewer
