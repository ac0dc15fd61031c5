// The interactive window, on Dear ImGui: a menu bar, a side panel with the phase, the
// brush, the model's parameters, the last build's figures and the tablet's state, a status
// line that says what to do next, and the sketch pad beside the 3D view. The model follows
// the pen (sketch/live.hpp): shading updates the mesh in place sample by sample; an
// outline shows a coarse preview while drawn and the full model after, built off the UI
// thread. Kiosk mode: large buttons, no menus or dialogs, an idle reset and attract loop.
#include <epoxy/gl.h>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stop_token>
#include <thread>

#include <unistd.h>

#include "core/camera.hpp"
#include "core/document.hpp"
#include "core/files.hpp"
#include "core/gizmo.hpp"
#include "core/guide.hpp"
#include "core/layout.hpp"
#include "core/pen_input.hpp"
#include "core/replay.hpp"
#include "core/scheduler.hpp"
#include "core/take_home.hpp"
#include "proto/elapsed.hpp"
#include "render/renderer.hpp"
#include "sketch/budget.hpp"
#include "sketch/client.hpp"
#include "sketch/export.hpp"
#include "sketch/live.hpp"
#include "sketch/model.hpp"
#include "sketch/shading/canvas.hpp"
#include "window.hpp"

namespace fs = std::filesystem;

namespace sketch::viewer {

namespace {

using Clock = std::chrono::steady_clock;

// The full model of a drawing, built off the UI thread: a LiveModel of its own, handed
// over when ready.
// The kiosk soak's progress (--kiosk-soak): visitors drawn, and what the process held
// after the warm-up and at the end.
struct KioskSoak {
  int target = 0, done = 0, resets = 0, phase = 0, frames = 0, result = 0;
  long rss0 = 0, rss1 = 0;  // after the warm-up's last visitor's model, and the last one's
  int fds0 = 0, gl0 = 0, fds1 = 0, gl1 = 0;
  Session visitor;
};

class App {
 public:
  explicit App(const Options& o) : o_(o), params_(full_params(o)), model_(params_) {
    doc_ = Document(params_.canvas);
    native_pending_ = o.native_canvas;
    const auto [w, h] = parse_size(o.size);
    win_ = make_window(w, h, true, o.kiosk, "Sketchform");
    flat_ = o.flat;
    glfwSetWindowUserPointer(win_, this);
    glfwSwapInterval(1);
    renderer_ = std::make_unique<Renderer>();
    renderer_->set_canvas(Image(doc_.canvas().width, doc_.canvas().height, 1.0f));
    material_ = parse_material(o.material);
    wireframe_ = o.wireframe;
    brush_ = params_.shading.brush.radius_px;
    finest_sls_ = static_cast<float>(std::max(0.5, std::ceil(finest_sls(doc_.canvas().width, doc_.canvas().height,
                                                                         memory_budget(params_.inflate.memory_budget)) *
                                                              10) / 10));
    folder_ = fs::absolute(o.save_dir).string();
    init_imgui();
    install_callbacks();
    pen_input_.set_screen_mapping([this](const std::string& name, double x, double y) { return on_monitor(name, x, y); });
    pen_input_.set_bindings_lookup([dir = o.settings_dir.empty() ? default_settings_dir() : o.settings_dir](
                                       const DeviceInfo& d) { return load_bindings(dir, d.vendor_id, d.product_id); });
    if (!o.open.empty()) open_file(o.open);
    if (!o.replay.empty()) start_replay(o.replay);
    if (!o.attract.empty()) attract_ = read_session_file(o.attract);
    if (o.kiosk_soak > 0) {
      soak_.emplace();
      soak_->target = o.kiosk_soak;
      soak_->visitor = read_session_file(o.open);
    }
    if (!o.no_pen) connect_pen();
    last_input_ = Clock::now();
  }
  ~App() {
    pen_.reset();
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    renderer_.reset();
    glfwDestroyWindow(win_);
  }

  int run() {
    while (!glfwWindowShouldClose(win_)) {
      glfwPollEvents();
      poll_pen();
      tick_replay();
      run_pad_actions();
      tick_soak();
      tick_kiosk();
      tick_take_home();
      tick_export();
      model_.tick(doc_, screen_);
      draw();
      glfwSwapBuffers(win_);
    }
    return soak_ ? soak_->result : 0;
  }

 private:
  // ImGui ------------------------------------------------------------------------------
  void init_imgui() {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini beside the user's files
    float xs = 1, ys = 1;
    glfwGetWindowContentScale(win_, &xs, &ys);
    scale_ = std::max(1.0f, std::max(xs, ys)) * (o_.kiosk ? 1.8f : 1.0f);
    // DejaVu Sans (Debian's fonts-dejavu-core) with the few symbols the labels use, sharp at
    // any scale; ImGui's built-in bitmap font (ASCII only) where it is missing.
    static const ImWchar ranges[] = {0x0020, 0x00FF, 0x2010, 0x2027, 0x2190, 0x21FF, 0x25B0, 0x25FF, 0};
    const char* ttf = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    if (!fs::exists(ttf) || !io.Fonts->AddFontFromFileTTF(ttf, 15.0f * scale_, nullptr, ranges)) {
      ImFontConfig cfg;
      cfg.SizePixels = 13.0f * scale_;
      io.Fonts->AddFontDefault(&cfg);
    }
    ImGui::StyleColorsLight();
    ImGuiStyle& st = ImGui::GetStyle();
    st.WindowRounding = 0, st.FrameRounding = 3 * scale_, st.GrabRounding = 3 * scale_;
    st.ScaleAllSizes(scale_);
    ImGui_ImplGlfw_InitForOpenGL(win_, false);  // our callbacks forward to it
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }

  // The last widget's rectangle; a slider's is its frame only (without the label beside it).
  void remember(const std::string& name, bool frame_only = false) {
    if (o_.ui_map.empty()) return;
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float w = frame_only ? std::min(b.x - a.x, ImGui::CalcItemWidth()) : b.x - a.x;
    ui_map_[name] = {int(a.x), int(a.y), int(w), int(b.y - a.y)};
  }

