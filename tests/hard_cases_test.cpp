// The solver on geometry that breaks naive radiosity: unbounded kernels at shared edges and
// contacts, slivers, huge area ratios, coplanar overlaps, and reflectance close to 1. Each run
// must stay finite, stop refining at the minimum area, and deliver the power a closed form says.

#include <gtest/gtest.h>

#include <cmath>

#include "solver/form_factor.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/closed_forms.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::rectangle;

constexpr double min_area = 1e-3;

SolveOptions deep(const std::string& oracle) {
  SolveOptions o;
  o.oracle = oracle;
  o.eps = 1e-4;
  o.min_area = min_area;
  return o;
}

// Power each input face absorbs (green channel), from its leaves' irradiance: contacts may
// have cut a face into several patches.
std::vector<double> absorbed_by_face(const Scene& scene, const Solution& s) {
  std::vector<double> absorbed(scene.input_faces, 0);
  for (const Element& e : s.hierarchy.elements) {
    if (!e.is_leaf()) continue;
    const Patch& patch = scene.patches[e.surface.patch];
    const double rho = scene.material(patch).reflectance.g;
    absorbed[patch.face] += (1 - rho) * e.irradiance.g * e.surface.area;
  }
  return absorbed;
}

// The integral of F(x, source) over a receiver, by a fine midpoint rule: the power a unit
// emitter source delivers to it.
double delivered(const Surface& receiver, const Surface& source) {
  const int n = 96;
  double sum = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      sum += point_to_polygon(sample_point(receiver.shape, (a + 0.5) / n, (b + 0.5) / n), receiver.normal, source);
  return sum * receiver.area / (n * n);
}

void expect_sound(const Scene& scene, const Solution& s) {
  for (const Element& e : s.hierarchy.elements)
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(e.radiosity[c]) && std::isfinite(e.irradiance[c]));
  for (const Link& l : s.links)
    ASSERT_TRUE(std::isfinite(l.form_factor) && std::isfinite(l.entropy) && std::isfinite(l.delta) &&
                std::isfinite(l.oracle));
  // No element was split below the minimum area, and every link still asking for refinement
  // is stopped by it.
  const double min_split = min_area * scene.total_area;
  for (const Element& e : s.hierarchy.elements) {
    const double parent_area = e.parent >= 0 ? s.hierarchy.elements[e.parent].surface.area : INFINITY;
    ASSERT_GT(parent_area, min_split);
  }
  for (const Link& l : s.links) {
    if (l.oracle < s.stats.eps) continue;
    ASSERT_LE(s.hierarchy.elements[l.receiver].surface.area, min_split);
    ASSERT_LE(s.hierarchy.elements[l.source].surface.area, min_split);
  }
  for (int c = 0; c < 3; ++c) EXPECT_LE(s.stats.absorbed[c], s.stats.emitted[c] * (1 + 1e-3));
}

class HardCase : public testing::TestWithParam<std::string> {};

TEST_P(HardCase, PerpendicularPatchesSharingAnEdge) {
  // A 1 x 1 emitting wall standing on the edge of a 1 x 1 floor: the kernel is unbounded along
  // the edge, and the floor receives E * F(wall, floor) = 0.2000 (rho 0.5: absorbs half).
  Scene scene = test::make_scene(
      {{rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}}, {rectangle(0, 0, 0, 1, 0, 1), {}, {1, 1, 1}}}, true);
  RayCaster caster(scene);
  Solution s = solve(scene, caster, deep(GetParam()));
  expect_sound(scene, s);
  EXPECT_NEAR(absorbed_by_face(scene, s)[0], 0.5 * test::perpendicular_rectangles(1, 1, 1), 0.01 * 0.1);
}

TEST_P(HardCase, SliverTriangleOfAspectOneToTenThousand) {
  const Polygon sliver = make_triangle({0, 0, 0}, {1, 0, 0}, {0.5, 1e-4, 0});
  Scene scene =
      test::make_scene({{sliver, {0.5, 0.5, 0.5}, {}}, {rectangle(2, 1, 0, 1, -0.5, 0.5, true), {}, {1, 1, 1}}}, true);
  RayCaster caster(scene);
  Solution s = solve(scene, caster, deep(GetParam()));
  expect_sound(scene, s);
  const double exact = 0.5 * delivered(scene.patches[0], scene.patches[1]);
  EXPECT_NEAR(absorbed_by_face(scene, s)[0], exact, 0.01 * exact);
}

