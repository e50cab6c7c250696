// The row corrections (solver/hr/rows.h) where they matter most: at a corner, whose leaves see
// the adjacent wall far more than their ancestors do on average.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::rectangle;

// A room's corner: a back wall (x = 0) meeting a side wall (y = 0) and a floor, lit by a small
// square light under the ceiling.
Scene corner() {
  const Rgb grey{0.6, 0.6, 0.6};
  return test::make_scene({{rectangle(0, 0, 0, 1, 0, 1), grey, {}},
                           {rectangle(1, 0, 0, 1, 0, 1, false), grey, {}},
                           {rectangle(2, 0, 0, 1, 0, 1), grey, {}},
                           {rectangle(2, 1, 0.4, 0.6, 0.4, 0.6, true), {}, {10, 10, 10}}},
                          true);
}

// The radiosity of the back wall's leaves met along a line `offset` from its edge with the
// side wall, bottom to top, one value per leaf.
std::vector<double> along_the_edge(const Scene& scene, const Solution& s, double offset) {
  std::vector<double> values;
  int last = -1;
  for (int k = 0; k < 2000; ++k) {
    const double y = offset, z = 0.1 + 0.7 * (k + 0.5) / 2000;
    for (int e = 0; e < static_cast<int>(s.hierarchy.elements.size()); ++e) {
      const Element& el = s.hierarchy.elements[e];
      if (!el.is_leaf() || scene.patches[el.surface.patch].face != 0) continue;
      double y0 = INFINITY, y1 = -INFINITY, z0 = INFINITY, z1 = -INFINITY;
      for (const Vec3& v : el.surface.shape.vertices())
        y0 = std::min(y0, v.y), y1 = std::max(y1, v.y), z0 = std::min(z0, v.z), z1 = std::max(z1, v.z);
      if (y < y0 || y >= y1 || z < z0 || z >= z1) continue;
      if (e != last) values.push_back(el.radiosity.g), last = e;
      break;
    }
  }
  return values;
}

// Root mean square of the second differences of consecutive values, over their mean.
double alternation(const std::vector<double>& v) {
  double sum = 0, mean = 0;
  for (double x : v) mean += x / v.size();
  for (size_t k = 1; k + 1 < v.size(); ++k) sum += std::pow(v[k - 1] - 2 * v[k] + v[k + 1], 2);
  return std::sqrt(sum / (v.size() - 2)) / mean;
}

TEST(RowCorrections, NoBeadsAlongACorner) {
  // Measured: 1.2% (KS), 1.6% (RS), 0.9% (MI), 0.7% (TI); without corrections 2.7-6.5% (the
  // steps between coarse and fine leaves); with one receiving ratio per ancestor instead of a
  // form factor per link, 7-40%, the leaves along the edge alternating by up to a factor of 4.
  Scene scene = corner();
  RayCaster caster(scene);
  for (std::string oracle : {"ks", "rs", "mi", "ti"}) {
    SolveOptions o;
    o.oracle = oracle;
    o.target_elements = 3000;
    Solution s = solve(scene, caster, o);
    const auto values = along_the_edge(scene, s, 0.002);
    ASSERT_GE(values.size(), 20u) << oracle << " did not refine along the edge";
    EXPECT_LT(alternation(values), 0.02) << oracle;
  }
}

}  // namespace
}  // namespace hrad