  void write_ui_map() {
    if (o_.ui_map.empty()) return;
    ui_map_["pad"] = areas_.pad, ui_map_["model"] = areas_.model;
    {  // where the canvas shows inside the pad (to_canvas's inverse), and its size
      const Rect& a = areas_.pad;
      const CanvasSize c = doc_.canvas();
      const double k = std::min(double(a.w) / c.width, double(a.h) / c.height);
      ui_map_["canvas"] = {int(std::lround(a.x + 0.5 * (a.w - c.width * k))), int(std::lround(a.y + 0.5 * (a.h - c.height * k))),
                           int(std::lround(c.width * k)), int(std::lround(c.height * k))};
      ui_map_["canvas_size"] = {0, 0, c.width, c.height};
    }
    std::string s = "{";
    for (const auto& [k, r] : ui_map_)
      s += fmt::format("{}\"{}\": [{}, {}, {}, {}]", s.size() > 1 ? ", " : "", k, r.x, r.y, r.w, r.h);
    s += fmt::format("{}\"phase\": \"{}\", \"strokes\": {}, \"triangles\": {}, \"ic\": {}, \"building\": {}, "
                     "\"refining\": {}, \"take_home\": \"{}\", \"status\": {}}}\n",
                     s.size() > 1 ? ", " : "", doc_.phase() == Phase::silhouette ? "outline" : "shade",
                     doc_.strokes().size(), model_.model() ? model_.model()->model().mesh.triangles.size() : 0,
                     params_.inflate.ic, model_.due() ? "true" : "false", model_.refine_pending() ? "true" : "false",
                     qr_url_, nlohmann::json(status_).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    if (s == last_ui_map_) return;
    last_ui_map_ = s;
    const std::string tmp = o_.ui_map + ".tmp";
    std::ofstream(tmp) << s;
    fs::rename(tmp, o_.ui_map);
  }

  // Input ------------------------------------------------------------------------------
  static App& self(GLFWwindow* w) { return *static_cast<App*>(glfwGetWindowUserPointer(w)); }

  void install_callbacks() {
    glfwSetMouseButtonCallback(win_, [](GLFWwindow* w, int b, int action, int mods) {
      ImGui_ImplGlfw_MouseButtonCallback(w, b, action, mods);
      self(w).on_button(b, action, mods);
    });
    glfwSetCursorPosCallback(win_, [](GLFWwindow* w, double x, double y) { self(w).on_move(x, y); });
    glfwSetScrollCallback(win_, [](GLFWwindow* w, double dx, double dy) {
      ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
      self(w).on_scroll(dy);
    });
    glfwSetKeyCallback(win_, [](GLFWwindow* w, int key, int sc, int action, int mods) {
      ImGui_ImplGlfw_KeyCallback(w, key, sc, action, mods);
      self(w).on_key(key, action, mods);
    });
    glfwSetCharCallback(win_, [](GLFWwindow* w, unsigned c) { ImGui_ImplGlfw_CharCallback(w, c); });
    glfwSetDropCallback(win_, [](GLFWwindow* w, int n, const char** paths) {
      if (n > 0) self(w).open_file(paths[0]);
    });
  }

  bool ui_wants_mouse() const { return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse; }
  bool ui_over_areas() const {
    return ImGui::GetCurrentContext() && ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
  }

  void touched() {
    last_input_ = Clock::now();
    if (attract_player_) {  // a visitor: the attract loop gives way
      attract_player_.reset();
      new_drawing();
    }
    visitor_present_ = true;  // what is drawn from now is theirs (the attract loop's never is)
  }

  // A pen display's position (x, y of its active area) on the monitor `name` its settings
  // map it to, in canvas pixels: the monitor's place on the desktop, less the window's.
  // nullopt when no monitor of that name is connected.
  std::optional<Vec2> on_monitor(const std::string& name, double x, double y) const {
    int n = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&n);
    for (int i = 0; i < n; ++i) {
      const char* mn = glfwGetMonitorName(monitors[i]);
      const GLFWvidmode* mode = glfwGetVideoMode(monitors[i]);
      if (!mn || name != mn || !mode) continue;
      int mx = 0, my = 0, wx = 0, wy = 0;
      glfwGetMonitorPos(monitors[i], &mx, &my);
      glfwGetWindowPos(win_, &wx, &wy);
      return to_canvas(mx + x * mode->width - wx, my + y * mode->height - wy);
    }
    return std::nullopt;
  }

  Vec2 to_canvas(double x, double y) const {
    const Rect& a = areas_.pad;
    const CanvasSize c = doc_.canvas();
    const double s = std::min(double(a.w) / c.width, double(a.h) / c.height);
    const double ox = a.x + 0.5 * (a.w - c.width * s), oy = a.y + 0.5 * (a.h - c.height * s);
    return {(x - ox) / s, (y - oy) / s};
  }

