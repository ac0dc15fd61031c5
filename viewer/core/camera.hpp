// The 3D view's camera: orbit (yaw/pitch around a target), zoom and pan, named views,
// and the matrices — plain math, tested without a window.
#pragma once

#include <array>

#include "sketch/indexed_mesh.hpp"

namespace sketch::viewer {

using Mat4 = std::array<float, 16>;  // column-major, as OpenGL takes it

Mat4 multiply(const Mat4& a, const Mat4& b);
Mat4 look_at(const Vec3& eye, const Vec3& target, const Vec3& up);
Mat4 orthographic(double l, double r, double b, double t, double n, double f);
Mat4 perspective(double fovy_rad, double aspect, double n, double f);
// Applies a matrix to a point (w-divided).
Vec3 transform(const Mat4& m, const Vec3& p);

enum class View { front, side, iso };

struct Bounds {
  Vec3 lo{0, 0, 0}, hi{1, 1, 1};
  Vec3 center() const { return 0.5 * (lo + hi); }
  double radius() const { return 0.5 * (hi - lo).norm(); }
};

class Camera {
 public:
  // Frames `bounds` (the model) in a named view. Front and side views are orthographic
  // with `px_per_unit` so that pixels measure the model (front: the canvas maps onto the
  // viewport as on the sketch pad).
  // `margin` scales the framed extent (1: the bounds exactly fill the viewport's height
  // or, in front view, its width if that is tighter).
  void frame(const Bounds& bounds, View view, double margin = 1.1);
  void orbit(double dyaw_rad, double dpitch_rad);  // pitch is clamped short of the poles
  void zoom(double factor);                        // > 1 closer
  void pan(double dx_px, double dy_px, int viewport_h);
  void reset() { frame(bounds_, view_, margin_); }

  Mat4 view_matrix() const;
  Mat4 projection(int viewport_w, int viewport_h) const;
  Vec3 eye() const;
  double yaw() const { return yaw_; }
  double pitch() const { return pitch_; }
  double distance() const { return distance_; }
  bool orthographic_view() const { return ortho_; }

 private:
  Bounds bounds_;
  View view_ = View::iso;
  Vec3 target_{0, 0, 0};
  double yaw_ = 0, pitch_ = 0, distance_ = 1, half_height_ = 1, margin_ = 1.1;
  bool ortho_ = true;
};

}  // namespace sketch::viewer
