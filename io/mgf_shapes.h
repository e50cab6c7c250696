#pragma once
// MGF's geometry in its own terms: similarity transforms (xf), and the curved and solid
// primitives (sph, cyl, cone, ring, torus, prism) as planar polygons with outward normals by
// the right-hand rule, as the specification orients them.

#include <array>
#include <string>
#include <vector>

#include "solver/vec3.h"

namespace hrad {

// p -> scale * rotation_or_mirror * p + translation; MGF allows no other kind.
struct Similarity {
  std::array<Vec3, 3> row{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  Vec3 translation;

  Vec3 apply(const Vec3& p) const { return Vec3{dot(row[0], p), dot(row[1], p), dot(row[2], p)} + translation; }
  // A mirror reverses the order of a polygon's vertices; faces are re-ordered to keep facing out.
  bool mirrors() const { return dot(row[0], cross(row[1], row[2])) < 0; }
};

// outer(inner(p)): the inner transform acts first.
Similarity compose(const Similarity& outer, const Similarity& inner);

// The instances of an xf argument list (-t, -rx, -ry, -rz, -s, -mx, -my, -mz, -i N, -a N):
// one transform per element of the array, in MGF's order. Throws std::invalid_argument with a
// message for the user on a malformed list.
std::vector<Similarity> transform_instances(const std::vector<std::string>& args, size_t first = 0);

using Polygon3 = std::vector<Vec3>;

// Radii follow MGF: negative means the normals point inward. Segments: 4 * divisions around
// a full circle (divisions per quarter circle, RenderPark's --curve-divisions).
std::vector<Polygon3> tessellate_cone(const Vec3& base, double base_radius, const Vec3& apex, double apex_radius,
                                      int divisions);
std::vector<Polygon3> tessellate_sphere(const Vec3& centre, double radius, int divisions);
std::vector<Polygon3> tessellate_ring(const Vec3& centre, const Vec3& normal, double inner, double outer,
                                      int divisions);
std::vector<Polygon3> tessellate_torus(const Vec3& centre, const Vec3& normal, double inner, double outer,
                                       int divisions);
// The end face as given, the far end `length` behind it (in front where negative), the sides.
std::vector<Polygon3> extrude_prism(const Polygon3& end_face, double length);

}  // namespace hrad
