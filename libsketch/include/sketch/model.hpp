// The whole modelling pipeline of the thesis (Fig. 3.1/3.2): session → silhouette →
// inflated mesh (→ shading → height field → perturbed mesh).
#pragma once

#include <string>
#include <vector>

#include "sketch/image.hpp"
#include "sketch/indexed_mesh.hpp"
#include "sketch/inflate.hpp"
#include "sketch/shading/canvas.hpp"
#include "sketch/shading/heightfield.hpp"
#include "sketch/shading/sfs.hpp"
#include "sketch/silhouette.hpp"

namespace sketch {

struct ShadingParams {
  bool enabled = true;
  Brush brush;
  SfsParams sfs;
  ApplyParams apply;
};

// auto: the thesis's sweep for outlines it can mesh (monotone, no holes) — output
// identical to the sweep method for them — and the general method for the rest.
enum class InflateMethod { automatic, sweep, general };
InflateMethod parse_inflate_method(const std::string& name);  // auto | sweep | general

struct ModelParams {
  InflateMethod method = InflateMethod::automatic;
  CanvasSize canvas;
  double irc_px = 10.0;  // Input Point Resampling Constant (§3.2.1)
  InflateParams inflate;
  ShadingParams shading;
};

struct StageTime {
  std::string stage;
  double ms = 0;
};

struct Model {
  IndexedMesh mesh;
  SweepAxis axis = SweepAxis::x;
  InflateMethod method_used = InflateMethod::sweep;
  SilhouetteReport silhouette;
  std::vector<Polygon> loops;  // the silhouette loops, mesh frame
  // Shading (empty images when the session has no shading strokes or shading is off).
  std::size_t shading_strokes = 0;
  Image canvas;        // brightness, 1 = white paper
  Image height_field;  // h ∈ [0,1]
  ApplyReport shading;
  std::vector<StageTime> timings;
};

// Throws ModelError when the session cannot be modelled.
Model build_model(const Session& session, const ModelParams& params);

}  // namespace sketch
