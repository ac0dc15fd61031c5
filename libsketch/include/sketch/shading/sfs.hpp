// Shape from shading by Tsai & Shah (1994), the linear approximation as distributed with
// the Zhang–Tsai–Cryer–Shah survey (docs/sfs.md has the equations).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sketch/image.hpp"
#include "sketch/model_errors.hpp"

namespace sketch {

enum class Precision { f32, f64 };

struct Light {
  double x = 0, y = 0, z = 1;  // direction toward the light; z > 0
  bool operator==(const Light&) const = default;
};

struct SfsParams {
  Light light;
  int iterations = 2;
  // float64 is the default: in float32, 1 − K·df rounds to exactly 0 after the first
  // sweep wherever |df| is not small (any oblique light), S freezes at 0 and Z never
  // moves again; float64 keeps moving. float32 is offered for speed.
  Precision precision = Precision::f64;
  double wn = 1e-8;  // the reference's noise variance W_n
  bool operator==(const SfsParams&) const = default;
};

// Depth Z (Z⁰ = 0) after `iterations` Jacobi sweeps over brightness E ∈ [0,1].
// Row i is the image row from the top, column j from the left; p = Z(i,j) − Z(i,j−1),
// q = Z(i,j) − Z(i−1,j), and p = q = 0 on row 0 and column 0. A frontal light
// (x = y = 0) is nudged to x = y = 0.01 as in the reference, or nothing would move.
Image tsai_shah(const Image& brightness, const SfsParams& params);

// The same, keeping its buffers between calls: a 1024×768 solve touches ~30 MB, and on
// a machine where first-touch page faults are expensive, reusing them is most of the
// speed (live preview, the height field's two solves).
class SfsSolver {
 public:
  const Image& solve(const Image& brightness, const SfsParams& params);
  // After `brightness` changed only inside columns [x0, x1] × rows [y0, y1] since the last
  // solve (or solve_window) with the same size and parameters: the same depth a full solve
  // would give, recomputed only where it can differ. Each Jacobi sweep reads a pixel's
  // left and upper neighbours, so after N sweeps a change reaches N − 1 pixels right and
  // down; the window is computed from Z⁰ on the region N pixels left and up of it, which
  // the sweeps shrink to the window. Returns the updated depth; `rewritten` gets the
  // rectangle of it that was recomputed (inclusive, clipped to the image).
  struct Rect {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  };
  const Image& solve_window(const Image& brightness, const SfsParams& params, Rect changed, Rect* rewritten = nullptr);
  // The depth a solve gave for some brightness with these parameters (blank paper's, from
  // blank_depth): solve_window continues from it as if this solver had computed it (it
  // needs the last depth only; the sweeps' buffers are scratch).
  void continue_from(const Image& depth, const SfsParams& params);

 private:
  template <class T>
  void window(const Image& E, int iterations, Rect target);
  SfsParams last_{};
  bool solved_ = false;
  std::vector<double> z0_, z1_, s0_, s1_;
  std::vector<float> fz0_, fz1_, fs0_, fs1_;
  Image out_;
};

}  // namespace sketch
