// Headless work: one frame of a session (--render), and the soak (--soak).
#include <dirent.h>
#include <epoxy/gl.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fstream>

#include "core/document.hpp"
#include "render/renderer.hpp"
#include "sketch/model.hpp"
#include "window.hpp"

namespace sketch::viewer {

namespace {

long rss_kb() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

int open_fds() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (readdir(d)) ++n;
    closedir(d);
  }
  return n;
}

}  // namespace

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
      for (const auto& outline : silhouette_outlines(session, c, 3 * params.irc_px)) {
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

// Thousands of drawings through the document, the model and the GPU: memory and handles
// must not grow (a kiosk runs for weeks).
int soak(const Options& o) {
  const auto [w, h] = parse_size(o.size);
  Session session = read_session_file(o.attract.empty() ? o.open : o.attract);
  GLFWwindow* win = make_window(w, h, false, false, "sketch-viewer (soak)");
  long rss0 = 0;
  int fds0 = 0;
  {
    Renderer r;
    Offscreen target(w, h);
    Document doc;
    Camera cam;
    const ModelParams params = preview_params(o);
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
      if (i + 1 == warmup) rss0 = rss_kb(), fds0 = open_fds();
    }
  }
  glfwDestroyWindow(win);
  const long rss1 = rss_kb();
  const int fds1 = open_fds();
  fmt::print("soak: {} drawings; resident {} kB after warm-up, {} kB at the end ({:+} kB); open fds {} -> {}\n", o.soak,
             rss0, rss1, rss1 - rss0, fds0, fds1);
  return (rss1 - rss0 > 16 * 1024 || fds1 > fds0) ? 1 : 0;
}

}  // namespace sketch::viewer
