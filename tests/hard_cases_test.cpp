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

TEST_P(HardCase, ABoxPushedThroughTheFloor) {
  // A closed room, and a box that reaches through its floor: the floor inside the box and the
  // box below the floor get no light. The room loses no power and creates none.
  std::vector<test::TestFace> faces;
  const auto cube = test::cube_faces(1);
  for (size_t i = 0; i < cube.size(); ++i) faces.push_back({cube[i], {0.5, 0.5, 0.5}, {}});
  faces.push_back({rectangle(2, 0.999, 0.4, 0.6, 0.4, 0.6, true), {}, {1, 1, 1}});
  for (const Polygon& side : {rectangle(0, 0.3, 0.3, 0.5, -0.1, 0.2, true), rectangle(0, 0.5, 0.3, 0.5, -0.1, 0.2),
                              rectangle(1, 0.3, -0.1, 0.2, 0.3, 0.5, true), rectangle(1, 0.5, -0.1, 0.2, 0.3, 0.5),
                              rectangle(2, 0.2, 0.3, 0.5, 0.3, 0.5), rectangle(2, -0.1, 0.3, 0.5, 0.3, 0.5, true)})
    faces.push_back({side, {0.5, 0.5, 0.5}, {}});
  Scene scene = test::make_scene(faces, true);
  // Hidden, and left out: the floor inside the box, and the ceiling above the light (0.2 x 0.2
  // each). The box below the floor looks into the open, and gets nothing.
  EXPECT_NEAR(scene.contacts.hidden_area, 0.08, 0.004);
  RayCaster caster(scene);
  SolveOptions o = deep(GetParam());
  o.eps = 1e-3;
  const Solution s = solve(scene, caster, o);
  expect_sound(scene, s);
  EXPECT_NEAR(s.stats.absorbed.g / s.stats.emitted.g, 1, 0.02);
  for (const Element& e : s.hierarchy.elements) {
    if (e.is_leaf() && e.surface.centroid.z < 0) {
      EXPECT_EQ(e.irradiance.g, 0) << "below the floor";
    }
  }
}

