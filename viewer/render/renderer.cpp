#include "render/renderer.hpp"

#include <epoxy/gl.h>
#include <stb_easy_font.h>
#include <stb_image_write.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sketch/shading/heightfield.hpp"

namespace sketch::viewer {

Material parse_material(const std::string& n) {
  if (n == "clay") return Material::clay;
  if (n == "gray") return Material::gray;
  if (n == "wood") return Material::wood;
  if (n == "normals") return Material::normals;
  throw std::invalid_argument("material must be clay, gray, wood or normals");
}

namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
uniform mat4 view;
uniform mat4 proj;
out vec3 v_n;
out vec3 v_pos;
out vec3 v_world;
void main() {
  vec4 p = view * vec4(pos, 1.0);
  v_pos = p.xyz;
  v_n = mat3(view) * nrm;
  v_world = pos;
  gl_Position = proj * p;
}
)";

// Lighting: one key light and a hemispheric fill; materials: "clay" is a procedural
// matcap (colour from the view-space normal, as a matcap texture would give), "wood" a
// procedural ring texture in model space (the thesis's textured figures), "normals"
// shows the normals. Flat shading takes the face normal from screen-space derivatives.
const char* kMeshFs = R"(#version 330 core
in vec3 v_n;
in vec3 v_pos;
in vec3 v_world;
uniform int material;
uniform int flat_shading;
uniform vec4 override_color;
uniform vec3 model_center;
out vec4 color;
float hash(vec2 p) { return fract(sin(dot(p, vec2(127.1, 311.7))) * 43758.5453); }
float noise(vec2 p) {
  vec2 i = floor(p), f = fract(p);
  vec2 u = f * f * (3.0 - 2.0 * f);
  return mix(mix(hash(i), hash(i + vec2(1, 0)), u.x), mix(hash(i + vec2(0, 1)), hash(i + vec2(1, 1)), u.x), u.y);
}
void main() {
  if (override_color.a > 0.0) { color = override_color; return; }
  vec3 n = flat_shading != 0 ? normalize(cross(dFdx(v_pos), dFdy(v_pos))) : normalize(v_n);
  if (dot(n, -v_pos) < 0.0) n = -n;
  vec3 l = normalize(vec3(0.45, 0.65, 0.9));
  vec3 v = normalize(-v_pos);
  vec3 h = normalize(l + v);
  float diff = max(dot(n, l), 0.0);
  float spec = pow(max(dot(n, h), 0.0), 40.0);
  float hemi = 0.5 + 0.5 * n.y;
  vec3 base;
  if (material == 0) {
    vec2 uv = n.xy * 0.5 + 0.5;
    base = mix(vec3(0.42, 0.28, 0.22), vec3(0.96, 0.82, 0.70), clamp(uv.y * 0.7 + diff * 0.5, 0.0, 1.0));
    base += vec3(0.25) * pow(max(n.z, 0.0), 12.0) * 0.3;
    color = vec4(base * (0.55 + 0.45 * diff) + vec3(0.12) * spec, 1.0);
    return;
  } else if (material == 2) {
    vec2 q = (v_world.xy - model_center.xy) * vec2(0.045, 0.09);
    float rings = fract(length(q) * 3.0 + 0.6 * noise(q * 4.0));
    base = mix(vec3(0.45, 0.27, 0.13), vec3(0.78, 0.55, 0.32), smoothstep(0.2, 0.8, rings));
  } else if (material == 3) {
    color = vec4(n * 0.5 + 0.5, 1.0);
    return;
  } else {
    base = vec3(0.72);
  }
  vec3 lit = base * (0.25 + 0.25 * hemi + 0.6 * diff) + vec3(0.18) * spec;
  color = vec4(lit, 1.0);
}
)";

