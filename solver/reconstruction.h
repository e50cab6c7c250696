#pragma once
// A linear reconstruction of the leaves' constant radiosity from their neighbours' values.

#include <array>
#include <vector>

#include "solver/rgb.h"
#include "solver/vec3.h"

namespace hrad {

// A leaf as reconstruction sees it: its polygon (a triangle or quad, or where contacts cut
// its patch, a convex polygon of more corners, counter-clockwise about its normal), the input
// face and side it lies on, the face covering it (Patch::covered_by, -1 for none), and its
// constant radiosity.
struct LeafValue {
  std::vector<Vec3> corners;
  int face = -1;
  int covered_by = -1;
  Rgb radiosity;
};

// B(x) = B + gradient . (x - centroid) within one leaf: the same mean as the leaf's constant,
// so the reconstruction keeps every leaf's power.
struct LinearLeaf {
  Vec3 centroid;
  std::array<Vec3, 3> gradient{};  // per channel, in the leaf's plane
};

// Per leaf: the least-squares gradient through the values of the leaves touching it on its
// own face and side and under the same cover, since radiosity is discontinuous along a covering
// face's outline (weighted by inverse squared distance between centroids), scaled down only
// where a corner would fall below 0. Leaves touch where a corner of one lies on the other's
// boundary, within `slack`: across T-vertices and at single corners too. Not limited to the
// neighbours' range (Barth and Jespersen): with contacts cut and covers apart, radiosity is
// continuous, and on the Cornell box at 5,000 leaves that limiter flattened the leaves along
// every edge of a face, the extremes of their neighbourhoods (TP: 2.1% against 1.7%).
std::vector<LinearLeaf> linear_fits(const std::vector<LeafValue>& leaves, double slack);

Rgb evaluate(const LinearLeaf& fit, const Rgb& leaf_radiosity, const Vec3& x);

}  // namespace hrad
