#pragma once
// Directions for rays leaving a surface.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/lanes.h"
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

// The solid angle of the triangle abc seen from the origin (a, b, c the vertices relative to it),
// by Van Oosterom and Strackee's formula. V is a Vec3, or a LaneVec3 for two at once (lanes.h).
// This and spherical_triangle_direction are always inlined: called, the lanes went through
// memory, and KS's corrections at 20,000 leaves took 2% longer.
template <typename V>
[[gnu::always_inline]] inline auto solid_angle(const V& a, const V& b, const V& c) {
  const auto la = length(a), lb = length(b), lc = length(c);
  const auto numerator = absolute(dot(a, cross(b, c)));
  const auto denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  return 2.0 * angle_of(numerator, denominator);
}

// A direction uniformly distributed in the solid angle of the spherical triangle ABC (unit
// vectors; `area` its solid angle, as solid_angle gives it), from (u, v) in [0, 1)^2: Arvo,
// "Stratified sampling of spherical triangles", 1995. u picks the sub-triangle of area u times
// the whole, v the point along its far edge. Only the angle at A enters, through its sine and
// cosine: the row corrections draw millions, and three acos and the angles' sines were a
// third of their time. V is a Vec3 (Real a double), or a LaneVec3 for two at once (Lanes).
template <typename V, typename Real>
[[gnu::always_inline]] inline V spherical_triangle_direction(const V& A, const V& B, const V& C, Real area, Real u,
                                                             Real v) {
  auto tangent = [](const V& from, const V& to) {  // unit tangent at `from` towards `to`
    const V t = to - from * dot(to, from);
    const Real l = length(t);
    return choose(l > 0, t / l, V{});
  };
  const V towards_c = tangent(A, C);
  const Real cos_alpha = clamp_between(dot(tangent(A, B), towards_c), -1.0, 1.0);
  const Real sin_alpha = square_root(1.0 - cos_alpha * cos_alpha);
  const Real sin_area = sine(u * area), cos_area = cosine(u * area);
  const Real s = sin_area * cos_alpha - cos_area * sin_alpha;  // sin(u area - alpha)
  const Real t = cos_area * cos_alpha + sin_area * sin_alpha;  // cos(u area - alpha)
  const Real cos_c = dot(A, B);
  const Real p = t - cos_alpha, q = s + sin_alpha * cos_c;
  const Real denominator = (q * s + p * t) * sin_alpha;
  const Real cos_b = choose(denominator != 0, clamp_between(((q * t - p * s) * cos_alpha - q) / denominator, -1.0, 1.0),
                            splat<Real>(1.0));
  const V C_hat = A * cos_b + towards_c * square_root(1.0 - cos_b * cos_b);
  const Real z = 1.0 - v * (1.0 - dot(C_hat, B));
  return normalize(B * z + tangent(B, C_hat) * square_root(at_least_zero(1.0 - z * z)));
}

}  // namespace hrad
