#include "sketch/model.hpp"

#include <chrono>
#include <stdexcept>

namespace sketch {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

InflateMethod parse_inflate_method(const std::string& name) {
  if (name == "auto") return InflateMethod::automatic;
  if (name == "sweep") return InflateMethod::sweep;
  if (name == "general") return InflateMethod::general;
  throw std::invalid_argument("--inflate must be auto, sweep or general");
}

Model build_model(const Session& session, const ModelParams& params) {
  Model model;
  auto t0 = std::chrono::steady_clock::now();
  Silhouette sil = extract_silhouette(session, params.canvas, params.irc_px);
  model.silhouette = sil.report;
  model.timings.push_back({"silhouette", ms_since(t0)});

  t0 = std::chrono::steady_clock::now();
  model.axis = choose_sweep_axis(sil.loops);
  // auto: the sweep wherever it can mesh the outlines (its own test: every sweep line
  // crosses each loop exactly twice — a pen's wobble along a flat end does not count),
  // the general method otherwise (not monotone, a pinch, nested outlines).
  const bool use_sweep = params.method == InflateMethod::sweep ||
                         (params.method == InflateMethod::automatic &&
                          !sweep_refusal(sil.loops, model.axis, params.inflate));
  model.method_used = use_sweep ? InflateMethod::sweep : InflateMethod::general;
  model.mesh = use_sweep ? inflate_sweep(sil.loops, model.axis, params.inflate)
                         : inflate_general(sil.loops, params.inflate);
  model.timings.push_back({"inflate", ms_since(t0)});
  model.loops = std::move(sil.loops);

  if (!params.shading.enabled) return model;
  const std::vector<InkStroke> strokes = shading_strokes(session, params.canvas);
  model.shading_strokes = strokes.size();
  if (strokes.empty()) return model;

  t0 = std::chrono::steady_clock::now();
  model.canvas = shading_canvas(strokes, params.canvas, params.shading.brush);
  // Ink outside the silhouette is not part of the object: blank it before the SFS so it
  // cannot leak in through the sweeps.
  const Image mask = silhouette_mask(model.loops, params.canvas);
  for (std::size_t i = 0; i < mask.pixels.size(); ++i)
    if (mask.pixels[i] < 0.5f) model.canvas.pixels[i] = 1.0f;
  model.timings.push_back({"canvas", ms_since(t0)});

  t0 = std::chrono::steady_clock::now();
  model.height_field = height_field(model.canvas, params.shading.sfs);
  model.timings.push_back({"sfs", ms_since(t0)});

  t0 = std::chrono::steady_clock::now();
  const Image rim_distance = distance_to_outside(mask);
  model.shading = apply_height_field(model.mesh, model.height_field, rim_distance, params.canvas, params.shading.apply);
  model.timings.push_back({"apply", ms_since(t0)});
  return model;
}

}  // namespace sketch