TEST_P(HardCase, EmitterTouchingItsReceiver) {
  // The wall's bottom edge lies inside the floor, which extends behind it in the dark.
  Scene scene = test::make_scene(
      {{rectangle(2, 0, -1, 1, 0, 1), {0.5, 0.5, 0.5}, {}}, {rectangle(0, 0, 0, 1, 0, 1), {}, {1, 1, 1}}}, true);
  RayCaster caster(scene);
  Solution s = solve(scene, caster, deep(GetParam()));
  expect_sound(scene, s);
  EXPECT_NEAR(absorbed_by_face(scene, s)[0], 0.5 * test::perpendicular_rectangles(1, 1, 1), 0.01 * 0.1);
  for (const Element& e : s.hierarchy.elements) {
    if (e.is_leaf() && scene.patches[e.surface.patch].face == 0 && e.surface.centroid.x < 0) {
      EXPECT_EQ(e.irradiance.g, 0);
    }
  }
}

TEST_P(HardCase, AreasDifferingByTenToTheEight) {
  // A 1e-4 x 1e-4 emitter 1 above a 1 x 1 floor: it is a differential area for the floor.
  Scene scene = test::make_scene({{rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}},
                                  {rectangle(2, 1, 0.5, 0.5001, 0.5, 0.5001, true), {}, {1, 1, 1}}},
                                 true);
  RayCaster caster(scene);
  Solution s = solve(scene, caster, deep(GetParam()));
  expect_sound(scene, s);
  const Surface& light = scene.patches[1];
  const double exact = 0.5 * light.area * point_to_polygon(light.centroid, light.normal, scene.patches[0]);
  EXPECT_NEAR(absorbed_by_face(scene, s)[0], exact, 0.01 * exact);
}

TEST_P(HardCase, CoplanarOverlappingPatches) {
  // Two floors overlapping in the same plane: neither shadows nor lights the other.
  Scene scene = test::make_scene({{rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}},
                                  {rectangle(2, 0, 0.5, 1.5, 0, 1), {0.5, 0.5, 0.5}, {}},
                                  {rectangle(2, 1, 0.25, 1.25, 0, 1, true), {}, {1, 1, 1}}},
                                 true);
  RayCaster caster(scene);
  Solution s = solve(scene, caster, deep(GetParam()));
  expect_sound(scene, s);
  const auto absorbed = absorbed_by_face(scene, s);
  const Patch& light = scene.patches.back();
  ASSERT_EQ(light.face, 2);
  for (int face : {0, 1}) {
    double exact = 0;
    for (const Patch& p : scene.patches)
      if (p.face == face) exact += 0.5 * delivered(p, light);
    EXPECT_NEAR(absorbed[face], exact, 0.01 * exact) << "floor " << face;
  }
}

TEST_P(HardCase, ClosedBoxWithReflectanceNinetyNinePercent) {
  std::vector<test::TestFace> faces;
  const auto cube = test::cube_faces(1);
  for (size_t i = 0; i < cube.size(); ++i)
    faces.push_back({cube[i], {0.99, 0.99, 0.99}, i == 4 ? Rgb{1, 1, 1} : Rgb{}});
  Scene scene = test::make_scene(faces, true);
  RayCaster caster(scene);
  SolveOptions o = deep(GetParam());
  o.eps = 1e-2;  // radiosity is about 17: a coarser mesh keeps the 1000-odd iterations quick
  o.max_iterations = 5000;
  Solution s = solve(scene, caster, o);
  expect_sound(scene, s);
  EXPECT_TRUE(s.stats.converged);
  EXPECT_NEAR(s.stats.absorbed.g / s.stats.emitted.g, 1, 0.01);
  // Mean radiosity: what 0.01 of absorption must balance, sum A B = (A_T E_mean + ...) / (1 - rho).
  double power = 0;
  for (const Element& e : s.hierarchy.elements)
    if (e.is_leaf()) power += e.radiosity.g * e.surface.area;
  EXPECT_NEAR(power, 1 / (1 - 0.99), 0.01 / (1 - 0.99));

  // Cut short, the iteration stops below the answer and says so; it never diverges.
  o.max_iterations = 20;
  Solution cut = solve(scene, caster, o);
  EXPECT_FALSE(cut.stats.converged);
  EXPECT_NE(describe(cut.stats).find("NOT CONVERGED"), std::string::npos);
  for (const Element& e : cut.hierarchy.elements) ASSERT_LE(e.radiosity.g, 1 / (1 - 0.99));
}

INSTANTIATE_TEST_SUITE_P(Oracles, HardCase, testing::Values("tp", "ks", "rs", "ti", "is", "mi"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace hrad
