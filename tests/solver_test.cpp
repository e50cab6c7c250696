// The solver against closed forms: the furnace, energy balance, an emitter over a floor; the
// information quantities' inequalities; hard geometry; reproducibility across threads.

#include "solver/solver.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "solver/fields.h"
#include "solver/form_factor.h"
#include "solver/ray_caster.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::rectangle;

const std::vector<std::string> all_oracles = {"tp", "ks", "rs", "ti", "is", "mi", "uniform", "none"};

Scene furnace(double rho, double emission) {
  std::vector<test::TestFace> faces;
  for (const Polygon& p : test::cube_faces(1)) faces.push_back({p, {rho, rho, rho}, {emission, emission, emission}});
  return test::make_scene(faces, true);
}

SolveOptions options_for(const std::string& oracle, int target) {
  SolveOptions o;
  o.oracle = oracle;
  o.target_elements = target;
  return o;
}

void expect_finite(const Solution& s) {
  for (const Element& e : s.hierarchy.elements) {
    ASSERT_TRUE(std::isfinite(e.radiosity.r) && std::isfinite(e.radiosity.g) && std::isfinite(e.radiosity.b));
  }
  for (const Link& l : s.links) {
    ASSERT_TRUE(std::isfinite(l.form_factor) && std::isfinite(l.delta) && std::isfinite(l.entropy));
  }
}

class EveryOracle : public testing::TestWithParam<std::string> {};

TEST_P(EveryOracle, FurnaceGivesEOverOneMinusRho) {
  for (double rho : {0.5, 0.9}) {
    Scene scene = furnace(rho, 1);
    RayCaster caster(scene);
    Solution s = solve(scene, caster, options_for(GetParam(), 300));
    expect_finite(s);
    EXPECT_GT(s.stats.leaves, GetParam() == "none" ? 5 : 100);
    const double exact = 1 / (1 - rho);
    double worst = 0;
    for (const Element& e : s.hierarchy.elements)
      if (e.is_leaf()) worst = std::max(worst, std::fabs(e.radiosity.g / exact - 1));
    EXPECT_LT(worst, 0.005) << "rho " << rho;
  }
}

TEST_P(EveryOracle, ClosedSceneAbsorbsWhatItEmits) {
  // A closed box with one emitting face and a black one: absorption must balance emission.
  std::vector<test::TestFace> faces;
  auto cube = test::cube_faces(1);
  for (size_t i = 0; i < cube.size(); ++i)
    faces.push_back({cube[i], i == 1 ? Rgb{} : Rgb{0.7, 0.5, 0.3}, i == 3 ? Rgb{5, 5, 5} : Rgb{}});
  Scene scene = test::make_scene(faces, true);
  RayCaster caster(scene);
  Solution s = solve(scene, caster, options_for(GetParam(), 300));
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(s.stats.absorbed[c] / s.stats.emitted[c], 1, 0.01) << "channel " << c << " leaves " << s.stats.leaves;
}

TEST_P(EveryOracle, SquareEmitterOverAFloorMatchesTheExactFormFactor) {
  // Floor 4 x 4 (rho 0.5) under a 1 x 1 emitter at height 1 (rho 0): B = 0.5 * E * F(x, light).
  Scene scene = test::make_scene({{rectangle(2, 0, -2, 2, -2, 2), {0.5, 0.5, 0.5}, {}},
                                  {rectangle(2, 1, -0.5, 0.5, -0.5, 0.5, true), {}, {1, 1, 1}}},
                                 true);
  RayCaster caster(scene);
  Solution s = solve(scene, caster, options_for(GetParam(), 400));
  const Surface& light = scene.patches[1];
  double worst = 0, largest = 0;
  for (const Element& e : s.hierarchy.elements) {
    if (!e.is_leaf() || e.surface.patch != 0) continue;
    // The exact leaf average of F(x, light), by a fine midpoint rule.
    double exact = 0;
    const int n = 8;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        exact += point_to_polygon(sample_point(e.surface.shape, (a + 0.5) / n, (b + 0.5) / n), e.surface.normal, light);
    exact *= 0.5 / (n * n);
    worst = std::max(worst, std::fabs(e.radiosity.r - exact));
    largest = std::max(largest, exact);
  }
  EXPECT_LT(worst, 0.02 * largest);
}

TEST_P(EveryOracle, CornellBoxAtTheIssuesBudget) {
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  Solution s = solve(scene, caster, options_for(GetParam(), 1000));
  expect_finite(s);
  if (GetParam() != "none" && GetParam() != "uniform") {
    EXPECT_NEAR(s.stats.leaves, 1000, 30);
  }
  // Open at the front: some power escapes, none is created.
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(s.stats.escaped[c], 0);
    EXPECT_LT(s.stats.absorbed[c], s.stats.emitted[c]);
  }
  if (GetParam() == "none" || GetParam() == "uniform") return;
  // The row corrections (rows.h) rest on the unoccluded form factor of an element being the
  // area average of its leaves': a cubature that misses the part of an element in front of a
  // source (all its samples behind the source's plane) breaks that, and with it the leaves'
  // shares of what the element gathers.
  const Hierarchy& h = s.hierarchy;
  double worst = 0;
  for (const Link& l : s.links) {
    if (h.elements[l.receiver].is_leaf()) continue;
    const Surface& source = h.elements[l.source].surface;
    const Surface& element = h.elements[l.receiver].surface;
    double leaves = 0;
    for (std::vector<int> open{l.receiver}; !open.empty();) {
      const int e = open.back();
      open.pop_back();
      const Element& el = h.elements[e];
      if (el.is_leaf())
        leaves += unoccluded_form_factor(el.surface, source, 1e-2).value * el.surface.area / element.area;
      else
        for (int c = el.first_child; c < el.first_child + 4; ++c) open.push_back(c);
    }
    const double own = unoccluded_form_factor(element, source, 1e-2).value;
    worst = std::max(worst, std::fabs(leaves - own) / std::max(own, 1e-3));
  }
  // The cubature's tolerance is 1%: measured 0.5-1.1%; 2-4% before the first comparison next to
  // the source was of more samples, 0.1 to 190 before the part behind the source was cut off.
  EXPECT_LT(worst, 0.03);
}