  void on_button(int button, int action, int) {
    touched();
    double x, y;
    glfwGetCursorPos(win_, &x, &y);
    // ImGui's idea of where the pointer is is a frame old: a touch that lands on the pad
    // straight after a button (a touch screen's or a pen display's pointer jumps there)
    // would still count as over the button. The pad and the model view lie beside the
    // panel, so only an open menu or dialog over them takes a press from them.
    if (action == GLFW_PRESS && !ui_over_areas()) {
      if (areas_.pad.contains(x, y) && button == GLFW_MOUSE_BUTTON_LEFT) {
        doc_.begin_stroke(mouse_eraser_ ? Tool::eraser : Tool::pen, doc_.pad_sample(to_canvas(x, y), 1.0, now_us()));
        mouse_drawing_ = true;
      } else if (areas_.model.contains(x, y)) {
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
      else camera_.pan(x - drag_x_, y - drag_y_, areas_.model.h);
      camera_moved_ = true;
      drag_x_ = x, drag_y_ = y;
    }
  }

  void on_scroll(double dy) {
    touched();
    double x, y;
    glfwGetCursorPos(win_, &x, &y);
    if (!ui_wants_mouse() && areas_.model.contains(x, y)) camera_.zoom(dy > 0 ? 1.15 : 1 / 1.15), camera_moved_ = true;
  }

  void on_key(int key, int action, int mods) {
    if (action != GLFW_PRESS) return;
    touched();
    if (ImGui::GetIO().WantTextInput) return;  // typing a file name
    const bool ctrl = mods & GLFW_MOD_CONTROL;
    switch (key) {
      case GLFW_KEY_TAB: case GLFW_KEY_P: doc_.toggle_phase(); break;
      case GLFW_KEY_1: set_brush(kBrushSmall); break;
      case GLFW_KEY_2: set_brush(kBrushMedium); break;
      case GLFW_KEY_3: set_brush(kBrushLarge); break;
      case GLFW_KEY_Z: ctrl && (mods & GLFW_MOD_SHIFT) ? redo() : undo(); break;
      case GLFW_KEY_Y: redo(); break;
      case GLFW_KEY_DELETE: case GLFW_KEY_C: new_drawing(); break;
      case GLFW_KEY_S: if (!o_.kiosk) save(fs::path(folder_) / fmt::format("sketch-{}.jsonl", std::time(nullptr))); break;
      case GLFW_KEY_E: if (!o_.kiosk) export_model(fs::path(folder_) / fmt::format("sketch-{}.glb", std::time(nullptr))); break;
      case GLFW_KEY_F12: screenshot(fs::path(folder_) / fmt::format("screenshot-{}.png", std::time(nullptr))); break;
      case GLFW_KEY_W: wireframe_ = !wireframe_; break;
      case GLFW_KEY_F: flat_ = !flat_; upload_all(); break;
      case GLFW_KEY_M: material_ = static_cast<Material>((static_cast<int>(material_) + 1) % 4); break;
      case GLFW_KEY_V: cycle_layout(); break;
      case GLFW_KEY_R: camera_framed_ = false; break;
      case GLFW_KEY_ESCAPE: if (!o_.kiosk) glfwSetWindowShouldClose(win_, GLFW_TRUE); break;
      default: break;
    }
  }

  // Actions ------------------------------------------------------------------------------
  void undo() { doc_.undo(), model_.rebuild(); }
  void redo() { doc_.redo(), model_.rebuild(); }
  void new_drawing() {
    doc_.clear();
    model_.rebuild();
    camera_framed_ = false;
    // The next visitor: a name of their own; the last one's files stay where they are.
    visitor_.clear(), qr_.reset(), qr_url_.clear();
    saved_revision_ = UINT64_MAX;
    visitor_present_ = false;
  }
  void set_brush(double r) {
    if (r == brush_) return;
    brush_ = r;
    params_.shading.brush.radius_px = r;
    model_.set_params(params_);  // one brush paints every stroke of the drawing (thesis Fig. 3.13)
  }
  void cycle_layout() {
    layout_ = layout_ == Layout::side_by_side ? Layout::model_only
              : layout_ == Layout::model_only ? Layout::sketch_only : Layout::side_by_side;
  }
  void save(const fs::path& path) {
    try {
      doc_.save(path.string());
      status_ = "saved " + path.string();
    } catch (const std::exception& e) {
      status_ = e.what();
    }
  }
  // The model on screen, or — while it is on the live grid of a large canvas (the refine
  // not there yet) — the drawing built at the parameters' own spacing, off the UI thread.
  void export_model(const fs::path& path) {
    const LiveModel* live = model_.model();
    if (!live) return void(status_ = "nothing to export yet: draw an outline");
    if (exporting_.valid()) return void(status_ = "an export is being written: wait for it");
    ExportOptions eo;
    eo.canvas_width = params_.canvas.width, eo.canvas_height = params_.canvas.height;
    eo.extras = {{"generator", "sketch-viewer"}, {"drawing", live->model().interpretation}};
    if (model_.full_detail()) {
      try {
        if (!live->model().canvas.pixels.empty()) eo.canvas_texture = &live->model().canvas;
        export_mesh(live->model().mesh, path.string(), eo);
        status_ = "exported " + path.string();
      } catch (const std::exception& e) {
        status_ = e.what();
      }
      return;
    }
    status_ = fmt::format("exporting {} at SLS {:g} (on screen: {:.2g}, the live grid)…", path.string(),
                          params_.inflate.sls_px, model_.live_params().inflate.sls_px);
    // Every cell meshed, as the refined model on screen is (LiveModel's mesh), so an export
    // is the same model whenever it is made.
    ModelParams p = params_;
    p.inflate.adaptive_error_px = 0;
    exporting_ = std::async(std::launch::async, [s = doc_.to_session(), p, eo, path]() mutable -> std::string {
      try {
        const Model m = build_model(s, p);
        if (!m.canvas.pixels.empty()) eo.canvas_texture = &m.canvas;
        export_mesh(m.mesh, path.string(), eo);
        return fmt::format("exported {} ({} triangles)", path.string(), m.mesh.triangles.size());
      } catch (const std::exception& e) {
        return e.what();
      }
    });
  }
  void tick_export() {
    if (exporting_.valid() && exporting_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
      status_ = exporting_.get();
  }
  void screenshot(const fs::path& path) {
    int w, h;
    glfwGetFramebufferSize(win_, &w, &h);
    try {
      write_png(path.string(), w, h, renderer_->read_pixels(w, h));
      status_ = "screenshot " + path.string();
    } catch (const std::exception& e) {
      status_ = e.what();
    }
  }
  void open_file(const std::string& path) {
    try {
      doc_.load(open_drawing(path));
      model_.rebuild();
      camera_framed_ = false;
      visitor_present_ = true;
      status_ = "opened " + path;
    } catch (const std::exception& e) {
      std::string m = e.what();
      for (char& c : m)
        if (c == '\n') c = ' ';
      status_ = m;
    }
  }

  // The pen through sketchd --------------------------------------------------------------
  void connect_pen() {
    int err = 0;
    pen_ = Client::connect(o_.socket, &err);
    status_ = pen_ ? "pen: connected to sketchd" : "no sketchd: drawing with the mouse";
  }

  // The pad's buttons and dials (PenInput applied the phase already).
  void run_pad_actions() {
    for (const PadAction a : pen_input_.take_pad_actions()) {
      touched();
      switch (a) {
        case PadAction::undo: undo(); break;
        case PadAction::redo: redo(); break;
        case PadAction::next_brush: set_brush(next_brush(brush_)); break;
        case PadAction::new_drawing: new_drawing(); break;
        case PadAction::brush_larger: set_brush(brush_ < kBrushMedium ? kBrushMedium : kBrushLarge); break;
        case PadAction::brush_smaller: set_brush(brush_ > kBrushMedium ? kBrushMedium : kBrushSmall); break;
        case PadAction::zoom_in: camera_.zoom(1.15), camera_moved_ = true; break;
        case PadAction::zoom_out: camera_.zoom(1 / 1.15), camera_moved_ = true; break;
        case PadAction::toggle_phase:
        case PadAction::none: break;
      }
    }
  }

  void poll_pen() {
    if (!pen_) return;
    Event ev;
    int r;
    while ((r = pen_->next(ev, 0)) == 1) {
      // The attract loop gives way before the pen's first event is applied: giving way
      // starts a new drawing, which would otherwise clear the stroke the pen just began.
      if (attract_player_ && (std::holds_alternative<StrokeBegin>(ev) || std::holds_alternative<Sample>(ev))) touched();
      if (pen_input_.apply(ev, doc_) && std::holds_alternative<Sample>(ev)) touched();
    }
    if (r < 0) {
      pen_.reset();
      status_ = "sketchd went away: drawing with the mouse";
    }
  }

  // Replay and kiosk ---------------------------------------------------------------------
  void start_replay(const std::string& path) {
    new_drawing();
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
    new_drawing();
    if (attract_) {
      attract_player_ = std::make_unique<SessionPlayer>(*attract_, 1.0);
      attract_start_ = Clock::now();
    }
    last_input_ = Clock::now();
  }

  // Take it home (--take-home) ------------------------------------------------------------
  // Once the visitor has left a finished model alone for a few seconds, it is saved for
  // their phone (off the UI thread) and its page's QR code shown; each later change is
  // saved again under the same name, so the code they scanned stays good.
  void tick_take_home() {
    if (!o_.take_home.enabled()) return;
    if (saving_.valid()) {
      if (saving_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
      try {
        const std::string url = saving_.get();
        if (saving_name_ == visitor_) {  // not a visitor who has gone since
          if (url != qr_url_) qr_ = make_qr(url), qr_url_ = url;
          status_ = "saved for the phone: " + url;
        }
      } catch (const std::exception& e) {
        status_ = std::string("could not save the model to take home: ") + e.what();
        fmt::print(stderr, "sketch-viewer: {}\n", status_);
      }
    }
    const LiveModel* live = model_.model();
    // (A refine due: the visitor takes home the model at the parameters' spacing.)
    if (!live || !visitor_present_ || model_.building() || model_.due() || model_.refine_pending() || doc_.drawing() ||
        attract_player_ || player_)
      return;
    if (doc_.revision() == saved_revision_ || doc_.silhouette_strokes() == 0 || live->model().mesh.triangles.empty()) return;
    if (std::chrono::duration<double>(Clock::now() - last_input_).count() < o_.take_home.after_s) return;
    save_pending_ = true;  // draw() takes the poster off this frame, then starts the save
  }

  void start_take_home_save(int w, int h) {
    save_pending_ = false;
    const LiveModel* live = model_.model();
    if (!live) return;
    if (visitor_.empty()) visitor_ = visitor_name(std::time(nullptr), ++visitors_);
    auto k = std::make_shared<Keepsake>();
    k->name = visitor_;
    k->mesh = live->model().mesh;
    k->canvas = live->model().canvas;
    k->canvas_size = doc_.canvas();
    k->session = doc_.to_session();
    k->params = model_.full_detail() ? params_ : model_.live_params();  // (a refine that failed: the live grid's)
    k->drawing = live->model().interpretation;
    k->parameters = cli::describe(o_.model);
    // The poster: the model view of this frame.
    const Rect& a = areas_.model;
    if (a.w > 0 && a.h > 0 && a.x + a.w <= w && a.y + a.h <= h) {
      const auto px = renderer_->read_pixels(w, h);
      k->poster_w = a.w, k->poster_h = a.h;
      k->poster_rgba.resize(std::size_t(a.w) * a.h * 4);
      for (int y = 0; y < a.h; ++y)
        std::copy_n(&px[(std::size_t(a.y + y) * w + a.x) * 4], std::size_t(a.w) * 4, &k->poster_rgba[std::size_t(y) * a.w * 4]);
    }
    saved_revision_ = doc_.revision();
    saving_name_ = visitor_;
    saving_ = std::async(std::launch::async, [s = o_.take_home, k] { return save_keepsake(s, *k); });
  }

  // The QR code of the visitor's model's page, in whole pixels a module with the quiet
  // zone of four modules the standard asks for.
  void draw_take_home(float width) {
    if (!qr_) return;
    ImGui::Spacing();
    ImGui::TextWrapped(o_.kiosk ? "TAKE IT HOME: scan this with your phone" : "Take it home: scan with a phone");
    const int n = qr_->size + 8;
    const float module = std::max(2.0f, std::floor(width / float(n)));
    const ImVec2 o = ImGui::GetCursorScreenPos();
    ImGui::Dummy({module * float(n), module * float(n)});
    remember("qr");
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(o, {o.x + module * float(n), o.y + module * float(n)}, IM_COL32(255, 255, 255, 255));
    for (int y = 0; y < qr_->size; ++y)
      for (int x = 0; x < qr_->size; ++x)
        if (qr_->at(x, y)) {
          const ImVec2 p{o.x + module * float(x + 4), o.y + module * float(y + 4)};
          dl->AddRectFilled(p, {p.x + module, p.y + module}, IM_COL32(0, 0, 0, 255));
        }
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextWrapped("%s", qr_url_.c_str());
    ImGui::PopStyleColor();
  }

  // The kiosk soak (--kiosk-soak N, tests) -------------------------------------------------
  // The kiosk's life in this window, N times over: a visitor's drawing (the session opened
  // by a touch, its model built), the visitor walks away (the idle reset clears it and the
  // attract loop plays for a few frames), the next visitor's touch. With the model of the
  // tenth visitor (the warm-up) and of the last on screen: resident memory, open file descriptors and the GL objects
  // alive (every buffer, texture, vertex array, framebuffer, renderbuffer, shader and
  // program name the context knows).
  static int gl_objects() {
    int n = 0;
    for (GLuint name = 1; name <= 8192; ++name)
      n += glIsBuffer(name) + glIsTexture(name) + glIsVertexArray(name) + glIsFramebuffer(name) +
           glIsRenderbuffer(name) + glIsShader(name) + glIsProgram(name);
    return n;
  }

  void tick_soak() {
    if (!soak_) return;
    KioskSoak& s = *soak_;
    const bool ready = model_.ready();
    switch (s.phase) {
      case 0:  // a visitor: a touch (the attract loop gives way), the drawing, its model
        if (s.frames++ == 0) {
          touched();
          doc_.load(s.visitor);
          model_.rebuild();
        } else if (ready) {
          // Measured here, with the visitor's model on screen and no build in flight (in
          // the attract loop a build of its drawing may be half done, its memory in use).
          const int visitor = s.done + 1;
          if (visitor == std::max(1, s.target / 10)) s.rss0 = resident_kb(), s.fds0 = open_fds(), s.gl0 = gl_objects();
          if (visitor == s.target) s.rss1 = resident_kb(), s.fds1 = open_fds(), s.gl1 = gl_objects();
          s.phase = 1, s.frames = 0;
          last_input_ = Clock::now() - std::chrono::milliseconds(static_cast<long>(o_.idle_reset * 1000) + 1000);
        }
        break;
      case 1:  // walked away: tick_kiosk resets and starts the attract loop
        if (attract_player_) ++s.resets, s.phase = 2, s.frames = 0;
        break;
      default:  // the attract loop, a few frames of it
        if (++s.frames < 3) break;
        s.phase = 0, s.frames = 0;
        if (++s.done == s.target) {
          fmt::print("kiosk soak: {} visitors, {} idle resets with the attract loop; resident {} kB after warm-up, "
                     "{} kB at the end ({:+} kB); open fds {} -> {}; GL objects {} -> {}\n",
                     s.done, s.resets, s.rss0, s.rss1, s.rss1 - s.rss0, s.fds0, s.fds1, s.gl0, s.gl1);
          std::fflush(stdout);
          s.result = (s.rss1 - s.rss0 > 16 * 1024 || s.fds1 > s.fds0 || s.gl1 > s.gl0 || s.resets != s.done) ? 1 : 0;
          glfwSetWindowShouldClose(win_, GLFW_TRUE);
        }
    }
  }

  // The model follows the drawing (core/scheduler.hpp); what it says changed goes to the
  // renderer.
  struct ToRenderer final : Screen {
    App& app;
    explicit ToRenderer(App& a) : app(a) {}
    void show_model(const LiveModel& live) override {
      app.renderer_->set_mesh(live.model().mesh, live.normals(), !app.flat_);
      app.frame_if_needed(live.model().mesh);
    }
    void show_vertices(const LiveModel& live, const std::vector<std::uint32_t>& moved) override {
      app.renderer_->update_vertices(live.model().mesh, live.normals(), moved);
    }
    void show_preview(const Model& preview) override {
      app.renderer_->set_mesh(preview.mesh, !app.flat_);
      app.frame_if_needed(preview.mesh);
    }
    void show_nothing() override { app.renderer_->set_mesh(IndexedMesh{}, !app.flat_); }
    void ink_changed() override { app.ink_dirty_ = true; }
  };

  // The model on screen again (flat or smooth shading changed).
  void upload_all() {
    if (const LiveModel* live = model_.model()) screen_.show_model(*live), screen_.ink_changed();
  }

  // Frames the model once, and again while it grows out of the frame (an outline being
  // drawn, a replay) unless the user has moved the camera since.
  void frame_if_needed(const IndexedMesh& mesh) {
    if (mesh.vertices.empty()) return;
    Vec3 lo = mesh.vertices.front(), hi = lo;
    for (const Vec3& v : mesh.vertices) lo.minimize(v), hi.maximize(v);
    const Vec3 c = 0.5 * (lo + hi);
    const double r = 0.5 * (hi - lo).norm();
    if (camera_framed_) {
      if (camera_moved_) return;
      if (r <= 1.1 * framed_radius_ && (c - framed_center_).norm() <= 0.1 * framed_radius_) return;
    }
    frame_camera(camera_, view_, mesh, doc_.canvas());
    camera_framed_ = true, camera_moved_ = false;
    framed_center_ = c, framed_radius_ = r;
  }

  // The UI -------------------------------------------------------------------------------
  void draw() {
    int w, h;
    glfwGetFramebufferSize(win_, &w, &h);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    // ImGui's GLFW backend reads the pointer only while the window has the focus or the
    // pointer has entered it; a kiosk's fullscreen window without a window manager may
    // have neither, and its buttons would not see a touch.
    if (ImGuiIO& io = ImGui::GetIO(); !ImGui::IsMousePosValid(&io.MousePos)) {
      double x = 0, y = 0;
      glfwGetCursorPos(win_, &x, &y);
      io.MousePos = ImVec2(float(x), float(y));
    }
    ImGui::NewFrame();
    const float menu_h = o_.kiosk ? 0.0f : draw_menu();
    const float panel_w = (o_.kiosk ? 260.0f : 300.0f) * scale_;
    const float status_h = ImGui::GetFrameHeightWithSpacing() + 6 * scale_;
    const Rect work{0, int(menu_h), std::max(0, w - int(panel_w)), std::max(0, h - int(menu_h) - int(status_h))};
    areas_ = split_areas(work, layout_);
    if (native_pending_ && areas_.pad.w >= 64 && areas_.pad.h >= 64) use_native_canvas({areas_.pad.w, areas_.pad.h});
    draw_panel(float(w) - panel_w, menu_h, panel_w, float(h) - menu_h - status_h);
    draw_status(0, float(h) - status_h, float(w), status_h);
    draw_dialogs();
    ImGui::Render();

    // The pad and the model, then the UI over them.
    if (ink_dirty_) {
      const CanvasSize c = doc_.canvas();
      const LiveModel* live = model_.model();
      renderer_->set_canvas(live && !live->model().canvas.pixels.empty() ? live->model().canvas
                                                                         : Image(c.width, c.height, 1.0f));
      ink_dirty_ = false;
    }
    renderer_->begin_frame(w, h, {0.93f, 0.93f, 0.95f, 1});
    const Areas& a = areas_;
    if (a.pad.w > 0) {
      const CanvasSize c = doc_.canvas();
      renderer_->fill_rect(a.pad, {0.85f, 0.85f, 0.88f, 1});
      renderer_->draw_canvas(a.pad, c.width, c.height);
      std::vector<std::vector<float>> outlines, current;
      for (const auto& st : doc_.strokes())
        if (st.phase == Phase::silhouette) outlines.push_back(strip(st));
      renderer_->draw_lines(a.pad, c.width, c.height, outlines, 2.5f * scale_, {0.05f, 0.05f, 0.1f, 1});
      if (doc_.current()) {
        current.push_back(strip(*doc_.current()));
        const bool sil = doc_.current()->phase == Phase::silhouette;
        renderer_->draw_lines(a.pad, c.width, c.height, current, sil ? 2.5f * scale_ : float(2 * brush_),
                              sil ? Color{0.05f, 0.05f, 0.1f, 1} : Color{0.2f, 0.2f, 0.3f, 0.6f});
      }
    }
    if (a.model.w > 0) {
      renderer_->fill_rect(a.model, {0.98f, 0.98f, 1.0f, 1});
      renderer_->draw_mesh(a.model, camera_, material_, wireframe_);
    }
    if (save_pending_) start_take_home_save(w, h);
    glViewport(0, 0, w, h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    write_ui_map();
  }

  // The paper at the screen's resolution (--native-canvas): the canvas becomes the pad's
  // rectangle, once, when the window first has its size; a drawing already open is mapped
  // onto it as a pen's would be (the pad's sessions record its size, so nothing stretches).
  void use_native_canvas(CanvasSize c) {
    native_pending_ = false;
    if (c.width == params_.canvas.width && c.height == params_.canvas.height) return;
    try {
      check_canvas_budget(c, params_.inflate.memory_budget);
    } catch (const ModelError& e) {
      status_ = fmt::format("the paper stays {}x{}: {}", params_.canvas.width, params_.canvas.height, e.what());
      return;
    }
    const Session drawn = doc_.to_session();
    const Phase phase = doc_.phase();
    params_.canvas = c;
    doc_ = Document(c);
    if (!drawn.strokes.empty()) doc_.load(drawn);
    doc_.set_phase(phase);
    renderer_->set_canvas(Image(c.width, c.height, 1.0f));
    finest_sls_ = static_cast<float>(
        std::max(0.5, std::ceil(finest_sls(c.width, c.height, memory_budget(params_.inflate.memory_budget)) * 10) / 10));
    model_.set_params(params_);
    ink_dirty_ = true;
    camera_framed_ = false;
  }

  float draw_menu() {
    if (!ImGui::BeginMainMenuBar()) return 0;
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("Open…", "drop a file")) open_dialog_ = true, refresh_folder();
      if (ImGui::MenuItem("Save drawing…", "S")) save_dialog_ = true, file_name_ = "drawing.jsonl";
      if (ImGui::BeginMenu("Export model")) {
        for (const char* f : {"glb", "gltf", "obj", "stl", "3mf", "ply", "off"})
          if (ImGui::MenuItem(f)) export_dialog_ = true, file_name_ = std::string("model.") + f;
        ImGui::EndMenu();
      }
      if (ImGui::MenuItem("Screenshot", "F12")) screenshot(fs::path(folder_) / fmt::format("screenshot-{}.png", std::time(nullptr)));
      ImGui::Separator();
      if (ImGui::MenuItem("Quit", "Esc")) glfwSetWindowShouldClose(win_, GLFW_TRUE);
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
      if (ImGui::MenuItem("Undo", "Ctrl+Z", false, doc_.can_undo())) undo();
      if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, doc_.can_redo())) redo();
      if (ImGui::MenuItem("New drawing", "Del")) new_drawing();
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      for (auto [name, v] : {std::pair{"Front", View::front}, {"Side", View::side}, {"Iso", View::iso}})
        if (ImGui::MenuItem(name, nullptr, view_ == v)) view_ = v, camera_framed_ = false;
      ImGui::Separator();
      ImGui::MenuItem("Wireframe", "W", &wireframe_);
      if (ImGui::MenuItem("Flat shading", "F", flat_)) flat_ = !flat_, upload_all();
      const char* mats[] = {"Clay", "Gray", "Wood", "Normals"};
      for (int k = 0; k < 4; ++k)
        if (ImGui::MenuItem(mats[k], nullptr, int(material_) == k)) material_ = static_cast<Material>(k);
      ImGui::Separator();
      if (ImGui::MenuItem("Sketch and model", "V", layout_ == Layout::side_by_side)) layout_ = Layout::side_by_side;
      if (ImGui::MenuItem("Model only", nullptr, layout_ == Layout::model_only)) layout_ = Layout::model_only;
      if (ImGui::MenuItem("Sketch only", nullptr, layout_ == Layout::sketch_only)) layout_ = Layout::sketch_only;
      ImGui::EndMenu();
    }
    const float hgt = ImGui::GetWindowSize().y;
    ImGui::EndMainMenuBar();
    return hgt;
  }