TEST_P(HardCase, AnEmitterFacingAwayFromEverything) {
  // It faces up into the open; the floor lies below it. All its power escapes.
  Scene scene = test::make_scene(
      {{rectangle(2, 0, -1, 1, -1, 1), {0.5, 0.5, 0.5}, {}}, {rectangle(2, 0.5, -0.1, 0.1, -0.1, 0.1), {}, {1, 1, 1}}},
      true);
  RayCaster caster(scene);
  const Solution s = solve(scene, caster, deep(GetParam()));
  expect_sound(scene, s);
  EXPECT_EQ(s.stats.absorbed.g, 0);
  EXPECT_EQ(s.stats.escaped.g, s.stats.emitted.g);
  // Asked for a leaf count, it says why there is nothing to refine.
  SolveOptions target = deep(GetParam());
  target.target_elements = 1000;
  EXPECT_NE(test::message_of([&] { solve(scene, caster, target); }).find("asks for no refinement"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Oracles, HardCase, testing::Values("tp", "ks", "rs", "ti", "is", "mi"),
                         [](const auto& info) { return info.param; });

// The Cornell box scaled by `factor` (its emission per unit area kept), through the same path
// as the unscaled one.
Scene scaled_cornell_box(double factor) {
  const Scene box = test::cornell_box();
  std::vector<test::TestFace> faces;
  for (const Patch& p : box.patches) {
    Polygon shape = p.shape;
    for (int k = 0; k < shape.count; ++k) shape.vertex[k] = shape.vertex[k] * factor;
    const Material& m = box.material(p);
    faces.push_back({shape, m.reflectance, m.emission});
  }
  return test::make_scene(faces, true);
}

TEST(HardCases, TheCornellBoxAMillionTimesSmallerOrLargerHasTheSameAnswer) {
  const Scene unit = scaled_cornell_box(1);
  const RayCaster unit_caster(unit);
  SolveOptions o;
  o.oracle = "tp";
  o.information_samples = 0;
  o.eps = 40;  // about 1,500 leaves
  const Solution reference = solve(unit, unit_caster, o);
  for (const double factor : {1e-6, 1e6}) {
    const Scene scene = scaled_cornell_box(factor);
    ASSERT_EQ(scene.patches.size(), unit.patches.size()) << factor;
    const RayCaster caster(scene);
    SolveOptions scaled = o;
    scaled.eps = o.eps * factor * factor;  // TP's value is a power: it scales with area
    const Solution s = solve(scene, caster, scaled);
    EXPECT_EQ(s.stats.leaves, reference.stats.leaves) << factor;
    // Radiosity is power per area: the same at every scale.
    for (size_t p = 0; p < unit.patches.size(); ++p)
      EXPECT_NEAR(s.hierarchy.elements[p].radiosity.g, reference.hierarchy.elements[p].radiosity.g,
                  1e-3 * reference.hierarchy.elements[p].radiosity.g + 1e-9)
          << "patch " << p << " at scale " << factor;
  }
}

TEST(HardCases, TenThousandTinyTrianglesAroundTheEmitter) {
  // A closed room whose ceiling is 10,368 small triangles around an emitter hanging below it (the
  // 200-odd right above it, which no light reaches, are left out).
  // hmcr, whose cost grows with its rays, solves it; link HR without clustering refuses it with
  // the reason. The floor gets what it gets under a ceiling of one quad, to the rays' noise.
  auto room = [](bool tiny) {
    std::vector<test::TestFace> faces;
    const auto cube = test::cube_faces(1);
    for (size_t i = 0; i < cube.size(); ++i)
      if (i != 5 || !tiny) faces.push_back({cube[i], {0.5, 0.5, 0.5}, {}});
    if (tiny) {
      const int n = 72;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const Vec3 p{double(a) / n, double(b) / n, 1}, q{double(a + 1) / n, double(b + 1) / n, 1};
          faces.push_back({make_triangle(p, {p.x, q.y, 1}, q), {0.5, 0.5, 0.5}, {}});
          faces.push_back({make_triangle(p, q, {q.x, p.y, 1}), {0.5, 0.5, 0.5}, {}});
        }
    }
    faces.push_back({rectangle(2, 0.99, 0.4, 0.6, 0.4, 0.6, true), {}, {1, 1, 1}});
    return test::make_scene(faces, true);
  };
  const Scene tiny = room(true), plain = room(false);
  ASSERT_GE(tiny.patches.size(), 10000u);
  SolveOptions o;
  o.method = "hmcr";
  o.oracle = "tp";  // the oracle is not what is tried here; TP casts no lines of its own
  o.information_samples = 0;
  o.target_elements = 2000;
  o.rays = 200000;
  auto floor_power = [&](const Scene& scene) {
    const RayCaster caster(scene);
    const Solution s = solve(scene, caster, o);
    for (const Element& e : s.hierarchy.elements)
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(e.radiosity[c]));
    EXPECT_NEAR(s.stats.absorbed.g / s.stats.emitted.g, 1, 0.01);
    double power = 0;
    for (const Element& e : s.hierarchy.elements)
      if (e.is_leaf() && e.surface.normal.z > 0.5) power += e.irradiance.g * e.surface.area;
    return power;
  };
  const double expected = floor_power(plain);
  EXPECT_NEAR(floor_power(tiny), expected, 0.02 * expected);
  const RayCaster caster(tiny);
  SolveOptions hr;
  hr.oracle = "tp";
  hr.eps = 1e-3;
  EXPECT_NE(test::message_of([&] { solve(tiny, caster, hr); }).find("more than 100000 (--max-initial-links)"),
            std::string::npos);
}

}  // namespace
}  // namespace hrad
