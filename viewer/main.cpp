// sketch-viewer: the sketch pad and the 3D view (GLFW, OpenGL 3.3 core).
#include <dirent.h>
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <future>
#include <memory>

#include "core/camera.hpp"
#include "core/document.hpp"
#include "core/replay.hpp"
#include "core/ui.hpp"
#include "render/renderer.hpp"
#include "sketch/client.h"
#include "sketch/model.hpp"
#include "sketch/trimesh.hpp"

using namespace sketch;
using namespace sketch::viewer;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  std::string open, replay, attract, socket, render, screenshot, size = "1280x720", view = "iso", material = "clay";
  std::string save_dir = ".", layout = "model";
  double thickness = 2;
  double speed = 1, idle_reset = 90, ic = 0.6, depth = 6;
  int sls = 1, tec = 1, soak = 0;
  bool kiosk = false, wireframe = false, flat = false, no_pen = false;
};

ModelParams full_params(const Options& o) {
  ModelParams p;
  p.inflate.ic = o.ic;
  p.inflate.sls_px = o.sls;
  p.inflate.tec_px = o.tec;
  p.shading.apply.depth_px = o.depth;
  p.inflate.thickness_px = o.thickness;
  return p;
}

// Live preview while the pen moves: the thesis's coarser SLS/TEC (§4.2.2).
ModelParams preview_params(const Options& o) {
  ModelParams p = full_params(o);
  p.inflate.sls_px = p.inflate.tec_px = 4;
  return p;
}

View parse_view(const std::string& v) {
  if (v == "front") return View::front;
  if (v == "side") return View::side;
  if (v == "iso") return View::iso;
  throw std::invalid_argument("--view must be front, side or iso");
}

std::pair<int, int> parse_size(const std::string& s) {
  CanvasSize c = parse_canvas_size(s);
  return {c.width, c.height};
}

// Front and side views frame the canvas (1 canvas px → the same image px in both), so
// renders measure the model; iso frames the model itself.
void frame_camera(Camera& cam, View view, const IndexedMesh& mesh, CanvasSize canvas) {
  Bounds b;
  if (view == View::iso && !mesh.vertices.empty()) {
    b.lo = b.hi = mesh.vertices[0];
    for (const Vec3& p : mesh.vertices)
      for (int k = 0; k < 3; ++k) b.lo[k] = std::min(b.lo[k], p[k]), b.hi[k] = std::max(b.hi[k], p[k]);
    cam.frame(b, view, 1.15);
    return;
  }
  double zr = 1;
  for (const Vec3& p : mesh.vertices) zr = std::max(zr, std::abs(p[2]));
  b.lo = Vec3(0, 0, -zr);
  b.hi = Vec3(canvas.width, canvas.height, zr);
  cam.frame(b, view, 1.0);
}

GLFWwindow* make_window(int w, int h, bool visible, bool fullscreen, const char* title) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, visible ? 4 : 0);
  GLFWmonitor* mon = fullscreen ? glfwGetPrimaryMonitor() : nullptr;
  if (mon) {
    const GLFWvidmode* m = glfwGetVideoMode(mon);
    w = m->width, h = m->height;
  }
  GLFWwindow* win = glfwCreateWindow(w, h, title, mon, nullptr);
  if (!win) throw std::runtime_error("cannot open an OpenGL 3.3 core window (is DISPLAY set? under Xvfb: xvfb-run)");
  glfwMakeContextCurrent(win);
  return win;
}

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

// --- headless: one frame of a session, and the soak run ------------------------------

