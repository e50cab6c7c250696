// Hierarchical Monte Carlo radiosity against closed forms, against link HR on a fixed mesh, and
// its standard errors against its own spread over seeds.

#include "solver/hmcr/hmcr.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "solver/form_factor.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::rectangle;

SolveOptions hmcr(const std::string& oracle, std::uint64_t rays, int target = 0) {
  SolveOptions o;
  o.method = "hmcr";
  o.oracle = oracle;
  o.rays = rays;
  o.target_elements = target;
  o.information_samples = 1000;
  return o;
}

Scene furnace(double rho, double emission) {
  std::vector<test::TestFace> faces;
  for (const Polygon& p : test::cube_faces(1)) faces.push_back({p, {rho, rho, rho}, {emission, emission, emission}});
  return test::make_scene(faces, true);
}

// A 4 x 4 floor (rho 0.5) under a 1 x 1 emitter at height 1 (rho 0).
Scene emitter_over_floor() {
  return test::make_scene({{rectangle(2, 0, -2, 2, -2, 2), {0.5, 0.5, 0.5}, {}},
                           {rectangle(2, 1, -0.5, 0.5, -0.5, 0.5, true), {}, {1, 1, 1}}},
                          true);
}

// A closed box, coloured, one face emitting and one black; every face cut 2 x 2 in the input,
// so that a solution without refinement ("none") is a fixed mesh of 24 patches.
Scene closed_box() {
  std::vector<test::TestFace> faces;
  const auto cube = test::cube_faces(1);
  for (size_t i = 0; i < cube.size(); ++i)
    faces.push_back({cube[i], i == 1 ? Rgb{} : Rgb{0.7, 0.5, 0.3}, i == 3 ? Rgb{5, 5, 5} : Rgb{}});
  return cut_quads(test::make_scene(faces, true), 2);
}

// Link HR on the scene's patches as they are: with no occlusion, exact to its quadrature.
Solution link_hr_without_refinement(const Scene& scene, const RayCaster& caster) {
  SolveOptions hr;
  hr.oracle = "none";
  hr.quadrature_tolerance = 1e-5;
  hr.information_samples = 1000;
  return solve(scene, caster, hr);
}

std::vector<int> leaves_of(const Solution& s) {
  std::vector<int> leaves;
  for (int e = 0; e < static_cast<int>(s.hierarchy.elements.size()); ++e)
    if (s.hierarchy.elements[e].is_leaf()) leaves.push_back(e);
  return leaves;
}

class EveryHmcrOracle : public testing::TestWithParam<std::string> {};

TEST_P(EveryHmcrOracle, FurnaceWithinFourStandardErrors) {
  const double rho = 0.5, exact = 1 / (1 - rho);
  Scene scene = furnace(rho, 1);
  RayCaster caster(scene);
  const Solution s = solve(scene, caster, hmcr(GetParam(), 400000, 300));
  ASSERT_EQ(s.radiosity_stderr.size(), s.hierarchy.elements.size());
  double mean = 0, area = 0, worst = 0;
  for (int e : leaves_of(s)) {
    const Element& el = s.hierarchy.elements[e];
    const double z = (el.radiosity.g - exact) / s.radiosity_stderr[e].g;
    ASSERT_GT(s.radiosity_stderr[e].g, 0)
        << "leaf " << e << " level " << el.level << " of " << s.hierarchy.elements.size();
    worst = std::max(worst, std::fabs(z));
    mean += el.radiosity.g * el.surface.area, area += el.surface.area;
  }
  EXPECT_GT(s.stats.leaves, GetParam() == "none" ? 5 : 100);
  EXPECT_LT(worst, 4) << "leaves " << s.stats.leaves;
  EXPECT_NEAR(mean / area / exact, 1, 0.005);
}

TEST_P(EveryHmcrOracle, ClosedBoxAbsorbsWhatItEmits) {
  Scene scene = closed_box();
  RayCaster caster(scene);
  const Solution s = solve(scene, caster, hmcr(GetParam(), 300000, 300));
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(s.stats.absorbed[c] / s.stats.emitted[c], 1, 0.01) << "channel " << c << " leaves " << s.stats.leaves;
}

