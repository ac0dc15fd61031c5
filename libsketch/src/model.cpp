#include "sketch/model.hpp"
#include "sketch/budget.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "proto/elapsed.hpp"
#include "internal.hpp"

namespace sketch {

std::optional<std::string> sweep_refusal(const Silhouette& sil, SweepAxis axis, const InflateParams& params) {
  std::size_t other = 0;
  for (const auto& part : sil.parts) other += part.kind != PartKind::outline;
  if (other + sil.grooves.size() > 0)
    return fmt::format(
        "the sweep method models separate closed outlines only, and this drawing has {} attached part{}, tube{}, "
        "raised part{}, hole{} or groove{}: use --inflate auto",
        other + sil.grooves.size(), other + sil.grooves.size() == 1 ? "" : "s", other + sil.grooves.size() == 1 ? "" : "s",
        other + sil.grooves.size() == 1 ? "" : "s", other + sil.grooves.size() == 1 ? "" : "s",
        other + sil.grooves.size() == 1 ? "" : "s");
  // A crossing may only separate side-by-side loops (a figure eight, thesis Fig. 4.6).
  for (const auto& part : sil.parts) {
    const auto& loops = part.region.loops;
    const std::size_t n = std::min(part.outline_loops, loops.size());
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (loops_overlap(loops[i], loops[j])) {
          // The crossing point both loops share.
          Vec2 at = loops[i].front();
          for (const Vec2& v : loops[i])
            for (const Vec2& w : loops[j])
              if (distance(v, w) < 1e-6) at = v;
          return fmt::format(
              "silhouette crosses itself at ({:.0f}, {:.0f}) (mesh frame, px) and the loops it makes overlap; the "
              "sweep models only side-by-side loops (a figure eight): use --inflate auto",
              at.x, at.y);
        }
  }
  for (std::size_t i = 0; i < sil.parts.size(); ++i)
    for (std::size_t j = i + 1; j < sil.parts.size(); ++j)
      for (std::size_t ka = 0; ka < sil.parts[i].outline_loops; ++ka)
        for (std::size_t kb = 0; kb < sil.parts[j].outline_loops; ++kb)
          if (loops_overlap(sil.parts[i].region.loops[ka], sil.parts[j].region.loops[kb]))
            return fmt::format("outlines of strokes {} and {} overlap; the sweep cannot join parts: use --inflate auto",
                               sil.parts[i].strokes.front(), sil.parts[j].strokes.front());
  return sweep_refusal(sil.loops, axis, params);
}

Model build_model(const Session& session, const ModelParams& params,
                  const std::function<void(const Silhouette&)>& on_silhouette, std::stop_token stop) {
  return build_model(session, params, on_silhouette, std::move(stop), nullptr);
}

Model build_model(const Session& session, const ModelParams& params,
                  const std::function<void(const Silhouette&)>& on_silhouette, std::stop_token stop,
                  Halves* team) {
  Model model;
  check_canvas_budget(params.canvas, params.inflate.memory_budget);  // before any image is made
  auto t0 = StageClock::now();
  Silhouette sil = extract_silhouette(session, params.canvas, params.silhouette);
  model.silhouette = sil.report;
  model.interpretation = describe(sil);
  model.timings.push_back({"silhouette", ms_since(t0)});
  if (on_silhouette) on_silhouette(sil);
  if (stop.stop_requested()) throw ModelCancelled();

  // The shading's canvas and height field: after the mesh, or before it when an adaptive
  // mesh must follow the relief they make. The field and the rim's distance are held over
  // the window the ink reaches only: on a 4K canvas most of the paper is blank.
  FieldWindow field;
  Image rim_distance;
  PixelBox rim_box;     // the canvas pixels rim_distance holds
  double rim_ms = 0;    // counted with "apply", where it was
  double shade_ms = 0;  // the shading made inside the inflation (adaptive): not the blocks'
  auto shade = [&] {
    const std::vector<InkStroke> strokes = shading_strokes(session, params.canvas);
    model.shading_strokes = strokes.size();
    if (strokes.empty()) return;
    t0 = StageClock::now();
    const CanvasSize c = params.canvas;
    model.canvas = shading_canvas(strokes, c, params.shading.brush);
    // Where the ink can be (paint_stroke's own bound of each stroke), on the canvas.
    PixelBox ink{c.width, c.height, -1, -1};
    for (const InkStroke& s : strokes) {
      const PixelBox b = stroke_pixels(s, params.shading.brush);
      if (b.x1 < b.x0) continue;
      ink = {std::min(ink.x0, b.x0), std::min(ink.y0, b.y0), std::max(ink.x1, b.x1), std::max(ink.y1, b.y1)};
    }
    ink = clipped(ink, c.width, c.height);
    // The mask over the ink and the margin the relief reads: the field reaches one pixel
    // left of and above the ink and `iterations` right of and below it, Eq. 3.4's 3×3 mean
    // one more, and the fade looks for the outline up to fade_px from there (beyond that
    // the fade is 1, however far the outline is, so a window's edge that far away changes
    // nothing).
    const double fade = params.shading.apply.fade_px;
    const int reach = fade > 0 ? static_cast<int>(std::ceil(std::min(fade, double(c.width + c.height)))) + 1 : 0;
    const int after = std::max(params.shading.sfs.iterations, 0) + 1;
    rim_box = clipped({ink.x0 - 2 - reach, ink.y0 - 2 - reach, ink.x1 + after + reach, ink.y1 + after + reach}, c.width,
                      c.height);
    const Image mask = silhouette_mask(sil.parts, c, rim_box);
    // Ink outside the silhouette is not part of the object: blank it before the SFS so it
    // cannot leak in through the sweeps.
    for (int y = ink.y0; y <= ink.y1; ++y)
      for (int x = ink.x0; x <= ink.x1; ++x)
        if (mask.at(x - rim_box.x0, y - rim_box.y0) < 0.5f) model.canvas.at(x, y) = 1.0f;
    model.timings.push_back({"canvas", ms_since(t0)});
    t0 = StageClock::now();
    field = height_field_window(model.canvas, params.shading.sfs, ink);
    model.height_field = field.whole(c);
    model.timings.push_back({"sfs", ms_since(t0)});
    t0 = StageClock::now();
    rim_distance = distance_to_outside(mask);
    rim_ms = ms_since(t0);
  };
  const bool adaptive = params.method != InflateMethod::sweep && params.inflate.adaptive_error_px > 0;

  const auto t_inflate = StageClock::now();  // (shade() moves t0)
  model.axis = choose_sweep_axis(sil.loops);
  if (params.method == InflateMethod::sweep) {
    if (auto why = sweep_refusal(sil, model.axis, params.inflate)) throw ModelError(*why);
    model.method_used = InflateMethod::sweep;
    model.mesh = inflate_sweep(sil.loops, model.axis, params.inflate);
  } else {
    model.method_used = InflateMethod::general;
    GeneralReport report;
    // An adaptive mesh follows the shading's relief: the canvas and the height field are
    // made once the solve is done (its buffers gone), before the blocks.
    SurfaceDetailSource detail;
    if (params.shading.enabled && adaptive)
      detail = [&]() -> SurfaceDetail {
        const auto t_shade = StageClock::now();
        shade();
        shade_ms = ms_since(t_shade);
        const Image& h = field.h;
        if (h.pixels.empty()) return {};
        // Where the field is not 0 (Eq. 3.4's 3×3 mean reaches a pixel further): most
        // nodes lie outside it and need no look.
        int x0 = params.canvas.width, y0 = params.canvas.height, x1 = -1, y1 = -1;
        for (int py = 0; py < h.height; ++py)
          for (int px = 0; px < h.width; ++px)
            if (h.at(px, py) > 0)
              x0 = std::min(x0, field.x0 + px), y0 = std::min(y0, field.y0 + py), x1 = std::max(x1, field.x0 + px),
              y1 = std::max(y1, field.y0 + py);
        const bool back = params.shading.apply.both_sides;
        const ImageView hv = field.view(), rv(rim_distance, rim_box.x0, rim_box.y0);
        return [&, x0, y0, x1, y1, back, hv, rv](double x, double y, double z, int side) {
          const double cx = x, cy = params.canvas.height - y;
          if ((side < 0 && !back) || cx < x0 - 1 || cx >= x1 + 2 || cy < y0 - 1 || cy >= y1 + 2) return 0.0;
          return height_offset_z(x, y, z, side, hv, rv, params.canvas, params.shading.apply);
        };
      };
    model.mesh = inflate_parts(part_shapes(sil.parts), sil.grooves, params.inflate, &report, stop, team, &detail);
    model.timings.push_back({"grid", report.grid_ms});
    model.timings.push_back({"solve", report.solve_ms});
    if (adaptive) model.timings.push_back({"blocks", report.blocks_ms - shade_ms});
    model.timings.push_back({"mesh", report.mesh_ms});
    model.vertex_u = std::move(report.vertex_u);
  }
  model.timings.push_back({"inflate", ms_since(t_inflate) - shade_ms});
  if (stop.stop_requested()) throw ModelCancelled();

  if (params.shading.enabled && !adaptive) shade();
  model.loops = std::move(sil.loops);
  model.parts = std::move(sil.parts);
  model.grooves = std::move(sil.grooves);
  model.strokes = std::move(sil.strokes);
  if (model.height_field.pixels.empty()) return model;

  t0 = StageClock::now();
  model.shading = apply_height_field(model.mesh, field.view(), ImageView(rim_distance, rim_box.x0, rim_box.y0),
                                     params.canvas, params.shading.apply);
  model.timings.push_back({"apply", rim_ms + ms_since(t0)});
  return model;
}

IndexedMesh fit_model_to_bytes(const Session& session, const ModelParams& params, const IndexedMesh& full, MeshFormat format,
                               std::size_t max_bytes, ExportOptions& o) {
  const bool maps = o.normal_maps && (format == MeshFormat::glb || format == MeshFormat::gltf);
  std::string last;
  try {
    return fit_to_bytes(full, format, max_bytes, o);
  } catch (const MeshIOError& e) {
    last = e.what();
  }
  // Coarser grids: a smaller rim band (the floor of every simplification), the relief
  // still drawn from the full model.
  ModelParams p = params;
  while (p.inflate.sls_px * 2 <= 32) {
    p.inflate.sls_px *= 2, p.inflate.tec_px = std::max(p.inflate.tec_px * 2, p.inflate.sls_px);
    Model coarse;
    try {
      coarse = build_model(session, p);
    } catch (const ModelError&) {
      break;  // too coarse for this drawing
    }
    ExportOptions co = o;
    co.detail = nullptr;
    try {
      IndexedMesh s = fit_to_bytes(coarse.mesh, format, max_bytes, co);
      // With the full model's relief rather than the coarse one's, in the largest maps
      // that keep the file in its budget; without maps it fits (fit_to_bytes said so).
      if (maps)
        for (int divisor : {std::max(1, co.normal_map_divisor), 2, 4}) {
          ExportOptions mo = co;
          mo.detail = &full, mo.normal_map_divisor = divisor;
          if (encode_mesh(s, format, mo).size() <= max_bytes) {
            o = mo;
            return s;
          }
        }
      co.detail = nullptr;
      if (encode_mesh(s, format, co).size() <= max_bytes) {
        o = co;
        return s;
      }
    } catch (const MeshIOError& e) {
      last = e.what();
    }
  }
  throw MeshIOError(last);
}

}  // namespace sketch
