#pragma once
// Two doubles at once, in one SSE2 register (GCC's vector extensions), for the row corrections'
// hottest arithmetic: square roots and divisions take two lanes for the cost of one.
//
// Each lane does the scalar code's arithmetic operation for operation, so a result is the same
// to the bit as one lane at a time (the x86-64 baseline has no fused multiply-add to contract
// into). The functions below that take a double or Lanes alike (square_root, absolute,
// choose, ...) let one template take a double and a Vec3, or Lanes and a LaneVec3.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "solver/vec3.h"

namespace hrad {

using Lanes = double __attribute__((vector_size(16)));
using LaneMask = long long __attribute__((vector_size(16)));  // a comparison's result: all bits or none

inline double square_root(double x) { return std::sqrt(x); }
inline Lanes square_root(Lanes x) {
#if defined(__SSE2__)
  return reinterpret_cast<Lanes>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x)));
#else
  return Lanes{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}

inline double absolute(double x) { return std::fabs(x); }
inline Lanes absolute(Lanes x) {
  return reinterpret_cast<Lanes>(reinterpret_cast<LaneMask>(x) & ~reinterpret_cast<LaneMask>(Lanes{-0.0, -0.0}));
}

// libm's, lane by lane: there is no two-lane sine in the baseline.
inline double sine(double x) { return std::sin(x); }
inline double cosine(double x) { return std::cos(x); }
inline Lanes sine(Lanes x) { return Lanes{std::sin(x[0]), std::sin(x[1])}; }
inline Lanes cosine(Lanes x) { return Lanes{std::cos(x[0]), std::cos(x[1])}; }

// `when ? a : b`, lane by lane for Lanes.
inline double choose(bool when, double a, double b) { return when ? a : b; }
inline Lanes choose(LaneMask when, Lanes a, Lanes b) { return when ? a : b; }

// c in every lane.
template <typename Real>
Real splat(double c) {
  if constexpr (std::is_same_v<Real, double>)
    return c;
  else
    return Real{c, c};
}

// a || b, lane by lane for a mask.
inline bool either(bool a, bool b) { return a || b; }
inline LaneMask either(LaneMask a, bool b) { return b ? LaneMask{-1, -1} : a; }

// std::clamp's and std::max's comparisons, NaN passed as they pass it.
template <typename Real>
Real clamp_between(Real x, double low, double high) {
  return choose(x < low, splat<Real>(low), choose(high < x, splat<Real>(high), x));
}
template <typename Real>
Real at_least_zero(Real x) {
  return choose(0.0 < x, x, Real{});
}

// angle_of (vec3.h) in each lane.
inline Lanes angle_of(Lanes y, Lanes x) {
  constexpr double pi = std::numbers::pi, sqrt3 = std::numbers::sqrt3, tan15 = 2 - sqrt3;
  const Lanes ax = absolute(x);
  const LaneMask steep = y > ax;
  Lanes t = (steep ? ax : y) / (steep ? y : ax);
  const LaneMask reduce = t > tan15;
  t = reduce ? (sqrt3 * t - 1) / (t + sqrt3) : t;
  Lanes a = reduce ? Lanes{pi / 6, pi / 6} : Lanes{0, 0};
  a += atan_series(t);
  a = steep ? pi / 2 - a : a;
  a = x < 0 ? pi - a : a;
  return (y == 0) & (ax == 0) ? Lanes{0, 0} : a;
}

// Two vectors, one per lane, with Vec3's arithmetic.
struct LaneVec3 {
  Lanes x{}, y{}, z{};
};
inline LaneVec3 lanes_of(const Vec3& a, const Vec3& b) { return {Lanes{a.x, b.x}, Lanes{a.y, b.y}, Lanes{a.z, b.z}}; }
inline Vec3 lane(const LaneVec3& v, int k) { return {v.x[k], v.y[k], v.z[k]}; }

inline LaneVec3 operator+(const LaneVec3& a, const LaneVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline LaneVec3 operator-(const LaneVec3& a, const LaneVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline LaneVec3 operator*(const LaneVec3& a, Lanes s) { return {a.x * s, a.y * s, a.z * s}; }
inline LaneVec3 operator/(const LaneVec3& a, Lanes s) { return {a.x / s, a.y / s, a.z / s}; }
inline Lanes dot(const LaneVec3& a, const LaneVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline LaneVec3 cross(const LaneVec3& a, const LaneVec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Lanes length(const LaneVec3& a) { return square_root(dot(a, a)); }
inline LaneVec3 normalize(const LaneVec3& a) { return a / length(a); }

inline Vec3 choose(bool when, const Vec3& a, const Vec3& b) { return when ? a : b; }
inline LaneVec3 choose(LaneMask when, const LaneVec3& a, const LaneVec3& b) {
  return {when ? a.x : b.x, when ? a.y : b.y, when ? a.z : b.z};
}

}  // namespace hrad