int render_headless(const Options& o) {
  const auto [w, h] = parse_size(o.size);
  const View view = parse_view(o.view);
  Session session = read_session_file(o.render);
  ModelParams params = full_params(o);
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

// --- the interactive application -----------------------------------------------------

class App {
 public:
  explicit App(const Options& o) : o_(o) {
    const auto [w, h] = parse_size(o.size);
    win_ = make_window(w, h, true, o.kiosk, "Sketchform");
    glfwSetWindowUserPointer(win_, this);
    glfwSwapInterval(1);
    renderer_ = std::make_unique<Renderer>();
    renderer_->set_canvas(Image(doc_.canvas().width, doc_.canvas().height, 1.0f));
    material_ = parse_material(o.material);
    wireframe_ = o.wireframe;
    if (!o.open.empty()) doc_.load(read_session_file(o.open));
    if (!o.replay.empty()) start_replay(o.replay);
    if (!o.attract.empty()) attract_ = read_session_file(o.attract);
    if (!o.no_pen) connect_pen();
    install_callbacks();
    last_input_ = Clock::now();
  }
  ~App() {
    if (pen_) sketch_client_close(pen_);
    renderer_.reset();
    glfwDestroyWindow(win_);
  }

  void run() {
    while (!glfwWindowShouldClose(win_)) {
      glfwPollEvents();
      poll_pen();
      tick_replay();
      tick_kiosk();
      update_model();
      draw();
      glfwSwapBuffers(win_);
    }
  }

 private:
  // Input ------------------------------------------------------------------------------
  static App& self(GLFWwindow* w) { return *static_cast<App*>(glfwGetWindowUserPointer(w)); }

  void install_callbacks() {
    glfwSetMouseButtonCallback(win_, [](GLFWwindow* w, int b, int action, int mods) { self(w).on_button(b, action, mods); });
    glfwSetCursorPosCallback(win_, [](GLFWwindow* w, double x, double y) { self(w).on_move(x, y); });
    glfwSetScrollCallback(win_, [](GLFWwindow* w, double, double dy) { self(w).on_scroll(dy); });
    glfwSetKeyCallback(win_, [](GLFWwindow* w, int key, int, int action, int mods) { self(w).on_key(key, action, mods); });
  }

  void touched() {
    last_input_ = Clock::now();
    if (attract_player_) {  // a visitor: the attract loop gives way
      attract_player_.reset();
      doc_.clear();
    }
  }

  Vec2 to_canvas(double x, double y) const {
    const Rect& a = areas().pad;
    const CanvasSize c = doc_.canvas();
    const double s = std::min(double(a.w) / c.width, double(a.h) / c.height);
    const double ox = a.x + 0.5 * (a.w - c.width * s), oy = a.y + 0.5 * (a.h - c.height * s);
    return {(x - ox) / s, (y - oy) / s};
  }

  void on_button(int button, int action, int) {
    touched();
    double x, y;
    glfwGetCursorPos(win_, &x, &y);
    if (action == GLFW_PRESS) {
      if (const Button* b = hit(buttons(), x, y)) return do_action(b->action);
      if (areas().pad.contains(x, y) && button == GLFW_MOUSE_BUTTON_LEFT) {
        doc_.begin_stroke(Tool::pen, {to_canvas(x, y), 1.0, now_us()});
        mouse_drawing_ = true;
      } else if (areas().model.contains(x, y)) {
        dragging_ = button == GLFW_MOUSE_BUTTON_LEFT ? 1 : 2;
        drag_x_ = x, drag_y_ = y;
      }
    } else if (action == GLFW_RELEASE) {
      if (mouse_drawing_) {
        doc_.end_stroke();
        mouse_drawing_ = false;
      }
      dragging_ = 0;
    }
  }

  void on_move(double x, double y) {
    if (mouse_drawing_) {
      touched();
      doc_.extend_stroke({to_canvas(x, y), 1.0, now_us()});
    } else if (dragging_) {
      touched();
      if (dragging_ == 1) camera_.orbit(-(x - drag_x_) * 0.01, (y - drag_y_) * 0.01);
      else camera_.pan(x - drag_x_, y - drag_y_, areas().model.h);
      drag_x_ = x, drag_y_ = y;
    }
  }

  void on_scroll(double dy) {
    touched();
    camera_.zoom(dy > 0 ? 1.15 : 1 / 1.15);
  }

  void on_key(int key, int action, int mods) {
    if (action != GLFW_PRESS) return;
    touched();
    const bool ctrl = mods & GLFW_MOD_CONTROL;
    switch (key) {
      case GLFW_KEY_TAB: case GLFW_KEY_P: do_action(Action::phase); break;
      case GLFW_KEY_1: brush_ = kBrushSmall; break;
      case GLFW_KEY_2: brush_ = kBrushMedium; break;
      case GLFW_KEY_3: brush_ = kBrushLarge; break;
      case GLFW_KEY_Z: do_action(ctrl && (mods & GLFW_MOD_SHIFT) ? Action::redo : Action::undo); break;
      case GLFW_KEY_Y: do_action(Action::redo); break;
      case GLFW_KEY_DELETE: case GLFW_KEY_C: do_action(Action::clear); break;
      case GLFW_KEY_S: if (!o_.kiosk) do_action(Action::save); break;
      case GLFW_KEY_E: if (!o_.kiosk) do_action(Action::export_model); break;
      case GLFW_KEY_W: do_action(Action::wireframe); break;
      case GLFW_KEY_F: flat_ = !flat_; mesh_dirty_ = true; break;
      case GLFW_KEY_M: do_action(Action::material); break;
      case GLFW_KEY_V: do_action(Action::layout); break;
      case GLFW_KEY_R: do_action(Action::reset_view); break;
      case GLFW_KEY_ESCAPE: if (!o_.kiosk) glfwSetWindowShouldClose(win_, GLFW_TRUE); break;
      default: break;
    }
  }

  void do_action(Action a) {
    switch (a) {
      case Action::phase: doc_.toggle_phase(); break;
      case Action::brush: brush_ = next_brush(brush_); break;
      case Action::undo: doc_.undo(); break;
      case Action::redo: doc_.redo(); break;
      case Action::clear: doc_.clear(); break;
      case Action::layout:
        layout_ = layout_ == Layout::side_by_side ? Layout::model_only
                  : layout_ == Layout::model_only ? Layout::sketch_only : Layout::side_by_side;
        break;
      case Action::wireframe: wireframe_ = !wireframe_; break;
      case Action::material: material_ = static_cast<Material>((static_cast<int>(material_) + 1) % 4); break;
      case Action::reset_view: camera_framed_ = false; break;
      case Action::save: {
        const std::string path = fmt::format("{}/sketch-{}.jsonl", o_.save_dir, std::time(nullptr));
        doc_.save(path);
        status_ = "saved " + path;
        break;
      }
      case Action::export_model: {
        if (model_.mesh.triangles.empty()) break;
        const std::string path = fmt::format("{}/sketch-{}.obj", o_.save_dir, std::time(nullptr));
        write_mesh(to_trimesh(model_.mesh), path);
        status_ = "exported " + path;
        break;
      }
    }
  }

  // The pen through sketchd: pressure, tilt and the eraser end; the barrel button changes
  // phase (the one-action phase change a kiosk needs).
  void connect_pen() {
    int err = 0;
    pen_ = sketch_client_connect(o_.socket.empty() ? nullptr : o_.socket.c_str(), &err);
    status_ = pen_ ? "pen: connected to sketchd" : "no sketchd: drawing with the mouse";
  }

  void poll_pen() {
    if (!pen_) return;
    sketch_event ev;
    int r;
    while ((r = sketch_client_next(pen_, &ev, 0)) == 1) {
      switch (ev.type) {
        case SKETCH_EVENT_DEVICE: {
          DeviceInfo d;
          d.id = int(ev.u.device.id);
          if (ev.u.device.width_mm > 0) d.width_mm = ev.u.device.width_mm, d.height_mm = ev.u.device.height_mm;
          pen_maps_[d.id] = canvas_mapping(&d, doc_.canvas());
          break;
        }
        case SKETCH_EVENT_STROKE_BEGIN: pen_down_ = true; pen_new_stroke_ = true; break;
        case SKETCH_EVENT_STROKE_END: doc_.end_stroke(); pen_down_ = false; break;
        case SKETCH_EVENT_SAMPLE: {
          touched();
          const auto& s = ev.u.sample;
          const CanvasMapping map = pen_maps_.count(int(s.device)) ? pen_maps_[int(s.device)] : canvas_mapping(nullptr, doc_.canvas());
          const PadPoint p{map(s.x, s.y), s.pressure, s.t_us};
          const bool barrel = s.buttons & 1;
          if (barrel && !pen_barrel_ && !s.stroke) doc_.toggle_phase();
          pen_barrel_ = barrel;
          if (s.stroke && pen_new_stroke_) {
            doc_.begin_stroke(s.tool == SKETCH_TOOL_ERASER ? Tool::eraser : Tool::pen, p);
            pen_new_stroke_ = false;
          } else if (s.stroke) {
            doc_.extend_stroke(p);
          }
          break;
        }
        default: break;
      }
    }
    if (r < 0) {
      sketch_client_close(pen_);
      pen_ = nullptr;
      status_ = "sketchd went away: drawing with the mouse";
    }
  }

  // Replay and kiosk ---------------------------------------------------------------------
  void start_replay(const std::string& path) {
    doc_.clear();
    player_ = std::make_unique<SessionPlayer>(read_session_file(path), doc_.canvas(), o_.speed);
    replay_start_ = Clock::now();
  }

  void tick_replay() {
    auto advance = [&](std::unique_ptr<SessionPlayer>& p, Clock::time_point start) {
      if (!p) return;
      const auto us = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start).count();
      if (!p->advance(doc_, us)) p.reset();
    };
    advance(player_, replay_start_);
    advance(attract_player_, attract_start_);
  }

  void tick_kiosk() {
    if (!o_.kiosk) return;
    const double idle = std::chrono::duration<double>(Clock::now() - last_input_).count();
    if (idle < o_.idle_reset || attract_player_) return;
    // Nobody drew for a while: start over, and show the attract session if there is one.
    doc_.clear();
    camera_framed_ = false;
    if (attract_) {
      attract_player_ = std::make_unique<SessionPlayer>(*attract_, doc_.canvas(), 1.0);
      attract_start_ = Clock::now();
    }
    last_input_ = Clock::now();
  }

  // The model follows the drawing: a coarse preview while the pen moves, the full model
  // when it lifts, built off the UI thread.
  void update_model() {
    const bool moving = doc_.drawing();
    const std::uint64_t rev = doc_.revision();
    const auto now = Clock::now();
    if (!pending_.valid()) {
      if (rev != built_rev_ && !moving) {
        launch(doc_.to_session(), full_params(o_), rev);
      } else if (moving && now - last_preview_ > std::chrono::milliseconds(120) && doc_.silhouette_strokes() > 0) {
        launch(doc_.to_session(true), preview_params(o_), rev - 1);  // the full build follows at pen lift
        last_preview_ = now;
      }
    } else if (pending_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      auto [model, rev_built, error] = pending_.get();
      if (error.empty()) {
        model_ = std::move(model);
        mesh_dirty_ = true;
        status_.clear();
      } else {
        model_ = Model{};
        mesh_dirty_ = true;
        status_ = error;
      }
      built_rev_ = rev_built;
    }
    if (mesh_dirty_) {
      renderer_->set_mesh(model_.mesh, !flat_);
      const CanvasSize c = doc_.canvas();
      Image canvas = shading_canvas(shading_strokes(doc_.to_session(), c), c, Brush{brush_});
      renderer_->set_canvas(canvas);
      if (!camera_framed_ && !model_.mesh.vertices.empty()) {
        frame_camera(camera_, View::iso, model_.mesh, c);
        camera_framed_ = true;
      }
      mesh_dirty_ = false;
    }
  }

  struct Built {
    Model model;
    std::uint64_t rev;
    std::string error;
  };
  void launch(Session s, ModelParams p, std::uint64_t rev) {
    p.shading.brush = Brush{brush_};
    pending_ = std::async(std::launch::async, [s = std::move(s), p, rev]() -> Built {
      try {
        return {build_model(s, p), rev, {}};
      } catch (const std::exception& e) {
        return {Model{}, rev, e.what()};
      }
    });
  }

  // Drawing ----------------------------------------------------------------------------
  Areas areas() const {
    int w, h;
    glfwGetFramebufferSize(win_, &w, &h);
    return layout_areas(w, h, layout_);
  }
  std::vector<Button> buttons() const { return toolbar_buttons(areas().toolbar, o_.kiosk); }

  void draw() {
    int w, h;
    glfwGetFramebufferSize(win_, &w, &h);
    const Areas a = areas();
    renderer_->begin_frame(w, h, {0.93f, 0.93f, 0.95f, 1});
    if (a.pad.w > 0) {
      const CanvasSize c = doc_.canvas();
      renderer_->draw_canvas(a.pad, c.width, c.height);
      std::vector<std::vector<float>> outlines, current;
      for (const auto& st : doc_.strokes())
        if (st.phase == Phase::silhouette) outlines.push_back(strip(st));
      renderer_->draw_lines(a.pad, c.width, c.height, outlines, 2.5f, {0.05f, 0.05f, 0.1f, 1});
      if (doc_.current()) {
        current.push_back(strip(*doc_.current()));
        const bool sil = doc_.current()->phase == Phase::silhouette;
        renderer_->draw_lines(a.pad, c.width, c.height, current, sil ? 2.5f : float(2 * brush_),
                              sil ? Color{0.05f, 0.05f, 0.1f, 1} : Color{0.2f, 0.2f, 0.3f, 0.6f});
      }
    }
    if (a.model.w > 0) {
      renderer_->fill_rect(a.model, {0.98f, 0.98f, 1.0f, 1});
      renderer_->draw_mesh(a.model, camera_, material_, wireframe_);
    }
    renderer_->fill_rect(a.toolbar, {0.2f, 0.22f, 0.3f, 1});
    for (const Button& b : buttons()) {
      const bool on = (b.action == Action::wireframe && wireframe_);
      renderer_->fill_rect(b.rect, on ? Color{0.45f, 0.55f, 0.8f, 1} : Color{0.32f, 0.35f, 0.45f, 1});
      std::string label = b.label;
      if (b.action == Action::phase) label = doc_.phase() == Phase::silhouette ? "DRAW OUTLINE" : "SHADE";
      if (b.action == Action::brush) label = brush_ <= kBrushSmall ? "BRUSH S" : brush_ <= kBrushMedium ? "BRUSH M" : "BRUSH L";
      renderer_->text(b.rect.x + 8, b.rect.y + b.rect.h / 2 - 7, label, {1, 1, 1, 1}, 2.0f);
    }
    if (!status_.empty()) renderer_->text(10, h - 24, status_, {0.1f, 0.1f, 0.2f, 1}, 2.0f);
  }

  static std::vector<float> strip(const PadStroke& s) {
    std::vector<float> v;
    for (const auto& p : s.points) v.push_back(float(p.canvas.x)), v.push_back(float(p.canvas.y));
    return v;
  }

  static std::int64_t now_us() {
    return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch()).count();
  }

  const Options& o_;
  GLFWwindow* win_ = nullptr;
  std::unique_ptr<Renderer> renderer_;
  Document doc_;
  Camera camera_;
  Model model_;
  std::future<Built> pending_;
  std::uint64_t built_rev_ = 0;
  bool mesh_dirty_ = false, camera_framed_ = false, wireframe_ = false, flat_ = false, mouse_drawing_ = false;
  int dragging_ = 0;
  double drag_x_ = 0, drag_y_ = 0, brush_ = kBrushMedium;
  Material material_ = Material::clay;
  Layout layout_ = Layout::side_by_side;
  std::string status_;
  sketch_client* pen_ = nullptr;
  std::map<int, CanvasMapping> pen_maps_;
  bool pen_down_ = false, pen_new_stroke_ = false, pen_barrel_ = false;
  std::unique_ptr<SessionPlayer> player_, attract_player_;
  std::optional<Session> attract_;
  Clock::time_point replay_start_, attract_start_, last_input_, last_preview_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sketch-viewer: draw a silhouette, shade it, see the model (Sketchform)"};
  Options o;
  app.add_option("session", o.open, "Open a session file");
  app.add_option("--replay", o.replay, "Play a session back with its original timing");
  app.add_option("--speed", o.speed, "Replay speed factor")->capture_default_str();
  app.add_option("--socket", o.socket, "sketchd's socket (default: $XDG_RUNTIME_DIR/sketchd/samples.sock)");
  app.add_flag("--no-pen", o.no_pen, "Do not connect to sketchd (mouse only)");
  app.add_flag("--kiosk", o.kiosk, "Fullscreen, on-screen buttons only, idle reset");
  app.add_option("--idle-reset", o.idle_reset, "Kiosk: start over after this many idle seconds")->capture_default_str();
  app.add_option("--attract", o.attract, "Kiosk: replay this session while nobody draws");
  app.add_option("--render", o.render, "Render this session headless and exit (with --screenshot)");
  app.add_option("--screenshot", o.screenshot, "PNG to write (--render)");
  app.add_option("--size", o.size, "Window or image size WxH")->capture_default_str();
  app.add_option("--view", o.view, "Render view: front, side or iso")->capture_default_str();
  app.add_flag("--wireframe", o.wireframe, "Wireframe overlay");
  app.add_flag("--flat", o.flat, "Flat normals");
  app.add_option("--material", o.material, "clay (matcap), gray, wood (procedural texture) or normals")->capture_default_str();
  app.add_option("--layout", o.layout, "Render: model, or both (sketch beside the model)")->capture_default_str();
  app.add_option("--thickness", o.thickness, "Slab thickness when IC = 0, px")->capture_default_str();
  app.add_option("--ic", o.ic, "Inflation Constant")->capture_default_str();
  app.add_option("--sls", o.sls, "Sweep Line Spacing, px")->capture_default_str();
  app.add_option("--tec", o.tec, "Triangulation Edge Constant, px")->capture_default_str();
  app.add_option("--depth", o.depth, "Shading depth, px")->capture_default_str();
  app.add_option("--save-dir", o.save_dir, "Where SAVE and EXPORT write")->capture_default_str();
  app.add_option("--soak", o.soak, "Test: run this many drawings headless and check memory and handles");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!glfwInit()) {
    fmt::print(stderr, "sketch-viewer: cannot initialize GLFW (no display? run under xvfb-run)\n");
    return 1;
  }
  int rc = 0;
  try {
    parse_material(o.material);
    parse_view(o.view);
    if (!o.render.empty()) {
      if (o.screenshot.empty()) throw std::invalid_argument("--render needs --screenshot OUT.png");
      rc = render_headless(o);
    } else if (o.soak > 0) {
      rc = soak(o);
    } else {
      App a(o);
      a.run();
    }
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    fmt::print(stderr, "sketch-viewer: {}\n", msg);
    rc = 1;
  }
  glfwTerminate();
  return rc;
}