const char* k2dVs = R"(#version 330 core
layout(location = 0) in vec2 xy;
layout(location = 1) in vec2 uv_in;
uniform vec2 fb;
out vec2 uv;
void main() {
  uv = uv_in;
  gl_Position = vec4(xy.x / fb.x * 2.0 - 1.0, 1.0 - xy.y / fb.y * 2.0, 0.0, 1.0);
}
)";
const char* kFlatFs = R"(#version 330 core
uniform vec4 tint;
out vec4 color;
void main() { color = tint; }
)";
const char* kTexFs = R"(#version 330 core
in vec2 uv;
uniform sampler2D canvas;
out vec4 color;
void main() {
  float b = texture(canvas, uv).r;          // brightness: 1 white paper
  color = vec4(mix(vec3(0.16, 0.15, 0.22), vec3(1.0, 0.99, 0.96), b), 1.0);
}
)";

GLuint compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader: ") + log);
  }
  return s;
}

GLuint program(const char* vs, const char* fs) {
  GLuint p = glCreateProgram();
  GLuint a = compile(GL_VERTEX_SHADER, vs), b = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, a);
  glAttachShader(p, b);
  glLinkProgram(p);
  glDeleteShader(a);
  glDeleteShader(b);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("shader program does not link");
  return p;
}

}  // namespace

Renderer::Renderer() {
  if (epoxy_gl_version() < 33) throw std::runtime_error("OpenGL 3.3 core is required");
  mesh_prog_ = program(kMeshVs, kMeshFs);
  flat_prog_ = program(k2dVs, kFlatFs);
  tex_prog_ = program(k2dVs, kTexFs);
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glGenBuffers(1, &ibo_);
  glGenVertexArrays(1, &vao2d_);
  glGenBuffers(1, &vbo2d_);
  glGenTextures(1, &canvas_tex_);
}

Renderer::~Renderer() {
  glDeleteTextures(1, &canvas_tex_);
  glDeleteBuffers(1, &vbo2d_);
  glDeleteVertexArrays(1, &vao2d_);
  glDeleteBuffers(1, &ibo_);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(tex_prog_);
  glDeleteProgram(flat_prog_);
  glDeleteProgram(mesh_prog_);
}

void Renderer::set_mesh(const IndexedMesh& mesh, bool smooth) { set_mesh(mesh, vertex_normals(mesh), smooth); }

std::size_t Renderer::update_vertices(const IndexedMesh& mesh, const std::vector<Vec3>& normals,
                                      const std::vector<std::uint32_t>& ids) {
  if (ids.empty() || !index_count_) return 0;
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  std::vector<float> run;
  std::size_t sent = 0;
  for (std::size_t k = 0; k < ids.size();) {
    // A run of ids with gaps of at most 8 vertices goes in one call (the gap re-sent).
    std::size_t e = k;
    while (e + 1 < ids.size() && ids[e + 1] - ids[e] <= 8) ++e;
    const std::uint32_t first = ids[k], last = ids[e];
    run.clear();
    for (std::uint32_t i = first; i <= last; ++i) {
      const Vec3& p = mesh.vertices[i];
      const Vec3& n = normals[i];
      run.insert(run.end(), {float(p[0]), float(p[1]), float(p[2]), float(n[0]), float(n[1]), float(n[2])});
    }
    glBufferSubData(GL_ARRAY_BUFFER, GLintptr(std::size_t(first) * 6 * sizeof(float)), GLsizeiptr(run.size() * sizeof(float)),
                    run.data());
    sent += run.size() * sizeof(float);
    k = e + 1;
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return sent;
}

void Renderer::set_mesh(const IndexedMesh& mesh, const std::vector<Vec3>& normals, bool smooth) {
  smooth_ = smooth;  // flat shading uses screen-space derivatives (no per-face upload)
  std::vector<float> v;
  v.reserve(mesh.vertices.size() * 6);
  bounds_ = Bounds{};
  if (!mesh.vertices.empty()) bounds_.lo = bounds_.hi = mesh.vertices[0];
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    for (int k = 0; k < 3; ++k) {
      bounds_.lo[k] = std::min(bounds_.lo[k], p[k]);
      bounds_.hi[k] = std::max(bounds_.hi[k], p[k]);
    }
    v.insert(v.end(), {float(p[0]), float(p[1]), float(p[2]), float(normals[i][0]), float(normals[i][1]),
                       float(normals[i][2])});
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.triangles.size() * sizeof(Triangle)), mesh.triangles.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  index_count_ = mesh.triangles.size() * 3;
  gpu_bytes_ = v.size() * sizeof(float) + mesh.triangles.size() * sizeof(Triangle);
}