TEST_P(EveryHmcrOracle, EmitterOverAFloorMatchesTheExactFormFactor) {
  // B = 0.5 E F(leaf, light) on the floor. Where rays are deposited on the leaves themselves
  // (the fixed meshes of none and uniform) every leaf is within 4 standard errors of the exact
  // leaf average; under an oracle a deposit on a coarser element is its average, which the
  // leaf shows (the hierarchical approximation, bounded here by 2% of the brightest), while the
  // floor's total stays exact within 1%.
  Scene scene = emitter_over_floor();
  RayCaster caster(scene);
  const Solution s = solve(scene, caster, hmcr(GetParam(), 400000, 200));
  const Surface& light = scene.patches[1];
  const bool fixed_mesh = GetParam() == "none" || GetParam() == "uniform";
  int floor_leaves = 0;
  double worst = 0, brightest = 0, power = 0;
  for (int e : leaves_of(s)) {
    const Element& el = s.hierarchy.elements[e];
    if (el.surface.patch != 0) continue;
    ++floor_leaves;
    const double exact = 0.5 * unoccluded_form_factor(el.surface, light, 1e-5, 8).value;
    const double error = std::fabs(el.radiosity.g - exact) - 4 * s.radiosity_stderr[e].g;
    worst = std::max(worst, error);
    brightest = std::max(brightest, exact);
    power += el.radiosity.g * el.surface.area;
  }
  EXPECT_GT(floor_leaves, GetParam() == "none" ? 0 : 50);
  EXPECT_LE(worst, fixed_mesh ? 0 : 0.02 * brightest);
  const double exact_power = 0.5 * light.area * unoccluded_form_factor(light, scene.patches[0], 1e-6, 8).value;
  EXPECT_NEAR(power / exact_power, 1, 0.01);
}

// Depositing on the accepted receiver (Bekaert et al.) keeps the power and the mean, but a leaf
// below a coarse receiver shows the receiver's average: the hierarchical approximation, which
// in the furnace is the 10% that link HR's row corrections remove.
TEST(Hmcr, DepositOnTheAcceptedReceiverKeepsTheMeanNotTheLeaves) {
  const double exact = 2;
  Scene scene = furnace(0.5, 1);
  RayCaster caster(scene);
  SolveOptions o = hmcr("ti", 400000, 300);
  o.deposit = "accepted";
  const Solution s = solve(scene, caster, o);
  double mean = 0, area = 0, worst = 0;
  for (int e : leaves_of(s)) {
    const Element& el = s.hierarchy.elements[e];
    worst = std::max(worst, std::fabs(el.radiosity.g / exact - 1));
    mean += el.radiosity.g * el.surface.area, area += el.surface.area;
  }
  EXPECT_NEAR(mean / area / exact, 1, 0.005);
  EXPECT_GT(worst, 0.05) << "the approximation this mode keeps";
  EXPECT_LT(worst, 0.25);
}

INSTANTIATE_TEST_SUITE_P(Hmcr, EveryHmcrOracle, testing::Values("tp", "ks", "rs", "ti", "is", "mi", "uniform", "none"));

// On a fixed mesh (24 patches, no refinement, no occlusion: link HR's form factors are exact to
// its quadrature) the mean of 20 seeds agrees with link HR within the standard errors, and the
// error falls like 1/sqrt(rays).
TEST(Hmcr, UnbiasedAgainstLinkHrOnAFixedMesh) {
  Scene scene = closed_box();
  RayCaster caster(scene);
  const Solution exact = link_hr_without_refinement(scene, caster);
  const int patches = static_cast<int>(scene.patches.size());
  const int seeds = 20;
  std::vector<Rgb> mean(patches);
  std::vector<double> squared(patches, 0);  // of the luminance, for the seeds' spread
  double rms_few = 0, rms_many = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    SolveOptions o = hmcr("none", 20000);
    o.seed = static_cast<std::uint64_t>(seed);
    const Solution s = solve(scene, caster, o);
    for (int p = 0; p < patches; ++p) {
      mean[p] += s.hierarchy.elements[p].radiosity * (1.0 / seeds);
      squared[p] += std::pow(luminance(s.hierarchy.elements[p].radiosity), 2) / seeds;
      rms_few += std::pow(luminance(s.hierarchy.elements[p].radiosity - exact.hierarchy.elements[p].radiosity), 2);
    }
    o.rays = 320000;  // 16 x: the error should fall 4 x
    const Solution many = solve(scene, caster, o);
    for (int p = 0; p < patches; ++p)
      rms_many += std::pow(luminance(many.hierarchy.elements[p].radiosity - exact.hierarchy.elements[p].radiosity), 2);
  }
  for (int p = 0; p < patches; ++p) {
    const double y = luminance(mean[p]), spread = std::sqrt(std::max(0.0, squared[p] - y * y) / (seeds - 1));
    const double target = luminance(exact.hierarchy.elements[p].radiosity);
    EXPECT_LE(std::fabs(y - target), 4 * spread + 1e-4 * target) << "patch " << p;
  }
  const double ratio = std::sqrt(rms_few / rms_many);
  EXPECT_GT(ratio, 3) << "16 x the rays";
  EXPECT_LT(ratio, 5.5) << "16 x the rays";
}

