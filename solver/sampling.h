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

// The solid angle of the triangle abc seen from the origin (a, b, c the vertices relative to it),
// by Van Oosterom and Strackee's formula.
inline double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = length(a), lb = length(b), lc = length(c);
  const double numerator = std::fabs(dot(a, cross(b, c)));
  const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  return 2 * angle_of(numerator, denominator);
}

// A direction uniformly distributed in the solid angle of the spherical triangle ABC (unit
// vectors; `area` its solid angle, as solid_angle gives it), from (u, v) in [0, 1)^2: Arvo,
// "Stratified sampling of spherical triangles", 1995. u picks the sub-triangle of area u times
// the whole, v the point along its far edge. Only the angle at A enters, through its sine and
// cosine: the row corrections draw millions, and three acos and the angles' sines were a
// third of their time.
inline Vec3 spherical_triangle_direction(const Vec3& A, const Vec3& B, const Vec3& C, double area, double u, double v) {
  auto tangent = [](const Vec3& from, const Vec3& to) {  // unit tangent at `from` towards `to`
    const Vec3 t = to - from * dot(to, from);
    const double l = length(t);
    return l > 0 ? t / l : Vec3{};
  };
  const Vec3 towards_c = tangent(A, C);
  const double cos_alpha = std::clamp(dot(tangent(A, B), towards_c), -1.0, 1.0);
  const double sin_alpha = std::sqrt(1 - cos_alpha * cos_alpha);
  const double sin_area = std::sin(u * area), cos_area = std::cos(u * area);
  const double s = sin_area * cos_alpha - cos_area * sin_alpha;  // sin(u area - alpha)
  const double t = cos_area * cos_alpha + sin_area * sin_alpha;  // cos(u area - alpha)
  const double cos_c = dot(A, B);
  const double p = t - cos_alpha, q = s + sin_alpha * cos_c;
  const double denominator = (q * s + p * t) * sin_alpha;
  const double cos_b = denominator != 0 ? std::clamp(((q * t - p * s) * cos_alpha - q) / denominator, -1.0, 1.0) : 1.0;
  const Vec3 C_hat = A * cos_b + towards_c * std::sqrt(1 - cos_b * cos_b);
  const double z = 1 - v * (1 - dot(C_hat, B));
  return normalize(B * z + tangent(B, C_hat) * std::sqrt(std::max(0.0, 1 - z * z)));
}

}  // namespace hrad
