// sketch-viewer: the sketch pad and the 3D view (GLFW, OpenGL 3.3 core). Interactive by
// default (app.cpp); --render and --soak work headless (headless.cpp).
#include <GLFW/glfw3.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <string>

#include "render/renderer.hpp"
#include "sketch/huge_pages.hpp"
#include "sketch/cli/socket_option.hpp"
#include "window.hpp"

using namespace sketch::viewer;

int main(int argc, char** argv) {
  sketch::keep_freed_memory();  // the model is rebuilt for every stroke (sketch/huge_pages.hpp)
  CLI::App app{"sketch-viewer: draw a silhouette, shade it, see the model (Sketchform)"};
  Options o;
  app.add_option("session", o.open, "Open a session file");
  app.add_option("--replay", o.replay, "Play a session back with its original timing");
  app.add_option("--speed", o.speed, "Replay speed factor")->capture_default_str();
  sketch::cli::add_socket_option(app, o.socket);
  app.add_flag("--no-pen", o.no_pen, "Do not connect to sketchd (mouse only)");
  app.add_flag("--kiosk", o.kiosk, "Fullscreen, on-screen buttons only, idle reset");
  app.add_option("--idle-reset", o.idle_reset, "Kiosk: start over after this many idle seconds")->capture_default_str();
  app.add_option("--attract", o.attract, "Kiosk: replay this session while nobody draws");
  app.add_option("--take-home", o.take_home.dir,
                 "Save each visitor's model into this folder (the one `sketch serve` serves) and show the QR code of its page");
  app.add_option("--take-home-url", o.take_home.url, "The address phones reach `sketch serve` at, e.g. http://192.168.1.20:8080");
  app.add_option("--take-home-after", o.take_home.after_s, "Save once the visitor has left the model alone this many seconds")
      ->capture_default_str();
  app.add_option("--take-home-bytes", o.take_home.max_bytes, "The phone's GLB at most this large")->capture_default_str();
  app.add_option("--render", o.render, "Render this session headless and exit (with --screenshot)");
  app.add_option("--screenshot", o.screenshot, "PNG to write (--render)");
  app.add_option("--size", o.size, "Window or image size WxH")->capture_default_str();
  app.add_option("--view", o.view, "Render view: front, side or iso")->capture_default_str();
  app.add_flag("--wireframe", o.wireframe, "Wireframe overlay");
  app.add_flag("--flat", o.flat, "Flat normals");
  app.add_option("--material", o.material, "clay (matcap), gray, wood (procedural texture) or normals")
      ->capture_default_str();
  app.add_option("--layout", o.layout, "Render: model, or both (sketch beside the model)")->capture_default_str();
  sketch::cli::add_model_options(app, o.model);
  app.add_option("--save-dir", o.save_dir, "Where SAVE and EXPORT write")->capture_default_str();
  app.add_option("--settings-dir", o.settings_dir,
                 "The tablets' settings files, whose \"pad\" entries rebind the pad's controls (default: sketchd's, ~/.config/sketchd)");
  app.add_option("--sheet", o.sheet, "Render these sessions or Quick, Draw! .ndjson files as a contact sheet (--screenshot, --size per tile)");
  app.add_option("--columns", o.sheet_columns, "Contact sheet: tiles per row")->capture_default_str();
  app.add_option("--ui-map", o.ui_map, "Tests: keep this JSON file of the widgets' screen rectangles up to date");
  app.add_option("--bench-upload", o.bench_upload,
                 "Benchmark: time the GPU upload of this session's model and of each shading sample's vertices");
  app.add_option("--soak", o.soak, "Test: run this many drawings headless and check memory and handles");
  app.add_option("--kiosk-soak", o.kiosk_soak,
                 "Test: the kiosk's life this many times over in the real window (a visitor's drawing, the idle "
                 "reset, the attract loop); checks memory, handles and GL objects");
  bool native_on = false, native_off = false;
  auto* native_flag = app.add_flag("--native-canvas", native_on,
                                   "The canvas is the paper's rectangle on screen, a canvas pixel per screen pixel (the "
                                   "default with --kiosk unless --canvas is given)");
  app.add_flag("--fixed-canvas", native_off, "The --canvas size fitted into the paper's rectangle (the default outside --kiosk)")
      ->excludes(native_flag);
  bool monitors = false;
  app.add_flag("--monitors", monitors, "List the connected monitors by the names a pen display's \"monitor\" setting takes");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  o.native_canvas = native_on || (!native_off && o.kiosk && app.count("--canvas") == 0);
  static std::string glfw_error;
  glfwSetErrorCallback([](int, const char* what) { glfw_error = what ? what : ""; });
  if (!glfwInit()) {
    fmt::print(stderr, "sketch-viewer: cannot initialize GLFW: {} (no display? run under xvfb-run)\n", glfw_error);
    return 1;
  }
  int rc = 0;
  try {
    parse_material(o.material);
    parse_view(o.view);
    full_params(o);  // the model's options, checked before any window opens
    if (o.take_home.enabled() || !o.take_home.url.empty()) check_take_home(o.take_home);
    if (monitors) {
      int n = 0;
      GLFWmonitor** list = glfwGetMonitors(&n);
      if (n == 0) fmt::print("no monitor connected\n");
      for (int i = 0; i < n; ++i) {
        int x = 0, y = 0;
        glfwGetMonitorPos(list[i], &x, &y);
        const GLFWvidmode* mode = glfwGetVideoMode(list[i]);
        const char* name = glfwGetMonitorName(list[i]);
        fmt::print("{}  {}x{} at {},{}{}\n", name ? name : "?", mode ? mode->width : 0, mode ? mode->height : 0, x, y,
                   i == 0 ? "  (primary)" : "");
      }
    } else if (!o.sheet.empty()) {
      if (o.screenshot.empty()) throw std::invalid_argument("--sheet needs --screenshot OUT.png");
      rc = render_sheet(o, o.sheet);
    } else if (!o.render.empty()) {
      if (o.screenshot.empty()) throw std::invalid_argument("--render needs --screenshot OUT.png");
      rc = render_headless(o);
    } else if (!o.bench_upload.empty()) {
      rc = bench_upload(o);
    } else if (o.kiosk_soak > 0) {
      if (!o.kiosk || o.attract.empty() || o.open.empty())
        throw std::invalid_argument("--kiosk-soak needs --kiosk, --attract SESSION and a visitor's SESSION");
      rc = run_app(o);
    } else if (o.soak > 0) {
      rc = soak(o);
    } else {
      rc = run_app(o);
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