void Renderer::begin_frame(int w, int h, Color c) {
  fb_w_ = w, fb_h_ = h;
  glViewport(0, 0, w, h);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(c.r, c.g, c.b, c.a);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Renderer::draw_mesh(const Rect& vp, const Camera& cam, Material material, bool wireframe) {
  if (!index_count_) return;
  glViewport(vp.x, fb_h_ - vp.y - vp.h, vp.w, vp.h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, fb_h_ - vp.y - vp.h, vp.w, vp.h);
  glEnable(GL_DEPTH_TEST);
  glUseProgram(mesh_prog_);
  const Mat4 view = cam.view_matrix(), proj = cam.projection(vp.w, vp.h);
  glUniformMatrix4fv(glGetUniformLocation(mesh_prog_, "view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(mesh_prog_, "proj"), 1, GL_FALSE, proj.data());
  glUniform1i(glGetUniformLocation(mesh_prog_, "material"), static_cast<int>(material));
  glUniform1i(glGetUniformLocation(mesh_prog_, "flat_shading"), smooth_ ? 0 : 1);
  const Vec3 c = bounds_.center();
  glUniform3f(glGetUniformLocation(mesh_prog_, "model_center"), float(c[0]), float(c[1]), float(c[2]));
  glUniform4f(glGetUniformLocation(mesh_prog_, "override_color"), 0, 0, 0, 0);
  glBindVertexArray(vao_);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1, 1);
  glDrawElements(GL_TRIANGLES, GLsizei(index_count_), GL_UNSIGNED_INT, nullptr);
  glDisable(GL_POLYGON_OFFSET_FILL);
  if (wireframe) {
    glUniform4f(glGetUniformLocation(mesh_prog_, "override_color"), 0.08f, 0.10f, 0.16f, 1.0f);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glDrawElements(GL_TRIANGLES, GLsizei(index_count_), GL_UNSIGNED_INT, nullptr);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  }
  glBindVertexArray(0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, fb_w_, fb_h_);
}

void Renderer::set_canvas(const Image& b) {
  std::vector<std::uint8_t> px(b.pixels.size());
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>(std::lround(b.pixels[i] * 255.0f));
  glBindTexture(GL_TEXTURE_2D, canvas_tex_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, b.width, b.height, 0, GL_RED, GL_UNSIGNED_BYTE, px.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

namespace {
// The canvas fitted into `area` with its aspect kept: scale and offset.
void fit(const Rect& area, int cw, int ch, double& s, double& ox, double& oy) {
  s = std::min(double(area.w) / cw, double(area.h) / ch);
  ox = area.x + 0.5 * (area.w - cw * s);
  oy = area.y + 0.5 * (area.h - ch * s);
}
}  // namespace

void Renderer::draw_canvas(const Rect& area, int cw, int ch) {
  double s, ox, oy;
  fit(area, cw, ch, s, ox, oy);
  const float x0 = float(ox), y0 = float(oy), x1 = float(ox + cw * s), y1 = float(oy + ch * s);
  const float v[] = {x0, y0, 0, 0, x1, y0, 1, 0, x1, y1, 1, 1, x0, y0, 0, 0, x1, y1, 1, 1, x0, y1, 0, 1};
  glUseProgram(tex_prog_);
  glUniform2f(glGetUniformLocation(tex_prog_, "fb"), float(fb_w_), float(fb_h_));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, canvas_tex_);
  glUniform1i(glGetUniformLocation(tex_prog_, "canvas"), 0);
  glBindVertexArray(vao2d_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo2d_);
  glBufferData(GL_ARRAY_BUFFER, sizeof v, v, GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), reinterpret_cast<void*>(2 * sizeof(float)));
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glBindVertexArray(0);
}

void Renderer::quads_2d(const std::vector<float>& xy, Color c, unsigned mode) {
  if (xy.empty()) return;
  glUseProgram(flat_prog_);
  glUniform2f(glGetUniformLocation(flat_prog_, "fb"), float(fb_w_), float(fb_h_));
  glUniform4f(glGetUniformLocation(flat_prog_, "tint"), c.r, c.g, c.b, c.a);
  glBindVertexArray(vao2d_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo2d_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(xy.size() * sizeof(float)), xy.data(), GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glDisableVertexAttribArray(1);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDrawArrays(mode, 0, GLsizei(xy.size() / 2));
  glDisable(GL_BLEND);
  glBindVertexArray(0);
}

void Renderer::draw_lines(const Rect& area, int cw, int ch, const std::vector<std::vector<float>>& strips, float width,
                          Color color) {
  double s, ox, oy;
  fit(area, cw, ch, s, ox, oy);
  // Each segment as a quad of the given width (core profile has no wide lines).
  std::vector<float> tri;
  const float hw = 0.5f * std::max(1.0f, width * float(s));
  for (const auto& strip : strips) {
    for (std::size_t i = 0; i + 3 < strip.size(); i += 2) {
      const float ax = float(ox + strip[i] * s), ay = float(oy + strip[i + 1] * s);
      const float bx = float(ox + strip[i + 2] * s), by = float(oy + strip[i + 3] * s);
      float dx = bx - ax, dy = by - ay;
      const float len = std::sqrt(dx * dx + dy * dy);
      if (len < 1e-4f) continue;
      dx = dx / len * hw, dy = dy / len * hw;
      const float q[] = {ax - dy, ay + dx, ax + dy, ay - dx, bx + dy, by - dx,
                         ax - dy, ay + dx, bx + dy, by - dx, bx - dy, by + dx};
      tri.insert(tri.end(), q, q + 12);
    }
  }
  quads_2d(tri, color, GL_TRIANGLES);
}

void Renderer::fill_rect(const Rect& r, Color c) {
  const float x0 = float(r.x), y0 = float(r.y), x1 = float(r.x + r.w), y1 = float(r.y + r.h);
  quads_2d({x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1}, c, GL_TRIANGLES);
}

void Renderer::text(int x, int y, const std::string& s, Color c, float scale) {
  static char buf[60000];
  const int quads = stb_easy_font_print(0, 0, const_cast<char*>(s.c_str()), nullptr, buf, sizeof buf);
  std::vector<float> tri;
  tri.reserve(std::size_t(quads) * 12);
  for (int q = 0; q < quads; ++q) {
    float px[4], py[4];
    for (int k = 0; k < 4; ++k) {
      float* v = reinterpret_cast<float*>(buf + (q * 4 + k) * 16);
      px[k] = x + v[0] * scale, py[k] = y + v[1] * scale;
    }
    const float t[] = {px[0], py[0], px[1], py[1], px[2], py[2], px[0], py[0], px[2], py[2], px[3], py[3]};
    tri.insert(tri.end(), t, t + 12);
  }
  quads_2d(tri, c, GL_TRIANGLES);
}

std::vector<std::uint8_t> Renderer::read_pixels(int w, int h) const {
  std::vector<std::uint8_t> px(std::size_t(w) * h * 4), flipped(px.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  for (int y = 0; y < h; ++y)
    std::copy_n(&px[std::size_t(h - 1 - y) * w * 4], std::size_t(w) * 4, &flipped[std::size_t(y) * w * 4]);
  return flipped;
}

Offscreen::Offscreen(int w, int h) {
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("offscreen framebuffer incomplete");
}

Offscreen::~Offscreen() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteRenderbuffers(1, &depth_);
  glDeleteRenderbuffers(1, &color_);
  glDeleteFramebuffers(1, &fbo_);
}

void write_png(const std::string& path, int w, int h, const std::vector<std::uint8_t>& rgba) {
  if (!stbi_write_png(path.c_str(), w, h, 4, rgba.data(), w * 4))
    throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace sketch::viewer
