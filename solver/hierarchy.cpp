#include "solver/hierarchy.h"

#include <algorithm>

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
    h.elements.push_back(child);
  }
  h.elements[e].first_child = first;
  return first;
}

int count_leaves(const Hierarchy& h) {
  return static_cast<int>(
      std::count_if(h.elements.begin(), h.elements.end(), [](const Element& e) { return e.is_leaf(); }));
}

}  // namespace hrad
