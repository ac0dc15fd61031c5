#include "window.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sketch/cli/parse.hpp"
#include "sketch/live.hpp"

namespace sketch::viewer {

ModelParams full_params(const Options& o) { return cli::model_params(o.model); }

ModelParams soak_params(const Options& o) {
  ModelParams p = full_params(o);
  const ModelParams preview = outline_preview(p);
  p.inflate.sls_px = preview.inflate.sls_px, p.inflate.tec_px = preview.inflate.tec_px;
  return p;
}

View parse_view(const std::string& v) {
  if (v == "front") return View::front;
  if (v == "side") return View::side;
  if (v == "iso") return View::iso;
  throw std::invalid_argument("--view must be front, side or iso");
}

std::pair<int, int> parse_size(const std::string& s) {
  CanvasSize c = cli::parse_canvas_size(s);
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

}  // namespace sketch::viewer
