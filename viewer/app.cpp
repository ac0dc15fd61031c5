// The interactive window: the sketch pad and the 3D view side by side, the pen through
// sketchd or the mouse, replay and the kiosk's idle reset and attract loop.
#include <epoxy/gl.h>

#include <chrono>
#include <fmt/format.h>
#include <future>
#include <memory>
#include <optional>

#include "core/camera.hpp"
#include "core/document.hpp"
#include "core/pen_input.hpp"
#include "core/replay.hpp"
#include "core/ui.hpp"
#include "render/renderer.hpp"
#include "sketch/client.hpp"
#include "sketch/model.hpp"
#include "sketch/export.hpp"
#include "sketch/trimesh.hpp"
#include "window.hpp"

namespace sketch::viewer {

namespace {

using Clock = std::chrono::steady_clock;

class App {
 public:
  explicit App(const Options& o) : o_(o) {
    const auto [w, h] = parse_size(o.size);
    win_ = make_window(w, h, true, o.kiosk, "Sketchform");
    flat_ = o.flat;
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
    pen_.reset();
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
        doc_.begin_stroke(Tool::pen, doc_.pad_sample(to_canvas(x, y), 1.0, now_us()));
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
      doc_.extend_stroke(doc_.pad_sample(to_canvas(x, y), 1.0, now_us()));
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
        const std::string path = fmt::format("{}/sketch-{}.glb", o_.save_dir, std::time(nullptr));
        export_mesh(model_.mesh, path);
        status_ = "exported " + path;
        break;
      }
    }
  }

  // The pen through sketchd (core/pen_input.hpp applies its events to the drawing).
  void connect_pen() {
    int err = 0;
    pen_ = Client::connect(o_.socket, &err);
    status_ = pen_ ? "pen: connected to sketchd" : "no sketchd: drawing with the mouse";
  }

  void poll_pen() {
    if (!pen_) return;
    Event ev;
    int r;
    while ((r = pen_->next(ev, 0)) == 1)
      if (pen_input_.apply(ev, doc_) && std::holds_alternative<Sample>(ev)) touched();
    if (r < 0) {
      pen_.reset();
      status_ = "sketchd went away: drawing with the mouse";
    }
  }

  // Replay and kiosk ---------------------------------------------------------------------
  void start_replay(const std::string& path) {
    doc_.clear();
    player_ = std::make_unique<SessionPlayer>(read_session_file(path), o_.speed);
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
      attract_player_ = std::make_unique<SessionPlayer>(*attract_, 1.0);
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

  std::vector<float> strip(const Stroke& s) const {
    std::vector<float> v;
    for (const Sample& smp : s.samples) {
      const Vec2 p = doc_.canvas_point(smp);
      v.push_back(float(p.x)), v.push_back(float(p.y));
    }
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
  std::unique_ptr<Client> pen_;
  PenInput pen_input_;
  std::unique_ptr<SessionPlayer> player_, attract_player_;
  std::optional<Session> attract_;
  Clock::time_point replay_start_, attract_start_, last_input_, last_preview_;
};

}  // namespace

int run_app(const Options& o) {
  App a(o);
  a.run();
  return 0;
}

}  // namespace sketch::viewer
