#pragma once
// Form factors (paper eq. 2). F(x,y) has units 1/area; element form factors are unitless.

#include <array>
#include <cstdint>

#include "polygon.h"

namespace hrad {

class RayCaster;

// F(x,y) = cos(theta_x) cos(theta_y) / (pi r^2), visibility not included; 0 when either
// point lies behind the other's tangent plane. Unbounded as r -> 0.
double point_kernel(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny);

// Exact unoccluded form factor from a differential area at x (unit normal nx) to a planar
// convex polygon seen from its front: Lambert's contour integral over the part of the polygon
// above x's tangent plane. Bounded (<= 1) even where the polygon touches x.
double point_to_polygon(const Vec3& x, const Vec3& nx, const Surface& polygon);

// F(x, S_j) at a point x with normal nx that stands for a receiver of radius x_radius (0 for a
// point alone), `between` being S_j's centroid - x and `distance` its length. Far from both
// sizes, the kernel at the centroids, with the same order of error in the source's radius over
// the distance as the receiver's midpoint rule in its own. Nearer, over a quad, the kernel at
// its 2 x 2 Gauss points, whose relative error is within about 4 (r_S / d)^4: its largest
// measured from 4 to 11.5 source radii, over random orientations with the source above the
// horizon. Where a horizon may cut the source, or nearer still, the exact inner integral.
double inner_integral(const Vec3& x, const Vec3& nx, double x_radius, const Surface& source, const Vec3& between,
                      double distance, double tolerance);
// The same at a point alone.
double inner_integral(const Vec3& x, const Vec3& nx, const Surface& source, double tolerance);

// Two unit axes of a surface's plane, for coordinates (X, Y) of a point's offset from a centre.
struct PlaneAxes {
  Vec3 u, v;
};
PlaneAxes plane_axes(const Surface& s);

// The monomials of a quadratic in the plane, 1, X, Y, X^2, X Y, Y^2, of an offset in it.
using Monomials = std::array<double, 6>;
inline Monomials monomials(const Vec3& offset, const PlaneAxes& axes) {
  const double x = dot(offset, axes.u), y = dot(offset, axes.v);
  return {1, x, y, x * x, x * y, y * y};
}
// A quadratic with these 6 coefficients (numbers, or colours) at a point of these monomials.
template <typename Coefficients>
auto quadratic_at(const Coefficients& c, const Monomials& m) {
  auto sum = c[0] * m[0];
  for (int j = 1; j < 6; ++j) sum += c[j] * m[j];
  return sum;
}
// The same quadratic, of offsets from a point (x, y) away from c's origin.
template <typename T>
std::array<T, 6> quadratic_about(const std::array<T, 6>& c, double x, double y) {
  return {quadratic_at(c, Monomials{1, x, y, x * x, x * y, y * y}),
          c[1] + c[3] * (2 * x) + c[4] * y,
          c[2] + c[4] * x + c[5] * (2 * y),
          c[3],
          c[4],
          c[5]};
}
// Moments m (sums of weights times the monomials of offsets from an origin) about an origin
// that the first lies (x, y) from.
template <typename T>
std::array<T, 6> moments_about(const std::array<T, 6>& m, double x, double y) {
  return {m[0],
          m[1] + m[0] * x,
          m[2] + m[0] * y,
          m[3] + m[1] * (2 * x) + m[0] * (x * x),
          m[4] + m[1] * y + m[2] * x + m[0] * (x * y),
          m[5] + m[2] * (2 * y) + m[0] * (y * y)};
}

// F(x, S_j) for the points x of an element E, as a quadratic in the monomials of x - E's
// centroid: Taylor's expansion to second order about the centroid, of the kernel at the nodes
// of S_j's mean rule. Where smooth_across holds it is within the tolerance of F's mean over E
// (QuadraticFormFactor.WithinTheToleranceWhereSmooth: within 0.76 of it at 1e-2, 0.53 at 3e-2).
Monomials quadratic_form_factor(const Surface& e, const Surface& source, const PlaneAxes& axes);

// Whether F(x, S_j) is a quadratic across E within the tolerance: each lies wholly in front
// of the other, so the kernel has no kink, and E is small next to the distance and to its
// height above S_j's plane. The third-order terms of Taylor's expansion are of relative size
// (r_E / d)^3 and, since the kernel is proportional to x's height h above S_j's plane (and,
// as x moves in E's plane, to nothing else but 1 / r^4), (r_E / h) (r_E / d)^2: their sum is
// held within 0.3 of the tolerance. And S_j's rule is held within it as inner_integral's is.
bool smooth_across(const Surface& e, const Surface& source, double tolerance);

struct UnoccludedFormFactor {
  double value = 0;     // F_ij without visibility
  int evaluations = 0;  // of F(x, S_j)
};

// F_ij without visibility: the exact inner integral F(x, S_j) integrated over the receiver by
// adaptive midpoint cubature on its quadtree: while the cells' differences from their four
// children's estimates sum to more than `tolerance` of the whole, the cell that differs most is
// split, down to max_depth or until max_evaluations are spent. Deterministic. F(x, S_j) is
// smooth except next to a shared edge, where its derivative has a log singularity and the cells
// crowd towards the edge.
UnoccludedFormFactor unoccluded_form_factor(const Surface& receiver, const Surface& source, double tolerance = 1e-3,
                                            int max_depth = 6, int max_evaluations = 1 << 30);

// The solvers' budget of evaluations per form factor. Pairs that need more are few and small:
// facets of tessellated surfaces folded against each other, cut by each other's planes
// within a fraction of their size. In RenderPark's office (TP, 19,000 leaves) 17% of its
// links took more than 256 evaluations, 62% of all, and their estimates at 256 are within 3.2% of
// the converged ones on average, 0.06% of the power they carry in all.
constexpr int solver_evaluations = 256;

enum class FormFactorMethod {
  point_pairs,       // F_ij = A_j/N sum F(x_k, y_k) V(x_k, y_k)
  point_to_polygon,  // F_ij = (1/M sum_q F(x_q, S_j)) * visible fraction of the lines: the inner integral exact
};

struct FormFactorEstimate {
  double value = 0;           // F_ij, receiver i to source j
  double standard_error = 0;  // of value, from the sample variance
  int samples = 0;
  int visible = 0;  // unoccluded lines among samples
};

// Monte Carlo estimate of F_ij from N lines between stratified (Latin hypercube) points x_k on
// the receiver and y_k on the source; the key makes it reproducible. visibility may be null
// for an unoccluded estimate.
FormFactorEstimate estimate_form_factor(const Surface& receiver, const Surface& source, int samples, std::uint64_t key,
                                        const RayCaster* visibility,
                                        FormFactorMethod method = FormFactorMethod::point_pairs);

}  // namespace hrad