// The reported standard error treats the rays as independent: with independent rays it is the
// spread of the estimate over seeds (within 30%); stratified rays spread less, so it is an
// upper bound there.
TEST(Hmcr, StandardErrorsMatchTheSpreadOverSeeds) {
  Scene scene = closed_box();
  RayCaster caster(scene);
  auto reported_over_spread = [&](bool stratified) {
    const int patches = static_cast<int>(scene.patches.size()), seeds = 20;
    std::vector<double> sum(patches, 0), squared(patches, 0), reported(patches, 0);
    for (int seed = 1; seed <= seeds; ++seed) {
      SolveOptions o = hmcr("none", 50000);
      o.stratified = stratified;
      o.seed = static_cast<std::uint64_t>(seed);
      const Solution s = solve(scene, caster, o);
      for (int p = 0; p < patches; ++p) {
        sum[p] += s.hierarchy.elements[p].radiosity.g;
        squared[p] += std::pow(s.hierarchy.elements[p].radiosity.g, 2);
        reported[p] += s.radiosity_stderr[p].g / seeds;
      }
    }
    double spread_total = 0, reported_total = 0;
    for (int p = 0; p < patches; ++p) {
      const double m = sum[p] / seeds;
      spread_total += std::sqrt(std::max(0.0, squared[p] / seeds - m * m) * seeds / (seeds - 1));
      reported_total += reported[p];
    }
    return reported_total / spread_total;
  };
  EXPECT_NEAR(reported_over_spread(false), 1, 0.3);
  EXPECT_GT(reported_over_spread(true), 1);
}

TEST(Hmcr, SameSeedSameResultOnOneAndTwoThreads) {
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return solve(scene, caster, hmcr("mi", 100000, 1500));
  };
  const Solution one = run(1), two = run(2);
  ASSERT_EQ(one.hierarchy.elements.size(), two.hierarchy.elements.size());
  for (size_t e = 0; e < one.hierarchy.elements.size(); ++e) {
    ASSERT_EQ(one.hierarchy.elements[e].radiosity.r, two.hierarchy.elements[e].radiosity.r) << e;
    ASSERT_EQ(one.hierarchy.elements[e].radiosity.b, two.hierarchy.elements[e].radiosity.b) << e;
    ASSERT_EQ(one.radiosity_stderr[e].g, two.radiosity_stderr[e].g) << e;
  }
  EXPECT_EQ(one.stats.eps, two.stats.eps);
}

TEST(Hmcr, SpendsTheBudgetInIncrementalThenRegularIterations) {
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  const Solution s = solve(scene, caster, hmcr("ti", 268500, 2000));
  EXPECT_EQ(s.stats.radiosity_rays, 268500u);
  EXPECT_GE(s.stats.incremental_iterations, 2);
  EXPECT_GE(s.stats.regular_iterations, 4);
  EXPECT_EQ(s.stats.iterations, s.stats.incremental_iterations + s.stats.regular_iterations);
  EXPECT_NEAR(s.stats.leaves, 2000, 60);
  EXPECT_EQ(s.stats.oracle_lines, 0u) << "TI casts no lines";
  const Solution ks = solve(scene, caster, hmcr("ks", 100000, 500));
  EXPECT_GT(ks.stats.oracle_lines, 0u);
  EXPECT_EQ(ks.stats.radiosity_rays, 100000u) << "oracle lines are counted apart";
}

