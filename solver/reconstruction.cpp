#include "solver/reconstruction.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "solver/polygon.h"

namespace hrad {

namespace {

struct Leaf {
  Vec3 normal, centroid;
  Box bounds;
};

Leaf describe(const LeafValue& v) {
  Leaf leaf;
  for (const Vec3& c : v.corners) leaf.bounds.extend(c);
  if (v.corners.size() < 3) return leaf;
  leaf.normal = normalize(newell_normal(v.corners));
  double area = 0;  // the area centroid, by a fan of triangles
  for (size_t k = 1; k + 1 < v.corners.size(); ++k) {
    const double a = length(cross(v.corners[k] - v.corners[0], v.corners[k + 1] - v.corners[0]));
    leaf.centroid += (v.corners[0] + v.corners[k] + v.corners[k + 1]) * (a / 3), area += a;
  }
  leaf.centroid = area > 0 ? leaf.centroid / area : v.corners[0];
  return leaf;
}

bool overlap(const Box& a, const Box& b, double slack) {
  for (int axis = 0; axis < 3; ++axis)
    if (a.lower[axis] > b.upper[axis] + slack || b.lower[axis] > a.upper[axis] + slack) return false;
  return true;
}

// Where a corner of one lies on the other's outline: across T-vertices, and at single corners.
bool touch(const LeafValue& a, const LeafValue& b, double slack) {
  for (const Vec3& v : a.corners)
    if (distance_to_outline(v, b.corners) <= slack) return true;
  for (const Vec3& v : b.corners)
    if (distance_to_outline(v, a.corners) <= slack) return true;
  return false;
}

}  // namespace

std::vector<LinearLeaf> linear_fits(const std::vector<LeafValue>& leaves, double slack) {
  std::vector<Leaf> shape(leaves.size());
  std::map<std::pair<int, int>, std::vector<int>> leaves_of_face;  // by face and cover
  for (size_t k = 0; k < leaves.size(); ++k)
    shape[k] = describe(leaves[k]),
    leaves_of_face[{leaves[k].face, leaves[k].covered_by}].push_back(static_cast<int>(k));

  std::vector<std::vector<int>> neighbours(leaves.size());
  for (auto& [surface, members] : leaves_of_face) {
    // Sorted along the face's longest axis, the leaves that may touch one follow it in a window
    // (along an axis the face is perpendicular to, the window would hold them all).
    Box extent;
    for (int k : members) extent.extend(shape[k].bounds.lower), extent.extend(shape[k].bounds.upper);
    const Vec3 size = extent.upper - extent.lower;
    const int axis = size.x >= size.y && size.x >= size.z ? 0 : size.y >= size.z ? 1 : 2;
    std::sort(members.begin(), members.end(),
              [&](int a, int b) { return shape[a].bounds.lower[axis] < shape[b].bounds.lower[axis]; });
    for (size_t i = 0; i < members.size(); ++i) {
      const int a = members[i];
      for (size_t j = i + 1;
           j < members.size() && shape[members[j]].bounds.lower[axis] <= shape[a].bounds.upper[axis] + slack; ++j) {
        const int b = members[j];
        if (dot(shape[a].normal, shape[b].normal) <= 0) continue;  // the face's other side
        if (!overlap(shape[a].bounds, shape[b].bounds, slack) || !touch(leaves[a], leaves[b], slack)) continue;
        neighbours[a].push_back(b);
        neighbours[b].push_back(a);
      }
    }
  }

  std::vector<LinearLeaf> fits(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    const Leaf& a = shape[i];
    const Rgb& b = leaves[i].radiosity;
    fits[i].centroid = a.centroid;
    if (leaves[i].corners.size() < 3) continue;
    // Least squares in the leaf's plane: minimise sum w (g . d - (B_n - B))^2, w = 1 / |d|^2.
    const Vec3 u = normalize(leaves[i].corners[1] - leaves[i].corners[0]), v = cross(a.normal, u);
    double m00 = 0, m01 = 0, m11 = 0;
    std::array<double, 3> r0{}, r1{};
    for (int n : neighbours[i]) {
      const Vec3 d = shape[n].centroid - a.centroid;
      const double du = dot(d, u), dv = dot(d, v), w = 1 / (du * du + dv * dv);
      const Rgb& bn = leaves[n].radiosity;
      m00 += w * du * du, m01 += w * du * dv, m11 += w * dv * dv;
      for (int c = 0; c < 3; ++c) r0[c] += w * du * (bn[c] - b[c]), r1[c] += w * dv * (bn[c] - b[c]);
    }
    const double det = m00 * m11 - m01 * m01;
    if (!(det > 1e-9 * (m00 + m11) * (m00 + m11))) continue;  // neighbours along one line at most: constant
    for (int c = 0; c < 3; ++c) {
      const Vec3 g = u * ((m11 * r0[c] - m01 * r1[c]) / det) + v * ((m00 * r1[c] - m01 * r0[c]) / det);
      double limit = 1;
      for (const Vec3& corner : leaves[i].corners) {
        const double change = dot(g, corner - a.centroid);
        if (change < 0) limit = std::min(limit, -b[c] / change);
      }
      fits[i].gradient[c] = g * std::max(0.0, limit);
    }
  }
  return fits;
}

Rgb evaluate(const LinearLeaf& fit, const Rgb& leaf_radiosity, const Vec3& x) {
  const Vec3 d = x - fit.centroid;
  return {leaf_radiosity.r + dot(fit.gradient[0], d), leaf_radiosity.g + dot(fit.gradient[1], d),
          leaf_radiosity.b + dot(fit.gradient[2], d)};
}

}  // namespace hrad
