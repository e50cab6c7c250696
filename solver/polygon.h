#pragma once
// Planar convex polygons of 3 or 4 vertices (the shape of every patch and element), and the
// helpers that turn arbitrary input polygons into them.

#include <array>
#include <span>
#include <vector>

#include "vec3.h"

namespace hrad {

struct Polygon {
  std::array<Vec3, 4> vertex{};
  int count = 0;  // 3 (triangle) or 4 (quad); vertices counter-clockwise about the normal

  std::span<const Vec3> vertices() const { return {vertex.data(), static_cast<size_t>(count)}; }
};

// A polygon with the quantities every form factor needs, computed once.
struct Surface {
  Polygon shape;
  Vec3 normal;  // unit
  Vec3 centroid;
  double area = 0;
  int patch = -1;     // the scene patch it lies on; visibility ignores hits on it
  double radius = 0;  // from the centroid to the farthest vertex
  // The mean of a smooth f over the surface is about sum_k mean_weight[k] f(mean_node[k]), over
  // shape.count nodes: over a quad, the 2 x 2 Gauss points of its bilinear map weighted by its
  // Jacobian (exact for cubics in each parameter); over a triangle, the three points inside it
  // (exact for quadratics). Made here, not at each use: the row corrections take millions of
  // means over the same elements (TI at 20,000 leaves: 2.8 M over sources).
  std::array<Vec3, 4> mean_node{};
  std::array<double, 4> mean_weight{};
};

Surface make_surface(const Polygon& shape, int patch = -1);

Polygon make_triangle(const Vec3& a, const Vec3& b, const Vec3& c);
Polygon make_quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Newell's normal of a closed polygon: its length is twice the area of a planar polygon.
Vec3 newell_normal(std::span<const Vec3> polygon);
double area(const Polygon& p);
Vec3 unit_normal(const Polygon& p);
Vec3 centroid(const Polygon& p);  // area centroid

// Euclidean distance from x to the nearest point of a surface (its polygon, boundary included).
double distance(const Vec3& x, const Surface& s);
// Euclidean distance from x to the nearest point of a closed polygon's outline (its edges).
double distance_to_outline(const Vec3& x, std::span<const Vec3> polygon);

// Uniform area sampling: (u, v) in [0,1)^2 maps to a point with density 1/area, by a map that
// is monotone in u and in v, so that points well spread in the square are well spread on the
// polygon (a triangle is a quad with its last two vertices equal).
Vec3 sample_point(const Polygon& p, double u, double v);

// The same map with what depends on the polygon alone computed once, for many points.
struct AreaMap {
  Vec3 a, b, c, d;                            // the corners of the bilinear patch (d = c for a triangle)
  double j00 = 0, j10 = 0, j01 = 0, j11 = 0;  // its area element at the corners
};
AreaMap make_area_map(const Polygon& p);
Vec3 sample_point(const AreaMap& map, double u, double v);

// Regular subdivision into 4 by the edge midpoints (a quad also by its centre): the children
// keep the parent's orientation and tile it exactly.
std::array<Polygon, 4> subdivide(const Polygon& p);

// Largest distance of a vertex from the polygon's mean plane, relative to its longest diagonal.
double planarity_deviation(std::span<const Vec3> polygon);
bool is_convex(std::span<const Vec3> polygon, const Vec3& normal);
// Two edges of a closed polygon, seen along its normal, that cross each other at a point inside
// both: {-1, -1} when none do. Edges that touch at a point or overlap along a line (MGF's seams
// around holes) do not cross.
std::array<int, 2> crossing_edges(std::span<const Vec3> polygon, const Vec3& normal);

// Ear-clipping triangulation of a simple planar polygon: indices into polygon, counter-clockwise
// about normal. Returns fewer than n-2 triangles only for degenerate input.
std::vector<std::array<int, 3>> triangulate(std::span<const Vec3> polygon, const Vec3& normal);

}  // namespace hrad
