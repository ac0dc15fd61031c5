// `sketch mesh SESSION -o OUT`: a session → its model → a mesh file, with one summary line.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "sketch/image.hpp"
#include "sketch/cli/model_options.hpp"
#include "sketch/export.hpp"
#include "sketch/print.hpp"
#include "sketch/trimesh.hpp"

namespace sketch::tools {

namespace {

struct MeshOptions {
  std::string session, output, heightfield;
  std::size_t max_triangles = 0, max_bytes = 0;
  bool quantize = false, texture = false, no_normal_map = false;
  std::string units = "px";  // px, or mm: the size it was drawn at on the tablet
  double size_mm = 0;        // mm: the longest side, when not 0
  bool print = false;        // a flat back to stand on, millimetres, the walls checked
  double min_wall_mm = 1.2, base_mm = 2;
  cli::ModelOptions model;
};

int run_mesh(const MeshOptions& o) {
  auto t0 = Clock::now();
  const ModelParams params = cli::model_params(o.model);
  const auto format = mesh_format_of(o.output);
  if (!format) throw MeshIOError(fmt::format("{}: the output must end in one of {}", o.output, mesh_format_list()));

  Session session = read_session_file(o.session);
  const double read_ms = ms_since(t0);
  Model model = build_model(session, params);

  // For sharing: fewer triangles (the rim kept), or a file size.
  t0 = Clock::now();
  ExportOptions eo;
  eo.quantize = o.quantize;
  eo.canvas_width = params.canvas.width, eo.canvas_height = params.canvas.height;
  if (o.texture && !model.canvas.pixels.empty()) eo.canvas_texture = &model.canvas;
  eo.extras = {{"generator", "sketch mesh"}, {"session", o.session}, {"parameters", cli::describe(o.model)},
               {"drawing", model.interpretation}};
  const std::size_t built = model.mesh.triangles.size();
  // A smaller mesh keeps the built one's relief in normal maps (glTF, unless
  // --no-normal-map): the built mesh, `full`, is what they are baked from.
  eo.normal_maps = !o.no_normal_map;
  IndexedMesh full;
  if (o.max_triangles || o.max_bytes) {
    full = std::move(model.mesh);
    model.mesh = o.max_bytes ? fit_model_to_bytes(session, params, full, *format, o.max_bytes, eo) : full;
    if (o.max_triangles && model.mesh.triangles.size() > o.max_triangles) model.mesh = simplify(model.mesh, o.max_triangles);
    if (!o.max_bytes && eo.normal_maps) eo.detail = &full;  // with a budget, fit_model_to_bytes chose
  }
  const double simplify_ms = ms_since(t0);

  // True size: the drawing as large as it was drawn on the tablet (the session's device
  // record gives its active area in mm, and the canvas mapping how many pixels a mm is),
  // or its longest side `--size-mm`; glTF then says millimetres.
  std::string size_note;
  double mm_per_px = 0;  // once the model is in mm
  if (o.units == "mm" || o.size_mm > 0 || o.print) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const Vec3& v : model.mesh.vertices)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    double mm = 0;
    if (o.size_mm > 0) {
      const double longest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
      mm = longest > 0 ? o.size_mm / longest : 1;
      size_note = fmt::format(", longest side {:g} mm as asked", o.size_mm);
    } else if (auto drawn = drawn_mm_per_pixel(session, params.canvas)) {
      mm = *drawn;
      size_note = fmt::format(", as drawn ({:.4f} mm a pixel, from the tablet's area)", mm);
    } else {
      mm = eo.metres_per_unit * 1000;
      size_note = fmt::format(", at {:g} mm a pixel: the session has no tablet size (drawn with the mouse?)", mm);
    }
    for (Vec3& v : model.mesh.vertices) v *= mm;
    for (Vec3& v : full.vertices) v *= mm;
    eo.metres_per_unit = 0.001, eo.units_per_pixel = mm;
    mm_per_px = mm;
    size_note = fmt::format("; {:.1f} × {:.1f} × {:.1f} mm", (hi[0] - lo[0]) * mm, (hi[1] - lo[1]) * mm,
                            (hi[2] - lo[2]) * mm) + size_note;
  }

  // For a printer: the back flattened onto a plinth (it stands on it), the outline's
  // narrowest places against the nozzle's least wall.
  std::optional<WallCheck> walls;
  if (o.print) {
    model.mesh = flatten_for_print(model.mesh, o.base_mm);
    walls = check_walls(model.mesh, mm_per_px, params.canvas, o.min_wall_mm);
    double top = 0;
    for (const Vec3& v : model.mesh.vertices) top = std::max(top, v[2]);
    size_note += fmt::format("; for printing: {:.1f} mm high on a {:g} mm base, {}", top + o.base_mm, o.base_mm, walls->describe());
  }

