#pragma once
// Points and directions in scene units (whatever the input file uses; the Cornell box: mm).

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hrad {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  constexpr double operator[](int axis) const { return axis == 0 ? x : axis == 1 ? y : z; }
};

constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(Vec3 a, double s) { return a *= s; }
constexpr Vec3 operator*(double s, Vec3 a) { return a *= s; }
constexpr Vec3 operator/(const Vec3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }

constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalize(const Vec3& a) { return a / length(a); }
constexpr Vec3 midpoint(const Vec3& a, const Vec3& b) { return (a + b) * 0.5; }
inline bool is_finite(const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// atan t for |t| <= tan(15 deg), by its alternating series: the first term left out, t^17 / 17,
// is 1.1e-11 at most. T is a double or a vector of them (lanes.h). Summed in pairs of terms
// (Estrin's scheme), not one after the other (Horner's): three multiplications deep instead of
// eight, as point_to_polygon waits on one series per edge.
template <typename T>
T atan_series(T t) {
  const T t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
  const T first = (1 + t2 * (-1.0 / 3)) + t4 * (1.0 / 5 + t2 * (-1.0 / 7));
  const T last = (1.0 / 9 + t2 * (-1.0 / 11)) + t4 * (1.0 / 13 + t2 * (-1.0 / 15));
  return t * (first + t8 * last);
}

// atan2(y, x) for y >= 0, to within 2e-11: the form factors' inner integrals take one per edge
// and the correction lines one per triangle, and libm's atan2 was a quarter of a solve's time.
// atan is reduced to |u| <= tan(15 deg), where its series converges fast.
inline double angle_of(double y, double x) {
  constexpr double pi = std::numbers::pi, sqrt3 = std::numbers::sqrt3, tan15 = 2 - sqrt3;
  const double ax = std::fabs(x);
  if (y == 0 && ax == 0) return 0;
  const bool steep = y > ax;
  double t = steep ? ax / y : y / ax;  // in [0, 1]
  double a = 0;
  if (t > tan15) t = (sqrt3 * t - 1) / (t + sqrt3), a = pi / 6;  // atan t = pi/6 + atan of this
  a += atan_series(t);
  if (steep) a = pi / 2 - a;
  return x < 0 ? pi - a : a;
}

// The k-th coordinate (0: x, 1: y, 2: z).
inline double axis(const Vec3& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }

struct Box {
  Vec3 lower{INFINITY, INFINITY, INFINITY};
  Vec3 upper{-INFINITY, -INFINITY, -INFINITY};

  // std::min and max, which the compiler inlines where it calls fmin and fmax; with p second
  // they too leave the box as it was for a NaN coordinate.
  void extend(const Vec3& p) {
    lower = {std::min(lower.x, p.x), std::min(lower.y, p.y), std::min(lower.z, p.z)};
    upper = {std::max(upper.x, p.x), std::max(upper.y, p.y), std::max(upper.z, p.z)};
  }
  double diagonal() const { return length(upper - lower); }
  bool overlaps(const Box& b) const {
    for (int k = 0; k < 3; ++k)
      if (axis(upper, k) < axis(b.lower, k) || axis(b.upper, k) < axis(lower, k)) return false;
    return true;
  }
};

}  // namespace hrad
