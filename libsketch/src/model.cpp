#include "sketch/model.hpp"

#include <chrono>

namespace sketch {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Model build_model(const Session& session, const ModelParams& params) {
  Model model;
  auto t0 = std::chrono::steady_clock::now();
  Silhouette sil = extract_silhouette(session, params.canvas, params.irc_px);
  model.silhouette = sil.report;
  model.timings.push_back({"silhouette", ms_since(t0)});

  t0 = std::chrono::steady_clock::now();
  model.axis = choose_sweep_axis(sil.loops);
  model.mesh = inflate_sweep(sil.loops, model.axis, params.inflate);
  model.timings.push_back({"inflate", ms_since(t0)});
  return model;
}

}  // namespace sketch
