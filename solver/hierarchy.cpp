#include "solver/hierarchy.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hrad {

Hierarchy make_hierarchy(const Scene& scene) {
  Hierarchy h;
  h.patch_count = static_cast<int>(scene.patches.size());
  h.elements.reserve(scene.patches.size());
  for (const Patch& p : scene.patches) {
    Element e;
    e.surface = p;
    e.radiosity = scene.material(p).emission;
    h.elements.push_back(e);
  }
  return h;
}

int split(Hierarchy& h, int e) {
  if (h.elements[e].first_child >= 0) return h.elements[e].first_child;
  const int first = static_cast<int>(h.elements.size());
  const Element parent = h.elements[e];
  for (const Polygon& shape : subdivide(parent.surface.shape)) {
    Element child;
    child.surface = make_surface(shape, parent.surface.patch);
    child.surface.normal = parent.surface.normal;  // exactly the patch's plane, not a rounded one
    child.parent = e;
    child.level = parent.level + 1;
    child.radiosity = parent.radiosity;
    child.irradiance = parent.irradiance;
    h.elements.push_back(child);
  }
  h.elements[e].first_child = first;
  return first;
}

int count_leaves(const Hierarchy& h) {
  return static_cast<int>(
      std::count_if(h.elements.begin(), h.elements.end(), [](const Element& e) { return e.is_leaf(); }));
}

std::vector<int> leaf_counts(const Hierarchy& h) {
  std::vector<int> count(h.elements.size(), 0);
  // Children are made after their parents, so they come later.
  for (size_t e = h.elements.size(); e-- > 0;) {
    if (h.elements[e].is_leaf()) count[e] = 1;
    if (h.elements[e].parent >= 0) count[static_cast<size_t>(h.elements[e].parent)] += count[e];
  }
  return count;
}

void split_uniformly(Hierarchy& h, int leaves, double min_split_area, int max_depth) {
  auto depth_for = [&](double area, double largest) {
    int depth = 0;
    while (area > largest && area > min_split_area && depth < max_depth) area /= 4, ++depth;
    return depth;
  };
  auto count_for = [&](double largest) {
    double count = 0;
    for (int p = 0; p < h.patch_count; ++p) count += std::pow(4.0, depth_for(h.elements[p].surface.area, largest));
    return count;
  };
  double total_area = 0;
  for (int p = 0; p < h.patch_count; ++p) total_area += h.elements[p].surface.area;
  // The count falls as the largest allowed area grows: bisect on its logarithm.
  double low = std::log(total_area * 1e-12), high = std::log(total_area), best = high;
  double best_error = std::fabs(count_for(std::exp(best)) - leaves);
  for (int step = 0; step < 60; ++step) {
    const double middle = 0.5 * (low + high), count = count_for(std::exp(middle));
    (count > leaves ? low : high) = middle;
    if (std::fabs(count - leaves) < best_error) best = middle, best_error = std::fabs(count - leaves);
  }
  const double largest = std::exp(best);
  for (int e = 0; e < static_cast<int>(h.elements.size()); ++e) {
    const Element& el = h.elements[e];
    if (el.surface.area > largest && el.surface.area > min_split_area && el.level < max_depth) split(h, e);
  }
}

int child_containing(const Hierarchy& h, int e, const Vec3& p) {
  const Element& parent = h.elements[e];
  const Vec3& n = parent.surface.normal;
  int best = parent.first_child;
  double best_depth = -std::numeric_limits<double>::infinity();
  for (int c = parent.first_child; c < parent.first_child + 4; ++c) {
    const auto v = h.elements[c].surface.shape.vertices();
    double depth = std::numeric_limits<double>::infinity();  // distance inside the nearest edge
    for (size_t k = 0; k < v.size(); ++k) {
      const Vec3 edge = v[(k + 1) % v.size()] - v[k];
      depth = std::min(depth, dot(cross(edge, p - v[k]), n) / length(edge));
    }
    if (depth > best_depth) best_depth = depth, best = c;
  }
  return best;
}

}  // namespace hrad
