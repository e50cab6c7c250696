#include "solver/reconstruction.h"

#include <gtest/gtest.h>

#include <functional>

namespace hrad {
namespace {

std::vector<Vec3> square(double x0, double y0, double size) {
  return {{x0, y0, 0}, {x0 + size, y0, 0}, {x0 + size, y0 + size, 0}, {x0, y0 + size, 0}};
}

Vec3 centroid_of(const std::vector<Vec3>& corners) {
  if (corners.size() == 4) return (corners[0] + corners[2]) * 0.5;  // the squares
  return (corners[0] + corners[1] + corners[2]) / 3.0;
}

// A 4 x 4 face of unit squares on z = 0, one cut in four (T-vertices around it), one in two
// triangles, each leaf valued by `field` at its centroid.
std::vector<LeafValue> mixed_face(const std::function<Rgb(const Vec3&)>& field) {
  std::vector<LeafValue> leaves;
  auto add = [&](std::vector<Vec3> corners) { leaves.push_back({corners, 0, -1, field(centroid_of(corners))}); };
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      if (i == 1 && j == 1) {
        for (double dx : {0.0, 0.5})
          for (double dy : {0.0, 0.5}) add(square(i + dx, j + dy, 0.5));
      } else if (i == 2 && j == 2) {
        add({{2, 2, 0}, {3, 2, 0}, {3, 3, 0}});
        add({{2, 2, 0}, {3, 3, 0}, {2, 3, 0}});
      } else {
        add(square(i, j, 1));
      }
    }
  return leaves;
}

TEST(Reconstruction, ALinearFieldIsReproducedExactly) {
  auto field = [](const Vec3& x) { return Rgb{1 + 0.3 * x.x + 0.2 * x.y, 2 - 0.1 * x.x + 0.4 * x.y, 3 + 0.05 * x.x}; };
  const std::vector<LeafValue> leaves = mixed_face(field);
  const std::vector<LinearLeaf> fits = linear_fits(leaves, 1e-9);
  ASSERT_EQ(fits.size(), leaves.size());
  for (size_t k = 0; k < leaves.size(); ++k)
    for (const Vec3& corner : leaves[k].corners) {
      const Rgb b = evaluate(fits[k], leaves[k].radiosity, corner), exact = field(corner);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(b[c], exact[c], 1e-9) << "leaf " << k << " channel " << c;
    }
}

TEST(Reconstruction, NeverNegativeNextToADarkRegion) {
  // Dark left of x = 2, bright right of it: the dark leaves' least-squares slopes point up
  // towards the bright ones, and unlimited they would go below 0 at their far corners.
  const std::vector<LeafValue> leaves = mixed_face([](const Vec3& x) {
    return x.x < 2 ? Rgb{0.01, 0.01, 0.01} : Rgb{1, 1, 1};
  });
  const std::vector<LinearLeaf> fits = linear_fits(leaves, 1e-9);
  int sloped = 0;
  for (size_t k = 0; k < leaves.size(); ++k) {
    for (const Vec3& corner : leaves[k].corners) EXPECT_GE(evaluate(fits[k], leaves[k].radiosity, corner).g, -1e-12);
    sloped += fits[k].gradient[1].x > 0;
  }
  EXPECT_GT(sloped, 0);  // the step is still seen, within the leaves beside it
}

TEST(Reconstruction, NeitherOtherFacesNorTheOtherSideEnter) {
  // A floor of constant radiosity along a wall whose radiosity rises with height, and a back
  // side under the floor (same face, opposite normal) twice as bright: the floor stays flat.
  std::vector<LeafValue> leaves;
  for (int i = 0; i < 3; ++i) {
    leaves.push_back({square(i, 0, 1), 0, -1, Rgb{1, 1, 1}});
    const std::vector<Vec3> front = square(i, 0, 1);
    leaves.push_back({{front[3], front[2], front[1], front[0]}, 0, -1, Rgb{2, 2, 2}});  // the underside
    for (int h = 0; h < 3; ++h)                                                         // the wall y = 0, facing +y
      leaves.push_back(
          {{{double(i), 0, double(h)}, {double(i), 0, h + 1.0}, {i + 1.0, 0, h + 1.0}, {i + 1.0, 0, double(h)}},
           1,
           -1,
           Rgb{1.0 + h, 1.0 + h, 1.0 + h}});
  }
  const std::vector<LinearLeaf> fits = linear_fits(leaves, 1e-9);
  for (size_t k = 0; k < leaves.size(); ++k) {
    const double slope = length(fits[k].gradient[0]);
    if (leaves[k].face == 0)
      EXPECT_NEAR(slope, 0, 1e-12) << "floor leaf " << k;
    else
      EXPECT_NEAR(fits[k].gradient[0].z, 1, 1e-9) << "wall leaf " << k;
  }
}

TEST(Reconstruction, APieceUnderAnotherFaceAndThoseAroundItAreApart) {
  // The middle square of a 3 x 3 face lies under a light that emits into the gap (covered_by 7),
  // fifty times as bright as the rest: neither side's fits see the other.
  std::vector<LeafValue> leaves;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const bool covered = i == 1 && j == 1;
      leaves.push_back({square(i, j, 1), 0, covered ? 7 : -1, covered ? Rgb{50, 50, 50} : Rgb{1, 1, 1}});
    }
  const std::vector<LinearLeaf> fits = linear_fits(leaves, 1e-9);
  for (size_t k = 0; k < leaves.size(); ++k) EXPECT_NEAR(length(fits[k].gradient[1]), 0, 1e-12) << "leaf " << k;
  leaves[4].covered_by = -1;  // one surface: the step is seen
  EXPECT_GT(length(linear_fits(leaves, 1e-9)[3].gradient[1]), 1);
}

}  // namespace
}  // namespace hrad
