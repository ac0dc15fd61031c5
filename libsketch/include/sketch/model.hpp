// The whole modelling pipeline of the thesis (Fig. 3.1/3.2): session → silhouette →
// inflated mesh (→ shading → height field → perturbed mesh).
#pragma once

#include <string>
#include <vector>

#include "sketch/indexed_mesh.hpp"
#include "sketch/inflate.hpp"
#include "sketch/silhouette.hpp"

namespace sketch {

struct ModelParams {
  CanvasSize canvas;
  double irc_px = 10.0;  // Input Point Resampling Constant (§3.2.1)
  InflateParams inflate;
};

struct StageTime {
  std::string stage;
  double ms = 0;
};

struct Model {
  IndexedMesh mesh;
  SweepAxis axis = SweepAxis::x;
  SilhouetteReport silhouette;
  std::vector<StageTime> timings;
};

// Throws ModelError when the session cannot be modelled.
Model build_model(const Session& session, const ModelParams& params);

}  // namespace sketch