INSTANTIATE_TEST_SUITE_P(Oracles, EveryOracle, testing::ValuesIn(all_oracles),
                         [](const auto& info) { return info.param; });

TEST(Information, InequalitiesOnEveryLink) {
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  double previous = -1;
  for (double eps : {1e-2, 1e-3, 1e-4}) {
    SolveOptions o;
    o.oracle = "mi";
    o.eps = eps;
    Solution s = solve(scene, caster, o);
    for (const Link& l : s.links) {
      ASSERT_GE(l.delta, 0);
      ASSERT_GE(l.entropy, 0);
    }
    EXPECT_GE(s.stats.mutual_information, previous) << "I_dv fell as epsilon fell to " << eps;
    // I_v is estimated from the scene alone, by rays: an upper bound within its error.
    EXPECT_GT(s.stats.continuous_mi_error, 0);
    EXPECT_LT(s.stats.continuous_mi_error, 0.01 * s.stats.continuous_mi);
    EXPECT_LE(s.stats.mutual_information, s.stats.continuous_mi + 4 * s.stats.continuous_mi_error);
    previous = s.stats.mutual_information;
  }
}

TEST(Information, DeltaIsSymmetricForAMirroredPair) {
  // Two facing unit squares at distance 0.5: delta_ij (15) is symmetric in i and j, so the two
  // links' estimates agree within their Monte Carlo error, measured over independent seeds.
  Scene scene = test::make_scene({{rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {1, 1, 1}},
                                  {rectangle(2, 0.5, 0, 1, 0, 1, true), {0.5, 0.5, 0.5}, {}}},
                                 true);
  RayCaster caster(scene);
  const int seeds = 20;
  std::vector<double> difference;
  double mean_delta = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    SolveOptions o;
    o.oracle = "none";
    o.seed = seed;
    o.transport_samples = 100;
    Solution s = solve(scene, caster, o);
    ASSERT_EQ(s.links.size(), 2u);
    const Link& a = s.links[0];
    const Link& b = s.links[1];
    ASSERT_EQ(a.receiver, b.source);
    difference.push_back(a.delta - b.delta);
    mean_delta += (a.delta + b.delta) / (2 * seeds);
  }
  double mean = 0, variance = 0;
  for (double d : difference) mean += d / seeds;
  for (double d : difference) variance += (d - mean) * (d - mean) / (seeds - 1);
  const double standard_error = std::sqrt(variance / seeds);
  EXPECT_GT(mean_delta, 0);
  EXPECT_LT(standard_error, 0.2 * mean_delta);  // a meaningful check
  EXPECT_LT(std::fabs(mean), 4 * standard_error);
}

// The fields are made once a solution is final, not after every pass that guides refinement:
// with and without row corrections, and for each pass an observer sees, they are those of the
// solution as it stands.
TEST(Information, EverySolutionCarriesTheFieldsOfItsOwnLinks) {
  const Scene scene = test::cornell_box();
  RayCaster caster(scene);
  auto expect_own_fields = [&](const Solution& s, const std::string& what) {
    Solution again = s;
    compute_fields(scene, again, s.stats.eps, s.leaf_light);
    ASSERT_EQ(s.fields.size(), s.hierarchy.elements.size()) << what;
    for (size_t e = 0; e < s.fields.size(); ++e) {
      ASSERT_EQ(s.fields[e].entropy, again.fields[e].entropy) << what << ", element " << e;
      ASSERT_EQ(s.fields[e].mutual_information, again.fields[e].mutual_information) << what << ", element " << e;
      ASSERT_EQ(s.fields[e].oracle, again.fields[e].oracle) << what << ", element " << e;
    }
    EXPECT_EQ(s.stats.entropy, again.stats.entropy) << what;
    EXPECT_GT(s.stats.entropy, 0) << what;
  };
  for (const bool correct_rows : {true, false}) {
    SolveOptions o;
    o.oracle = "mi";
    o.target_elements = 300;
    o.correct_rows = correct_rows;
    int observed = 0;
    const Solution s = solve(scene, caster, o, {}, [&](const Solution& pass) {
      expect_own_fields(pass, "pass " + std::to_string(++observed));
    });
    EXPECT_GT(observed, 2);
    expect_own_fields(s, correct_rows ? "corrected" : "uncorrected");
    expect_own_fields(solve(scene, caster, o), correct_rows ? "corrected, unobserved" : "uncorrected, unobserved");
  }
}

TEST(Reproducibility, OneAndTwoThreadsGiveIdenticalResults) {
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "mi";
  o.eps = 3e-4;
  auto run = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    return solve(scene, caster, o);
  };
  Solution one = run(1), two = run(2);
  ASSERT_EQ(one.hierarchy.elements.size(), two.hierarchy.elements.size());
  ASSERT_EQ(one.links.size(), two.links.size());
  for (size_t e = 0; e < one.hierarchy.elements.size(); ++e) {
    const Rgb &a = one.hierarchy.elements[e].radiosity, &b = two.hierarchy.elements[e].radiosity;
    ASSERT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b) << "element " << e;
  }
  EXPECT_EQ(one.stats.mutual_information, two.stats.mutual_information);
}

}  // namespace
}  // namespace hrad
