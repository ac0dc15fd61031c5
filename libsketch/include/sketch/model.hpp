// The whole modelling pipeline of the thesis (Fig. 3.1/3.2): session → silhouette →
// inflated mesh (→ shading → height field → perturbed mesh).
#pragma once

#include <functional>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "sketch/export.hpp"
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

// auto: the general method for every drawing (smooth whatever the input device, the same
// whichever way the drawing is turned, every kind of part); the thesis's sweep by name,
// for the separate closed outlines it can mesh.
enum class InflateMethod { automatic, sweep, general };

struct ModelParams {
  InflateMethod method = InflateMethod::automatic;
  CanvasSize canvas;
  SilhouetteOptions silhouette;  // how the strokes are read: IRC, inner outlines, the preview's last stroke
  InflateParams inflate;
  ShadingParams shading;
};

struct StageTime {
  std::string stage;
  double ms = 0;
};

struct Model {
  IndexedMesh mesh;
  std::vector<double> vertex_u;  // the general method's, per vertex (reheight); empty for the sweep's
  SweepAxis axis = SweepAxis::x;
  InflateMethod method_used = InflateMethod::sweep;
  SilhouetteReport silhouette;
  std::vector<Polygon> loops;  // the silhouette loops, mesh frame
  std::vector<DrawingPart> parts;      // what the strokes made (silhouette.hpp)
  std::vector<GrooveLine> grooves;
  std::vector<StrokeMeaning> strokes;  // what each silhouette stroke became
  std::string interpretation;          // describe(): one line
  // Shading (empty images when the session has no shading strokes or shading is off).
  std::size_t shading_strokes = 0;
  Image canvas;        // brightness, 1 = white paper
  Image height_field;  // h ∈ [0,1]
  ApplyReport shading;
  std::vector<StageTime> timings;
};

// Throws ModelError when the session cannot be modelled. `on_silhouette`, when given, is
// called once the silhouette is known and before it is inflated (the live model starts
// what depends only on the outline beside the inflation). Once `stop` is requested the
// build ends at its next look (after the silhouette, in the inflation's solve, before the
// mesh and the shading) with ModelCancelled: the viewer's preview of an outline, when the
// pen lifts and the full model is built instead.
Model build_model(const Session& session, const ModelParams& params,
                  const std::function<void(const Silhouette&)>& on_silhouette = {}, std::stop_token stop = {});

// Why the sweep method cannot model this silhouette (parts other than separate closed
// outlines, loops that overlap, or what sweep_refusal says), or nullopt.
std::optional<std::string> sweep_refusal(const Silhouette& silhouette, SweepAxis axis, const InflateParams& params);

// The model's mesh as a file in `format` of at most `max_bytes`: fit_to_bytes's
// simplification, and when no closed simplification of it fits, the drawing built again on
// coarser grids (SLS and TEC doubled each time, up to 32 px) and simplified, its relief
// still the full model's in the normal maps (glTF). `options` comes back as the result must
// be written with (its detail is &mesh when maps are wanted): `mesh` is the model's, built
// with `params`, and must outlive the options. Throws MeshIOError
// naming the smallest file there is when no closed mesh fits.
IndexedMesh fit_model_to_bytes(const Session& session, const ModelParams& params, const IndexedMesh& mesh, MeshFormat format,
                               std::size_t max_bytes, ExportOptions& options);

}  // namespace sketch