TEST(Hmcr, MemoryGrowsWithElementsNotInteractions) {
  // The solution holds no links but the last iteration's accepted pairs; what the solver keeps
  // per element is its element and accumulators, and the pair cache's few entries.
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  const Solution s = solve(scene, caster, hmcr("tp", 268500, 3000));
  EXPECT_LT(static_cast<std::uint64_t>(s.stats.links), s.stats.radiosity_rays / 4);
  EXPECT_LT(sizeof(Element) + 7 * sizeof(Rgb) + 8 * 16, 1024u);
}

TEST(Hmcr, StratificationReducesTheError) {
  // Systematic sources and a lattice per source leaf against independent rays, same budget,
  // over 8 seeds each, on the fixed mesh against link HR.
  Scene scene = closed_box();
  RayCaster caster(scene);
  const Solution exact = link_hr_without_refinement(scene, caster);
  auto error = [&](bool stratified) {
    double sum = 0;
    for (int seed = 1; seed <= 8; ++seed) {
      SolveOptions o = hmcr("none", 20000);
      o.stratified = stratified;
      o.seed = static_cast<std::uint64_t>(seed);
      const Solution s = solve(scene, caster, o);
      for (size_t p = 0; p < scene.patches.size(); ++p)
        sum += std::pow(luminance(s.hierarchy.elements[p].radiosity - exact.hierarchy.elements[p].radiosity), 2);
    }
    return std::sqrt(sum);
  };
  EXPECT_LT(error(true), 0.8 * error(false));
}

TEST(Hmcr, RaySchedule) {
  const RaySchedule s = ray_schedule(268500);
  EXPECT_EQ(s.first_incremental, 268500u / 8);
  EXPECT_EQ(s.incremental_budget, 268500u * 3 / 8);
  EXPECT_EQ(s.regular_size, 268500u / 8);
}

// Through clusters (--clustering): every ray's pair starts from the root cluster's with itself
// and is accepted where the oracle allows, cluster ends included. The furnished room, TP at 1,500
// leaves, its power patch by patch against the same solve from patch pairs; each deposit rule.
class HmcrThroughClusters : public testing::TestWithParam<std::string> {};

TEST_P(HmcrThroughClusters, TheFurnishedRoomKeepsItsPowerPatchByPatch) {
  const Scene scene = test::furnished_room();
  SolveOptions o = hmcr("tp", 400000, 1500);
  o.deposit = GetParam();
  const auto [with, without] = test::solve_with_and_without_clustering(scene, o);
  EXPECT_GT(with.stats.clusters, 0);
  EXPECT_EQ(without.stats.clusters, 0);
  EXPECT_EQ(with.stats.links, static_cast<int>(with.links.size() + with.cluster_links.size()));
  EXPECT_GT(with.stats.cluster_links, 50);
  // A pair names the element that received: a ray accepted at a cluster gives its power to the
  // patch it hit, or the leaf.
  for (const ClusterLink& l : with.cluster_links) ASSERT_FALSE(is_cluster(l.link.receiver));
  const double lost = 1 - with.stats.absorbed.g / with.stats.emitted.g;
  EXPECT_LT(std::fabs(lost), 0.002);
  // The walls one by one (input faces 0-5), and the boxes' faces (from 7) together: a box face
  // takes a few hundred rays.
  auto power = [&](const Solution& s) {
    std::vector<double> p(7, 0);
    for (const Element& el : s.hierarchy.elements) {
      const int face = scene.patches[el.surface.patch].face;
      if (el.is_leaf() && face != 6) p[std::min(face, 6)] += el.radiosity.g * el.surface.area;
    }
    return p;
  };
  const auto a = power(with), b = power(without);
  double worst = 0;
  for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::fabs(a[k] / b[k] - 1));
  std::printf(
      "measured: %d and %d leaves; %d pairs with a cluster end; %.3f%% lost; walls' and boxes' power "
      "within %.2f%%\n",
      with.stats.leaves, without.stats.leaves, with.stats.cluster_links, 100 * lost, 100 * worst);
  // Measured 0.39% and 0.36% at worst (the boxes). Spread over a cluster's patches by their
  // orientation to the ray instead (RenderPark's oriented clustering), the accepted deposit read
  // the boxes 1.8% dark and the floor between them 1.0% bright.
  EXPECT_LT(worst, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Deposits, HmcrThroughClusters, testing::Values("leaf", "accepted"));

}  // namespace
}  // namespace hrad
