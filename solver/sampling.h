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
  return 2 * std::atan2(numerator, denominator);
}

// A direction uniformly distributed in the solid angle of the spherical triangle ABC (unit
// vectors), from (u, v) in [0, 1)^2: Arvo, "Stratified sampling of spherical triangles", 1995.
// u picks the sub-triangle of area u times the whole, v the point along its far edge.
inline Vec3 spherical_triangle_direction(const Vec3& A, const Vec3& B, const Vec3& C, double u, double v) {
  auto tangent = [](const Vec3& from, const Vec3& to) {  // unit tangent at `from` towards `to`
    const Vec3 t = to - from * dot(to, from);
    const double l = length(t);
    return l > 0 ? t / l : Vec3{};
  };
  auto angle_at = [&](const Vec3& p, const Vec3& q, const Vec3& r) {
    return std::acos(std::clamp(dot(tangent(p, q), tangent(p, r)), -1.0, 1.0));
  };
  const double alpha = angle_at(A, B, C), beta = angle_at(B, C, A), gamma = angle_at(C, A, B);
  const double area = alpha + beta + gamma - std::numbers::pi;
  const double s = std::sin(u * area - alpha), t = std::cos(u * area - alpha);
  const double cos_c = dot(A, B);
  const double p = t - std::cos(alpha), q = s + std::sin(alpha) * cos_c;
  const double denominator = (q * s + p * t) * std::sin(alpha);
  const double cos_b = denominator != 0 ? std::clamp(((q * t - p * s) * std::cos(alpha) - q) / denominator, -1.0, 1.0) : 1.0;
  const Vec3 C_hat = A * cos_b + tangent(A, C) * std::sqrt(1 - cos_b * cos_b);
  const double z = 1 - v * (1 - dot(C_hat, B));
  return normalize(B * z + tangent(B, C_hat) * std::sqrt(std::max(0.0, 1 - z * z)));
}

}  // namespace hrad
