#include "solver/polygon.h"

#include <gtest/gtest.h>

#include "solver/random.h"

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
