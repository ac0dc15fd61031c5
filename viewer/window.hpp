// What the headless renders, the soak and the window share: the window, sizes, views and
// how the camera frames a model.
#pragma once

#include <GLFW/glfw3.h>

#include <string>
#include <utility>

#include "core/camera.hpp"
#include "options.hpp"
#include "sketch/silhouette.hpp"

namespace sketch::viewer {

View parse_view(const std::string& v);
std::pair<int, int> parse_size(const std::string& s);
// Front and side views frame the canvas (1 canvas px → the same image px in both), so
// renders measure the model; iso frames the model itself.
void frame_camera(Camera& cam, View view, const IndexedMesh& mesh, CanvasSize canvas);
// An OpenGL 3.3 core window (hidden for headless work), its context current.
GLFWwindow* make_window(int w, int h, bool visible, bool fullscreen, const char* title);

int render_headless(const Options& o);
int render_sheet(const Options& o, const std::vector<std::string>& files);
int soak(const Options& o);
// The GPU side of the live model: the full model's upload and each shading sample's changed
// vertices (glBufferSubData), timed to glFinish, on whatever renderer the context has.
int bench_upload(const Options& o);
int run_app(const Options& o);

}  // namespace sketch::viewer
