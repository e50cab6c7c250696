#pragma once
// The element hierarchy: a regular quadtree per patch, built lazily as links are refined, so
// memory grows with the refinement and not with the depth the scene could reach.

#include <vector>

#include "solver/scene.h"

namespace hrad {

struct Element {
  Surface surface;  // surface.patch is the patch it subdivides
  int parent = -1;
  int first_child = -1;  // its four children are consecutive; -1 for a leaf
  int level = 0;         // 0 for a patch
  Rgb radiosity;         // B, W/unit^2; for an interior element, the area average of its leaves
  Rgb gathered;          // sum over its own links of F_ij B_j: irradiance, W/unit^2
  Rgb irradiance;  // gathered here and by every ancestor; a leaf's row-corrected (rows.h), what it reflects and absorbs

  bool is_leaf() const { return first_child < 0; }
};

struct Hierarchy {
  std::vector<Element> elements;  // elements[p] is patch p, for p < patch count
  int patch_count = 0;
};

// One root element per patch, radiosity initialised to its emission.
Hierarchy make_hierarchy(const Scene& scene);

// Creates the four children of element e (once; later calls return the same), with its
// radiosity and irradiance until they are solved. Returns the
// index of the first child. Invalidates references into elements.
int split(Hierarchy& h, int e);

int count_leaves(const Hierarchy& h);
// Per element, the leaves below it (1 for a leaf).
std::vector<int> leaf_counts(const Hierarchy& h);

// Splits every patch regularly to the element area that brings the leaf count closest to
// `leaves` (a patch's count moves in steps of 4), above min_split_area and to max_depth: the
// uniform baseline's mesh.
void split_uniformly(Hierarchy& h, int leaves, double min_split_area, int max_depth);

// The child of interior element e that holds point p (in e's plane): the one it is deepest
// inside, so that a point on a shared edge still finds one.
int child_containing(const Hierarchy& h, int e, const Vec3& p);

}  // namespace hrad
