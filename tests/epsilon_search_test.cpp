// Link HR's epsilon search: one solution refined at falling epsilons under the target as a leaf
// budget (epsilon_search.h).

#include <gtest/gtest.h>

#include <cstdio>

#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

SolveOptions searching(const std::string& oracle, int target) {
  SolveOptions o;
  o.oracle = oracle;
  o.target_elements = target;
  o.information_samples = 0;
  return o;
}

class Search : public testing::TestWithParam<std::string> {};

// The budget grants what asks most first and raises epsilon to each split it refuses, so that
// no link left asks more than the epsilon reported, unless neither of its ends may be split.
// Without the raise, the budget's last step left links asking more than its epsilon with every
// one of these oracles.
TEST_P(Search, NoLinkLeftAsksMoreThanTheEpsilonItReports) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  const SolveOptions o = searching(GetParam(), 2000);
  const Solution s = solve(scene, caster, o);
  EXPECT_GE(s.stats.leaves, 0.97 * o.target_elements);
  EXPECT_LE(s.stats.leaves, o.target_elements);
  const Hierarchy& h = s.hierarchy;
  auto splittable = [&](int e) {
    return h.elements[e].surface.area > o.min_area * scene.total_area && h.elements[e].level < o.max_depth;
  };
  int asking = 0;
  for (const Link& l : s.links)
    if (l.oracle > s.stats.eps && (splittable(l.receiver) || splittable(l.source))) ++asking;
  EXPECT_EQ(asking, 0) << "of " << s.links.size() << " links, at eps " << s.stats.eps;
}

INSTANTIATE_TEST_SUITE_P(Oracles, Search, testing::Values("tp", "ks", "mi"),
                         [](const auto& info) { return info.param; });

// Each step refines what the step before left, so the search casts little more than one solve
// at the epsilon it finds (the row corrections' rays included in both). TP and TI, whose values
// fall as links are split: KS's and MI's children along an edge can ask more than their parent,
// so the largest value the budget refused is one that a solve from the patches alone hardly
// reaches (KS: 55 leaves instead of 2,000; MI: 847).
TEST(Search, CastsLittleMoreThanOneSolveAtTheEpsilonItFinds) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  for (const std::string oracle : {"tp", "ti"}) {
    SolveOptions o = searching(oracle, 2000);
    const std::uint64_t before = caster.rays_cast();
    const Solution searched = solve(scene, caster, o);
    const std::uint64_t search_rays = caster.rays_cast() - before;
    o.target_elements = 0;
    o.eps = searched.stats.eps;
    const Solution once = solve(scene, caster, o);
    const std::uint64_t once_rays = caster.rays_cast() - before - search_rays;
    std::printf("measured: %s's search cast %.2f times the rays of one solve at its epsilon (%d and %d leaves)\n",
                oracle.c_str(), static_cast<double>(search_rays) / once_rays, searched.stats.leaves, once.stats.leaves);
    EXPECT_LT(search_rays, 1.5 * once_rays) << oracle;
    EXPECT_NEAR(once.stats.leaves, searched.stats.leaves, 0.2 * searched.stats.leaves) << oracle;
  }
}

}  // namespace
}  // namespace hrad