  t0 = Clock::now();
  if (auto dir = std::filesystem::path(o.output).parent_path(); !dir.empty()) std::filesystem::create_directories(dir);
  export_mesh(model.mesh, o.output, eo);
  const double write_ms = ms_since(t0);

  if (!o.heightfield.empty()) {
    if (model.height_field.pixels.empty()) model.height_field = Image(params.canvas.width, params.canvas.height, 0.0f);
    write_pfm(o.heightfield, model.height_field);
  }
  const MeshReport r = analyze(model.mesh);
  std::string stages = fmt::format("read {:.1f}", read_ms);
  for (const auto& s : model.timings) stages += fmt::format(", {} {:.1f}", s.stage, s.ms);
  if (o.max_triangles || o.max_bytes) stages += fmt::format(", simplify {:.1f} (from {} faces)", simplify_ms, built);
  stages += fmt::format(", write {:.1f}", write_ms);
  const std::string shading =
      model.shading_strokes == 0
          ? std::string()
          : fmt::format(", {} shading strokes moved {} vertices up to {:.2f} px", model.shading_strokes,
                        model.shading.moved, model.shading.max_displacement);
  fmt::print("{}: {} vertices, {} faces, {} (euler {}, {} part{}), min angle {:.1f} deg, {} method{}{}; ms: {}\n",
             o.output, r.vertices, r.triangles, r.closed_manifold() ? "closed manifold" : "NOT closed", r.euler,
             r.components, r.components == 1 ? "" : "s", r.min_angle_deg,
             model.method_used == InflateMethod::sweep ? "sweep" : "general", shading, size_note, stages);
  // What each silhouette stroke became (docs/mesh.md, "Drawings").
  fmt::print("drawing: {}\n", model.interpretation);
  for (const auto& st : model.strokes)
    if (!st.note.empty() || st.role != StrokeRole::outline)
      fmt::print("  stroke {}: {}{}{}\n", st.stroke, to_string(st.role), st.note.empty() ? "" : " — ", st.note);
  if (walls && !walls->ok) fmt::print(stderr, "sketch mesh: too thin to print: {}\n", walls->describe());
  return !r.closed_manifold() ? 3 : walls && !walls->ok ? 4 : 0;
}

}  // namespace

Command add_mesh(CLI::App& app) {
  auto o = std::make_shared<MeshOptions>();
  auto* cmd = app.add_subcommand("mesh", "Inflate a session's silhouette into a closed mesh");
  cmd->add_option("session", o->session, "Session file (JSON Lines)")->required();
  cmd->add_option("-o,--output", o->output, "Output mesh: .obj, .ply, .stl, .off, .glb or .gltf")->required();
  cli::add_model_options(*cmd, o->model);
  cmd->add_option("--max-triangles", o->max_triangles, "Simplify to at most this many triangles (the rim kept)");
  cmd->add_option("--max-bytes", o->max_bytes, "Simplify until the file is at most this many bytes");
  cmd->add_flag("--quantize", o->quantize, "glTF/GLB: 16-bit positions, 8-bit normals (KHR_mesh_quantization)");
  cmd->add_flag("--texture", o->texture, "glTF/GLB: the ink canvas as the base colour texture");
  cmd->add_flag("--no-normal-map", o->no_normal_map,
                "glTF/GLB: a simplified model without the normal maps that carry the full model's relief");
  cmd->add_option("--heightfield", o->heightfield, "Also write the height field as PFM");
  cmd->add_option("--units", o->units, "px (the canvas's pixels), or mm: the size it was drawn at on the tablet")
      ->check(CLI::IsMember({"px", "mm"}))
      ->capture_default_str();
  cmd->add_option("--size-mm", o->size_mm, "In mm, with the longest side this long")->check(CLI::PositiveNumber);
  cmd->add_flag("--print", o->print,
                "For a 3D printer (.stl, .3mf): in mm (as drawn, or --size-mm), the back flattened onto a base, the walls "
                "checked (exit 4 when too thin)");
  cmd->add_option("--min-wall", o->min_wall_mm, "--print: the thinnest wall the printer makes, mm")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--base", o->base_mm, "--print: the base's thickness, mm")->check(CLI::PositiveNumber)->capture_default_str();
  return {cmd, [o] { return run_mesh(*o); }};
}

}  // namespace sketch::tools
