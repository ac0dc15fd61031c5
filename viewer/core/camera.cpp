#include "core/camera.hpp"

#include <algorithm>
#include <cmath>

namespace sketch::viewer {

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = s;
    }
  return r;
}

Mat4 look_at(const Vec3& eye, const Vec3& target, const Vec3& up) {
  Vec3 f = (target - eye).normalized();
  Vec3 s = OpenMesh::cross(f, up).normalized();
  Vec3 u = OpenMesh::cross(s, f);
  Mat4 m{};
  m[0] = float(s[0]), m[4] = float(s[1]), m[8] = float(s[2]);
  m[1] = float(u[0]), m[5] = float(u[1]), m[9] = float(u[2]);
  m[2] = float(-f[0]), m[6] = float(-f[1]), m[10] = float(-f[2]);
  m[12] = float(-OpenMesh::dot(s, eye));
  m[13] = float(-OpenMesh::dot(u, eye));
  m[14] = float(OpenMesh::dot(f, eye));
  m[15] = 1;
  return m;
}

Mat4 orthographic(double l, double r, double b, double t, double n, double f) {
  Mat4 m{};
  m[0] = float(2 / (r - l));
  m[5] = float(2 / (t - b));
  m[10] = float(-2 / (f - n));
  m[12] = float(-(r + l) / (r - l));
  m[13] = float(-(t + b) / (t - b));
  m[14] = float(-(f + n) / (f - n));
  m[15] = 1;
  return m;
}

Mat4 perspective(double fovy, double aspect, double n, double f) {
  const double t = 1 / std::tan(fovy / 2);
  Mat4 m{};
  m[0] = float(t / aspect);
  m[5] = float(t);
  m[10] = float((f + n) / (n - f));
  m[11] = -1;
  m[14] = float(2 * f * n / (n - f));
  return m;
}

Vec3 transform(const Mat4& m, const Vec3& p) {
  double v[4];
  for (int row = 0; row < 4; ++row)
    v[row] = m[row] * p[0] + m[4 + row] * p[1] + m[8 + row] * p[2] + m[12 + row];
  return Vec3(v[0] / v[3], v[1] / v[3], v[2] / v[3]);
}

void Camera::frame(const Bounds& b, View view, double margin) {
  bounds_ = b;
  view_ = view;
  margin_ = margin;
  target_ = b.center();
  const double r = std::max(1.0, b.radius());
  distance_ = 3 * r;
  switch (view) {
    case View::front: yaw_ = 0, pitch_ = 0, ortho_ = true; break;
    case View::side: yaw_ = M_PI / 2, pitch_ = 0, ortho_ = true; break;
    case View::iso: yaw_ = 0.6, pitch_ = 0.45, ortho_ = false; break;
  }
  half_height_ = 0.5 * margin * std::max(b.hi[1] - b.lo[1], 1.0);
}

void Camera::orbit(double dyaw, double dpitch) {
  yaw_ += dyaw;
  pitch_ = std::clamp(pitch_ + dpitch, -1.5, 1.5);
  ortho_ = false;  // an orbit leaves the measuring views: perspective from here on
}

void Camera::zoom(double factor) {
  if (!(factor > 0)) return;
  distance_ /= factor;
  half_height_ /= factor;
}

void Camera::pan(double dx_px, double dy_px, int viewport_h) {
  const Mat4 v = view_matrix();
  const Vec3 right(v[0], v[4], v[8]), up(v[1], v[5], v[9]);
  const double units_per_px =
      (ortho_ ? 2 * half_height_ : 2 * distance_ * std::tan(0.35)) / std::max(1, viewport_h);
  target_ += (-dx_px * units_per_px) * right + (dy_px * units_per_px) * up;
}

Vec3 Camera::eye() const {
  const Vec3 dir(std::sin(yaw_) * std::cos(pitch_), std::sin(pitch_), std::cos(yaw_) * std::cos(pitch_));
  return target_ + distance_ * dir;
}

Mat4 Camera::view_matrix() const { return look_at(eye(), target_, Vec3(0, 1, 0)); }

Mat4 Camera::projection(int w, int h) const {
  const double aspect = double(std::max(1, w)) / std::max(1, h);
  const double far_plane = distance_ + 4 * std::max(1.0, bounds_.radius());
  if (ortho_) {
    double hh = half_height_, hw = hh * aspect;
    // Front view: make the canvas width fit too.
    const double need_w = 0.5 * margin_ * std::max(bounds_.hi[0] - bounds_.lo[0], 1.0);
    if (view_ == View::front && hw < need_w) hw = need_w, hh = hw / aspect;
    return orthographic(-hw, hw, -hh, hh, 0.01, far_plane);
  }
  // 0.7 rad across the narrower side: a tall, narrow view (the kiosk's) widens its
  // vertical angle so that the framed model still fits across.
  const double fovy = aspect >= 1 ? 0.7 : 2 * std::atan(std::tan(0.35) / aspect);
  return perspective(fovy, aspect, std::max(0.1, distance_ * 0.01), far_plane);
}

}  // namespace sketch::viewer
