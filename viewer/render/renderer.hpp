// OpenGL 3.3 core rendering (through libepoxy): the model (lit, with a material, an
// optional wireframe overlay), the sketch pad (the shading canvas as a texture, the
// outlines as lines) and flat UI (rectangles and stb_easy_font text). No fixed function.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/rect.hpp"
#include "sketch/image.hpp"
#include "sketch/indexed_mesh.hpp"

namespace sketch::viewer {

enum class Material { clay, gray, wood, normals };
Material parse_material(const std::string& name);  // throws std::invalid_argument

class Renderer {
 public:
  Renderer();  // needs a current GL 3.3 core context; throws std::runtime_error
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Uploads (replaces) the model; `smooth` shades with vertex normals, else flat per face.
  void set_mesh(const IndexedMesh& mesh, bool smooth);
  // The same with the normals given (the live model keeps them).
  void set_mesh(const IndexedMesh& mesh, const std::vector<Vec3>& normals, bool smooth);
  // Re-uploads only these vertices (sorted), in runs (glBufferSubData): what one shading
  // sample moved. Returns the bytes sent.
  std::size_t update_vertices(const IndexedMesh& mesh, const std::vector<Vec3>& normals,
                              const std::vector<std::uint32_t>& ids);
  bool has_mesh() const { return index_count_ > 0; }
  std::size_t gpu_bytes() const { return gpu_bytes_; }

  void begin_frame(int fb_w, int fb_h, Color clear);
  void draw_mesh(const Rect& viewport, const Camera& camera, Material material, bool wireframe);
  // The pad: the brightness canvas (1 white) as a texture, fitted into `area`.
  void set_canvas(const Image& brightness);
  void draw_canvas(const Rect& area, int canvas_w, int canvas_h);
  // Polylines in pad pixels (mapped like the canvas into `area`).
  void draw_lines(const Rect& area, int canvas_w, int canvas_h, const std::vector<std::vector<float>>& strips,
                  float width_px, Color color);
  void fill_rect(const Rect& r, Color c);
  void text(int x, int y, const std::string& s, Color c, float scale = 2.0f);

  // The framebuffer as RGBA rows from the top.
  std::vector<std::uint8_t> read_pixels(int w, int h) const;

 private:
  void quads_2d(const std::vector<float>& xy, Color c, unsigned mode);
  unsigned mesh_prog_ = 0, flat_prog_ = 0, tex_prog_ = 0;
  unsigned vao_ = 0, vbo_ = 0, ibo_ = 0;
  unsigned vao2d_ = 0, vbo2d_ = 0;
  unsigned canvas_tex_ = 0;
  int fb_w_ = 0, fb_h_ = 0;
  std::size_t index_count_ = 0, gpu_bytes_ = 0;
  bool smooth_ = true;
  Bounds bounds_;
};

// Offscreen target for headless renders: a framebuffer object of w×h.
class Offscreen {
 public:
  Offscreen(int w, int h);
  ~Offscreen();
  Offscreen(const Offscreen&) = delete;
  Offscreen& operator=(const Offscreen&) = delete;

 private:
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
};

// Writes RGBA rows (top first) as a PNG; throws std::runtime_error.
void write_png(const std::string& path, int w, int h, const std::vector<std::uint8_t>& rgba);

}  // namespace sketch::viewer