  void draw_panel(float x, float y, float w, float h) {
    ImGui::SetNextWindowPos({x, y});
    ImGui::SetNextWindowSize({w, h});
    ImGui::Begin("##panel", nullptr, ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                                         ImGuiWindowFlags_NoCollapse);
    const float bw = ImGui::GetContentRegionAvail().x;
    const bool outline = doc_.phase() == Phase::silhouette;
    // Kiosk: targets a fingertip or a pen held by a stranger hits (about 1 cm).
    const float tall = o_.kiosk ? ImGui::GetFrameHeight() * 2.2f : 0.0f;
    // The phase: the thesis's two steps.
    ImGui::TextUnformatted("Step");
    if (phase_button(o_.kiosk ? "1  OUTLINE" : "1  Outline", outline, bw * 0.5f - 4 * scale_)) doc_.set_phase(Phase::silhouette);
    remember("outline");
    ImGui::SameLine();
    if (phase_button(o_.kiosk ? "2  SHADE" : "2  Shade", !outline, bw * 0.5f - 4 * scale_)) doc_.set_phase(Phase::shading);
    remember("shade");
    ImGui::Spacing();
    const float third = bw / 3.0f - 6 * scale_;
    ImGui::BeginDisabled(!doc_.can_undo());
    if (ImGui::Button(o_.kiosk ? "UNDO" : "Undo", {third, tall})) undo();
    remember("undo");
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!doc_.can_redo());
    if (ImGui::Button(o_.kiosk ? "REDO" : "Redo", {third, tall})) redo();
    remember("redo");
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button(o_.kiosk ? "NEW" : "New", {third, tall})) new_drawing();
    remember("new");
    // The brush.
    ImGui::Spacing();
    ImGui::TextUnformatted("Brush");
    for (auto [name, r] : {std::pair{"S", kBrushSmall}, {"M", kBrushMedium}, {"L", kBrushLarge}}) {
      if (o_.kiosk) {
        if (phase_button(name, brush_ == r, third)) set_brush(r);
      } else if (ImGui::RadioButton(name, brush_ == r)) {
        set_brush(r);
      }
      ImGui::SameLine();
    }
    if (!o_.kiosk) {
      ImGui::Checkbox("Eraser (mouse)", &mouse_eraser_);
      remember("eraser");
    }
    ImGui::NewLine();
    if (o_.kiosk) {
      if (ImGui::Button("RESET VIEW", {bw, tall})) camera_framed_ = false;
      draw_take_home(bw);
      ImGui::End();
      return;
    }
    draw_take_home(bw);
    // The model's parameters: each change builds the model again.
    if (ImGui::CollapsingHeader("Model", ImGuiTreeNodeFlags_DefaultOpen)) {
      ModelParams p = params_;
      bool changed = false;
      float ic = float(p.inflate.ic), sls = float(p.inflate.sls_px), depth = float(p.shading.apply.depth_px);
      int iters = p.shading.sfs.iterations;
      // The sliders leave room for the longest label beside them.
      ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize("IC (roundness)").x -
                           ImGui::GetStyle().ItemInnerSpacing.x);
      if (ImGui::SliderFloat("IC (roundness)", &ic, 0.0f, 1.5f, "%.2f")) p.inflate.ic = ic, changed = true;
      remember("ic_slider", true);
      // No finer than a drawing filling the canvas can be built in the memory there is
      // (sketch/budget.hpp), typed values included.
      const float finest = finest_sls_;
      if (ImGui::SliderFloat("SLS (grid, px)", &sls, finest, 8.0f, "%.1f", ImGuiSliderFlags_AlwaysClamp))
        p.inflate.sls_px = sls, changed = true;
      remember("sls_slider", true);
      float tec = float(p.inflate.tec_px);
      if (ImGui::SliderFloat("TEC (rim, px)", &tec, finest, 8.0f, "%.1f", ImGuiSliderFlags_AlwaysClamp))
        p.inflate.tec_px = tec, changed = true;
      remember("tec_slider", true);
      if (ImGui::SliderFloat("Depth (px)", &depth, 0.0f, 20.0f, "%.1f")) p.shading.apply.depth_px = depth, changed = true;
      remember("depth_slider", true);
      if (ImGui::SliderInt("SFS sweeps", &iters, 0, 20)) p.shading.sfs.iterations = iters, changed = true;
      const char* methods[] = {"auto", "sweep (thesis)", "general"};
      int m = static_cast<int>(p.method);
      if (ImGui::Combo("Inflate", &m, methods, 3)) p.method = static_cast<InflateMethod>(m), changed = true;
      ImGui::PopItemWidth();
      bool holes = p.silhouette.inner_holes;
      if (ImGui::Checkbox("Inner outlines are holes", &holes)) p.silhouette.inner_holes = holes, changed = true;
      bool emboss = p.shading.apply.emboss;
      if (ImGui::Checkbox("Ink raises (emboss)", &emboss)) p.shading.apply.emboss = emboss, changed = true;
      changed |= light_gizmo(p);
      if (changed) {
        params_ = p;
        model_.set_params(params_);
      }
    }
    if (ImGui::CollapsingHeader("Last build", ImGuiTreeNodeFlags_DefaultOpen)) {
      if (const LiveModel* live = model_.model()) {
        const Model& m = live->model();
        const MeshReport r = analyze_cached(m);
        ImGui::Text("%zu triangles, %s", r.triangles, r.closed_manifold() ? "closed" : "NOT closed");
        ImGui::Text("%s method, %.0f ms", m.method_used == InflateMethod::sweep ? "sweep" : "general",
                    model_.last_build_ms());
        // A large canvas: the lifts and edits on the live grid, the refine after them.
        if (!model_.full_detail())
          ImGui::TextWrapped("on the live grid, SLS %.2f px%s", model_.live_params().inflate.sls_px,
                             model_.refine_pending() ? ": the full detail comes when the pen rests" : "");
        else if (model_.live_params().inflate.sls_px != params_.inflate.sls_px)
          ImGui::Text("full detail, SLS %g px (refined in %.0f ms)", params_.inflate.sls_px, model_.last_refine_ms());
        if (!model_.refine_error().empty()) ImGui::TextWrapped("no full detail: %s", model_.refine_error().c_str());
        for (const auto& t : m.timings) ImGui::BulletText("%s %.1f ms", t.stage.c_str(), t.ms);
        ImGui::TextWrapped("%s", m.interpretation.c_str());
        if (live->last().vertices) ImGui::Text("last stamp: %zu px, %zu vertices%s", live->last().pixels,
                                               live->last().vertices, live->last().renormalized ? " (rescaled)" : "");
      } else {
        ImGui::TextDisabled(model_.building() ? "building…" : "no model yet");
      }
    }
    if (ImGui::CollapsingHeader("Tablet", ImGuiTreeNodeFlags_DefaultOpen)) {
      if (!pen_) {
        ImGui::TextWrapped("No sketchd: drawing with the mouse. Start sketchd and plug in a tablet.");
        if (ImGui::Button("Connect")) connect_pen();
      } else if (pen_input_.devices().empty()) {
        ImGui::TextWrapped("sketchd is running; no tablet is connected.");
      } else {
        for (const auto& [id, d] : pen_input_.devices()) {
          ImGui::BulletText("%s (%04x:%04x)", d.name.c_str(), d.vendor_id, d.product_id);
          // What it has, as the device table or libwacom say (nothing when neither knows).
          std::string has;
          for (auto [n, what] : {std::pair{d.pen_buttons, "pen buttons"}, std::pair{d.pad_buttons, "pad buttons"},
                                 std::pair{d.pad_wheels, "wheels"}, std::pair{d.pad_strips, "strips"}})
            if (n > 0) has += fmt::format("{}{} {}", has.empty() ? "" : ", ", n, what);
          if (!has.empty()) ImGui::TextDisabled("  %s", has.c_str());
          if (!d.monitor.empty())
            ImGui::TextDisabled(on_monitor(d.monitor, 0.5, 0.5) ? "  pen display on %s" : "  mapped to %s, which is not connected: onto the canvas",
                                d.monitor.c_str());
          // The pad's bindings (defaults, or the tablet's settings file's "pad").
          if ((pen_input_.pad_seen() || d.pad_buttons || d.pad_wheels || d.pad_strips) &&
              ImGui::TreeNodeEx(fmt::format("pad bindings##{}", id).c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
            ImGui::TextDisabled("%s", pen_input_.bindings_source(id).c_str());
            for (const std::string& line : pen_input_.bindings(id).describe()) ImGui::BulletText("%s", line.c_str());
            ImGui::TreePop();
          }
        }
        const auto& pen = pen_input_.pen();
        ImGui::Text("%s%s", pen.in_proximity ? "pen near" : "pen away", pen.tip ? ", touching" : "");
        ImGui::ProgressBar(float(pen.pressure), {-1, 0}, fmt::format("pressure {:.0f} %", pen.pressure * 100).c_str());
        ImGui::Text("tilt %+.0f° %+.0f°   buttons %u   %s", pen.tilt_x, pen.tilt_y, pen.buttons,
                    pen.tool == Tool::eraser ? "eraser" : "tip");
        if (pen.distance >= 0 && pen.in_proximity && !pen.tip)
          ImGui::ProgressBar(float(1 - pen.distance), {-1, 0}, fmt::format("hover {:.0f} %", pen.distance * 100).c_str());
        if (pen.tool_serial || pen.tool_type)
          ImGui::TextDisabled("pen 0x%x, serial %llx", pen.tool_type, static_cast<unsigned long long>(pen.tool_serial));
        ImGui::TextDisabled("barrel button: outline ⇄ shade");
      }
    }
    ImGui::End();
  }

