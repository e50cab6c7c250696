#pragma once
// Directions for rays leaving a surface.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/vec3.h"

namespace hrad {

// A cosine-distributed direction about the unit normal n, from (u, v) in [0, 1)^2: u sets the
// radius of the projected disc (so its strata are strata of equal solid-angle weight), v the angle.
inline Vec3 cosine_direction(const Vec3& n, double u, double v) {
  const double radius = std::sqrt(u), angle = 2 * std::numbers::pi * v;
  const Vec3 t = normalize(std::fabs(n.x) > 0.5 ? cross(n, Vec3{0, 1, 0}) : cross(n, Vec3{1, 0, 0}));
  const Vec3 s = cross(n, t);
  return t * (radius * std::cos(angle)) + s * (radius * std::sin(angle)) + n * std::sqrt(std::max(0.0, 1 - u));
}

}  // namespace hrad
