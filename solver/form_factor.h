#pragma once
// Form factors (paper eq. 2). F(x,y) has units 1/area; element form factors are unitless.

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

struct UnoccludedFormFactor {
  double value = 0;     // F_ij without visibility
  int evaluations = 0;  // of F(x, S_j)
};

// F_ij without visibility: the exact inner integral F(x, S_j) integrated over the receiver by
// adaptive midpoint cubature on its quadtree: while the cells' differences from their four
// children's estimates sum to more than `tolerance` of the whole, the cell that differs most is
// split, down to max_depth. Deterministic. F(x, S_j) is smooth except next to a shared edge, where its
// derivative has a log singularity and the cells crowd towards the edge.
UnoccludedFormFactor unoccluded_form_factor(const Surface& receiver, const Surface& source, double tolerance = 1e-3,
                                            int max_depth = 6);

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