  bool phase_button(const char* label, bool active, float width) {
    if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.30f, 0.50f, 0.85f, 1.0f));
    const bool pressed = ImGui::Button(label, {width, ImGui::GetFrameHeight() * 1.6f});
    if (active) ImGui::PopStyleColor();
    return pressed;
  }

  // The light: a small sphere lit from where the light is; drag the dot to move it.
  bool light_gizmo(ModelParams& p) {
    ImGui::TextUnformatted("Light (drag)");
    const float r = 40 * scale_;
    const ImVec2 o = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##light", {2 * r, 2 * r});
    remember("light");
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 c{o.x + r, o.y + r};
    dl->AddCircleFilled(c, r, IM_COL32(225, 205, 185, 255), 48);
    const Vec2 d = light_to_disc(p.shading.sfs.light);
    dl->AddCircleFilled({c.x + float(d.x) * r * 0.55f, c.y - float(d.y) * r * 0.55f}, r * 0.35f, IM_COL32(250, 240, 230, 255), 32);
    dl->AddCircle(c, r, IM_COL32(120, 110, 100, 255), 48);
    const ImVec2 dot{c.x + float(d.x) * r, c.y - float(d.y) * r};
    dl->AddCircleFilled(dot, 4 * scale_, IM_COL32(230, 160, 20, 255));
    if (ImGui::IsItemActive()) {
      const ImVec2 m = ImGui::GetIO().MousePos;
      p.shading.sfs.light = disc_to_light({(m.x - c.x) / r, -(m.y - c.y) / r});
      return false;  // while dragging: built when released
    }
    if (ImGui::IsItemDeactivated()) return true;
    ImGui::SameLine();
    ImGui::Text("%.2f, %.2f, %.2f", p.shading.sfs.light.x, p.shading.sfs.light.y, p.shading.sfs.light.z);
    return false;
  }

  void draw_status(float x, float y, float w, float h) {
    ImGui::SetNextWindowPos({x, y});
    ImGui::SetNextWindowSize({w, h});
    ImGui::Begin("##status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    GuideState g;
    g.phase = doc_.phase();
    g.outline_strokes = doc_.silhouette_strokes();
    g.shading_strokes = doc_.strokes().size() - doc_.silhouette_strokes();
    g.drawing = doc_.drawing();
    g.building = model_.building();
    g.has_model = model_.model() != nullptr;
    g.pen = pen_ && !pen_input_.devices().empty();
    g.kiosk = o_.kiosk;
    g.attract = attract_player_ != nullptr;
    g.take_home = qr_.has_value();
    g.model_error = model_.error();
    ImGui::TextUnformatted(guide(g).c_str());
    remember("status");
    if (!status_.empty() && !o_.kiosk) {
      ImGui::SameLine(w * 0.62f);
      ImGui::TextDisabled("%s", status_.c_str());
    }
    ImGui::End();
  }

  // Open, save and export dialogs (not at a kiosk).
  void refresh_folder() {
    try {
      entries_ = list_folder(folder_);
    } catch (const std::exception& e) {
      entries_.clear();
      status_ = e.what();
    }
  }

  void draw_dialogs() {
    if (o_.kiosk) return;
    if (open_dialog_) ImGui::OpenPopup("Open a drawing"), open_dialog_ = false;
    if (save_dialog_) ImGui::OpenPopup("Save the drawing"), save_dialog_ = false;
    if (export_dialog_) ImGui::OpenPopup("Export the model"), export_dialog_ = false;
    ImGui::SetNextWindowSize({520 * scale_, 420 * scale_}, ImGuiCond_Appearing);
    if (ImGui::BeginPopupModal("Open a drawing")) {
      ImGui::TextWrapped("%s", folder_.c_str());
      ImGui::BeginChild("##files", {0, -ImGui::GetFrameHeightWithSpacing()}, true);
      for (const auto& e : entries_) {
        const std::string label = e.folder ? e.name + "/" : e.name;
        if (ImGui::Selectable(label.c_str(), false, ImGuiSelectableFlags_DontClosePopups)) {
          if (e.folder) {
            folder_ = fs::weakly_canonical(fs::path(folder_) / e.name).string();
            refresh_folder();
            break;
          }
          open_file((fs::path(folder_) / e.name).string());
          ImGui::CloseCurrentPopup();
        }
      }
      ImGui::EndChild();
      if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
      ImGui::SameLine();
      ImGui::TextDisabled("sessions (.jsonl) and HID traces (.txt)");
      ImGui::EndPopup();
    }
    auto name_dialog = [&](const char* title, const char* verb, auto&& act) {
      if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
      ImGui::Text("In %s", folder_.c_str());
      char buf[512];
      std::snprintf(buf, sizeof buf, "%s", file_name_.c_str());
      if (ImGui::InputText("File name", buf, sizeof buf)) file_name_ = buf;
      if (ImGui::Button(verb)) {
        act(fs::path(folder_) / file_name_);
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    };
    name_dialog("Save the drawing", "Save", [&](const fs::path& p) { save(with_extension(p.string(), ".jsonl")); });
    name_dialog("Export the model", "Export", [&](const fs::path& p) { export_model(p); });
  }

  const MeshReport& analyze_cached(const Model& m) {
    if (&m.mesh != analyzed_ || m.mesh.triangles.size() != analyzed_n_) {
      report_ = analyze(m.mesh);
      analyzed_ = &m.mesh, analyzed_n_ = m.mesh.triangles.size();
    }
    return report_;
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
  ModelParams params_;
  GLFWwindow* win_ = nullptr;
  float scale_ = 1;
  std::unique_ptr<Renderer> renderer_;
  Document doc_;
  bool native_pending_ = false;
  Camera camera_;
  View view_ = View::iso;
  Areas areas_;
  // The model.
  ModelScheduler model_;
  ToRenderer screen_{*this};
  bool ink_dirty_ = true;
  MeshReport report_;
  const IndexedMesh* analyzed_ = nullptr;
  std::size_t analyzed_n_ = 0;
  // View and tools.
  bool camera_moved_ = false;  // by the user, since the last framing
  Vec3 framed_center_{0, 0, 0};
  double framed_radius_ = 0;
  bool camera_framed_ = false, wireframe_ = false, flat_ = false, mouse_drawing_ = false, mouse_eraser_ = false;
  int dragging_ = 0;
  double drag_x_ = 0, drag_y_ = 0, brush_ = kBrushMedium;
  float finest_sls_ = 0.5f;  // the SLS and TEC sliders' least (sketch/budget.hpp)
  Material material_ = Material::clay;
  Layout layout_ = Layout::side_by_side;
  // Files.
  std::string folder_, file_name_, status_;
  std::vector<FileEntry> entries_;
  bool open_dialog_ = false, save_dialog_ = false, export_dialog_ = false;
  // The pen, replay and kiosk.
  std::unique_ptr<Client> pen_;
  PenInput pen_input_;
  std::unique_ptr<SessionPlayer> player_, attract_player_;
  std::optional<KioskSoak> soak_;
  std::optional<Session> attract_;
  Clock::time_point replay_start_, attract_start_, last_input_;
  // Take it home: this visitor's name, the save in flight, the QR code on screen.
  std::string visitor_, saving_name_, qr_url_;
  unsigned visitors_ = 0;
  std::uint64_t saved_revision_ = UINT64_MAX;
  bool save_pending_ = false, visitor_present_ = false;
  std::future<std::string> saving_, exporting_;
  std::optional<QrCode> qr_;
  // Tests.
  std::map<std::string, Rect> ui_map_;
  std::string last_ui_map_;
};

}  // namespace

int run_app(const Options& o) {
  App a(o);
  return a.run();
}

}  // namespace sketch::viewer
