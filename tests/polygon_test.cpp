#include "solver/polygon.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/form_factor.h"
#include "solver/lanes.h"
#include "solver/random.h"
#include "solver/sampling.h"

namespace hrad {
namespace {

TEST(Polygon, AreaNormalCentroid) {
  Polygon quad = make_quad({0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0});
  EXPECT_DOUBLE_EQ(area(quad), 2);
  EXPECT_DOUBLE_EQ(unit_normal(quad).z, 1);
  Vec3 c = centroid(quad);
  EXPECT_DOUBLE_EQ(c.x, 1);
  EXPECT_DOUBLE_EQ(c.y, 0.5);
  Polygon tri = make_triangle({0, 0, 0}, {0, 0, 3}, {0, 3, 0});  // faces -x
  EXPECT_DOUBLE_EQ(area(tri), 4.5);
  EXPECT_DOUBLE_EQ(unit_normal(tri).x, -1);
}

TEST(Polygon, SubdivisionTilesTheParent) {
  for (const Polygon& p :
       {make_triangle({0, 0, 0}, {3, 0, 0}, {1, 2, 0}), make_quad({0, 0, 0}, {4, 0, 0}, {3, 2, 0}, {0.5, 3, 0})}) {
    double sum = 0;
    Vec3 moment;
    for (const Polygon& child : subdivide(p)) {
      EXPECT_EQ(child.count, p.count);
      EXPECT_GT(dot(unit_normal(child), unit_normal(p)), 0.999999);
      sum += area(child);
      moment += centroid(child) * area(child);
    }
    EXPECT_NEAR(sum, area(p), 1e-12);
    EXPECT_NEAR(length(moment / sum - centroid(p)), 0, 1e-12);  // tiles without overlap or gap
  }
}

TEST(Polygon, SamplingIsAreaUniform) {
  // A trapezoid whose two fan triangles differ in area: the mean of uniform samples is the
  // area centroid, and a quarter of them fall in each child.
  Polygon p = make_quad({0, 0, 0}, {4, 0, 0}, {3, 1, 0}, {1, 1, 0});
  RandomStream rng(3);
  const int n = 40000;
  Vec3 mean;
  for (int k = 0; k < n; ++k) mean += sample_point(p, rng.next(), rng.next());
  mean = mean / n;
  Vec3 c = centroid(p);
  EXPECT_NEAR(mean.x, c.x, 0.02);  // sd of x is about 0.9: 4 sigma = 0.018
  EXPECT_NEAR(mean.y, c.y, 0.006);
}

TEST(Polygon, SurfaceRadiusReachesTheFarthestVertex) {
  const Surface s = make_surface(make_quad({0, 0, 0}, {4, 0, 0}, {4, 2, 0}, {0, 2, 0}));
  EXPECT_DOUBLE_EQ(s.radius, std::sqrt(5.0));
}

TEST(Angles, AngleOfMatchesAtan2InTheUpperHalfPlane) {
  double largest = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double phi = std::numbers::pi * i / 2000;
    for (double r : {1e-9, 1.0, 1e9}) {
      const double y = std::max(0.0, r * std::sin(phi)), x = r * std::cos(phi);
      largest = std::max(largest, std::fabs(angle_of(y, x) - std::atan2(y, x)));
    }
  }
  EXPECT_LT(largest, 2e-11);
  EXPECT_EQ(angle_of(0, 1), 0);
  EXPECT_DOUBLE_EQ(angle_of(0, -1), std::numbers::pi);
  EXPECT_EQ(angle_of(0, 0), 0);
}

TEST(SphericalTriangles, DirectionsAreUniformInTheSolidAngle) {
  // The mean cosine to a receiver's normal over directions uniform in a triangle's solid angle
  // is pi F / Omega, F the exact point-to-polygon form factor; and the directions stay inside.
  const Vec3 x{0.1, -0.2, 0}, n{0, 0, 1};
  const Surface tri = make_surface(make_triangle({-1, -1, 1}, {-1, 2, 0.5}, {2, 0, 1.5}));
  const Vec3 a = normalize(tri.shape.vertex[0] - x), b = normalize(tri.shape.vertex[1] - x),
             c = normalize(tri.shape.vertex[2] - x);
  const double omega = solid_angle(a, b, c);
  RandomStream rng(7);
  const int samples = 200000;
  double sum = 0, sum2 = 0;
  int outside = 0;
  for (int k = 0; k < samples; ++k) {
    const Vec3 d = spherical_triangle_direction(a, b, c, omega, rng.next(), rng.next());
    const double cosine = dot(d, n);
    sum += cosine, sum2 += cosine * cosine;
    // Inside: on the same side of each great circle through two corners as the third.
    outside += dot(d, cross(a, b)) * dot(c, cross(a, b)) < -1e-12 ||
               dot(d, cross(b, c)) * dot(a, cross(b, c)) < -1e-12 || dot(d, cross(c, a)) * dot(b, cross(c, a)) < -1e-12;
  }
  const double mean = sum / samples, error = std::sqrt((sum2 / samples - mean * mean) / samples);
  const double exact = std::numbers::pi * point_to_polygon(x, n, tri) / omega;
  EXPECT_NEAR(mean, exact, 4 * error);
  EXPECT_EQ(outside, 0);
}

TEST(SphericalTriangles, TwoLanesGiveTheScalarBits) {
  // The row corrections draw two points' directions at once (lanes.h); every lane must be the
  // scalar code's result to the bit, or a solve would depend on how its points pair up. The
  // corners are random, some nearly in line, and the draws reach the ends of [0, 1].
  RandomStream rng(11);
  auto corner = [&] { return normalize(Vec3{rng.next() - 0.5, rng.next() - 0.5, rng.next()}); };
  int compared = 0;
  for (int k = 0; k < 20000; ++k) {
    Vec3 a[2], b[2], c[2];
    double u[2], v[2], omega[2];
    for (int i = 0; i < 2; ++i) {
      a[i] = corner(), b[i] = corner(), c[i] = k % 10 == 0 ? normalize(a[i] + b[i] * 1e-9) : corner();
      u[i] = k % 7 == 0 ? 0 : k % 7 == 1 ? std::nextafter(1.0, 0.0) : rng.next(), v[i] = rng.next();
      omega[i] = solid_angle(a[i], b[i], c[i]);
    }
    const Lanes lane_omega = solid_angle(lanes_of(a[0], a[1]), lanes_of(b[0], b[1]), lanes_of(c[0], c[1]));
    const LaneVec3 d = spherical_triangle_direction(lanes_of(a[0], a[1]), lanes_of(b[0], b[1]), lanes_of(c[0], c[1]),
                                                    lane_omega, Lanes{u[0], u[1]}, Lanes{v[0], v[1]});
    for (int i = 0; i < 2; ++i) {
      ASSERT_EQ(lane_omega[i], omega[i]) << k;
      const Vec3 scalar = spherical_triangle_direction(a[i], b[i], c[i], omega[i], u[i], v[i]), in_lane = lane(d, i);
      if (std::isnan(scalar.x)) continue;  // a degenerate triangle, no direction: not compared
      ASSERT_EQ(in_lane.x, scalar.x) << k;
      ASSERT_EQ(in_lane.y, scalar.y) << k;
      ASSERT_EQ(in_lane.z, scalar.z) << k;
      ++compared;
    }
  }
  EXPECT_GT(compared, 39000);
}

TEST(Polygon, DistanceToTheNearestPoint) {
  const Surface s = make_surface(make_quad({0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}));
  EXPECT_DOUBLE_EQ(distance({1, 0.5, 3}, s), 3);     // over the inside: the height
  EXPECT_DOUBLE_EQ(distance({1, 0.5, -3}, s), 3);    // under it too
  EXPECT_DOUBLE_EQ(distance({1, 4, 4}, s), 5);       // beyond an edge: to the edge
  EXPECT_DOUBLE_EQ(distance({-3, -4, 0}, s), 5);     // beyond a corner: to the corner
  EXPECT_DOUBLE_EQ(distance({1.5, 0.25, 0}, s), 0);  // in it
}

TEST(Polygon, PlanarityAndConvexity) {
  std::vector<Vec3> flat{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<Vec3> bent{{0, 0, 0}, {1, 0, 0}, {1, 1, 0.1}, {0, 1, 0}};
  std::vector<Vec3> dart{{0, 0, 0}, {2, 0, 0}, {0.5, 0.5, 0}, {0, 2, 0}};
  EXPECT_EQ(planarity_deviation(flat), 0);
  // About 0.025 off the mean plane over a diagonal of sqrt(2).
  EXPECT_GT(planarity_deviation(bent), 0.01);
  EXPECT_LT(planarity_deviation(bent), 0.03);
  EXPECT_TRUE(is_convex(flat, newell_normal(flat)));
  EXPECT_FALSE(is_convex(dart, newell_normal(dart)));
}

TEST(Polygon, EarClippingTriangulatesConcavePolygons) {
  // An L shape: six vertices, four triangles, total area 3.
  std::vector<Vec3> l{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  auto triangles = triangulate(l, newell_normal(l));
  ASSERT_EQ(triangles.size(), 4u);
  double sum = 0;
  for (auto t : triangles) {
    Polygon tri = make_triangle(l[t[0]], l[t[1]], l[t[2]]);
    EXPECT_GT(unit_normal(tri).z, 0);
    sum += area(tri);
  }
  EXPECT_NEAR(sum, 3, 1e-12);
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

TEST(PolygonCrossing, FindsABowTieButNotTheSeamAroundAHole) {
  const Vec3 up{0, 0, 1};
  const std::vector<Vec3> bow_tie{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(crossing_edges(bow_tie, up), (std::array<int, 2>{0, 2}));
  // MGF's hole: the outline, a seam in to the hole, the hole the other way round, the seam back.
  const std::vector<Vec3> holed{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, {0, 0, 0},
                                {1, 1, 0}, {1, 3, 0}, {3, 3, 0}, {3, 1, 0}, {1, 1, 0}};
  EXPECT_EQ(crossing_edges(holed, up), (std::array<int, 2>{-1, -1}));
  const std::vector<Vec3> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_EQ(crossing_edges(square, up), (std::array<int, 2>{-1, -1}));
}

}  // namespace
}  // namespace hrad
