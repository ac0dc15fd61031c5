#include "core/gizmo.hpp"

#include <algorithm>
#include <cmath>

namespace sketch::viewer {

Vec2 light_to_disc(const Light& l) {
  const double n = std::sqrt(l.x * l.x + l.y * l.y + l.z * l.z);
  if (!(n > 0)) return {0, 0};
  return {l.x / n, l.y / n};
}

Light disc_to_light(Vec2 p) {
  double r = std::hypot(p.x, p.y);
  const double rmax = std::sqrt(1 - 0.05 * 0.05);
  if (r > rmax) p = (rmax / r) * p, r = rmax;
  return {p.x, p.y, std::sqrt(std::max(0.0, 1 - r * r))};
}

}  // namespace sketch::viewer
