// The row corrections (solver/hr/rows.h) where they matter most: at a corner, whose leaves see
// the adjacent wall far more than their ancestors do on average.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "io/scene_reader.h"
#include "solver/form_factor.h"
#include "solver/hr/rows.h"
#include "solver/link.h"
#include "solver/random.h"
#include "solver/ray_caster.h"
#include "solver/sampling.h"
#include "solver/solver.h"
#include "solver/uninitialized.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::rectangle;

// Options for an oracle's solve at a leaf budget.
SolveOptions at_budget(const std::string& oracle, int leaves) {
  SolveOptions o;
  o.oracle = oracle;
  o.target_elements = leaves;
  return o;
}

// The corrections' arrays are made without values and filled in parallel: every entry must be
// written, over chunks of 2^18 and the remainder, and again when the array is taken anew.
TEST(ParallelFill, WritesEveryEntryWhateverWasThere) {
  UninitializedVector<float> v;
  assign_in_parallel(v, (std::size_t{3} << 18) + 5, 7.0f);
  EXPECT_EQ(std::count(v.begin(), v.end(), 7.0f), static_cast<std::ptrdiff_t>(v.size()));
  assign_in_parallel(v, (std::size_t{1} << 18) + 1, 0.0f);
  ASSERT_EQ(v.size(), (std::size_t{1} << 18) + 1);
  EXPECT_EQ(std::count(v.begin(), v.end(), 0.0f), static_cast<std::ptrdiff_t>(v.size()));
  assign_in_parallel(v, 0, 1.0f);
  EXPECT_TRUE(v.empty());
}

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
  // steps between coarse and fine leaves); with one receiving ratio per ancestor and level
  // instead of a form factor per link, 15-35% (KS, RS, MI), the leaves along the edge
  // alternating by up to a factor of 4.
  Scene scene = corner();
  RayCaster caster(scene);
  for (std::string oracle : {"ks", "rs", "mi", "ti"}) {
    const SolveOptions o = at_budget(oracle, 3000);
    Solution s = solve(scene, caster, o);
    const auto values = along_the_edge(scene, s, 0.002);
    ASSERT_GE(values.size(), 20u) << oracle << " did not refine along the edge";
    std::printf("measured: %s alternates by %.2f%% along the edge\n", oracle.c_str(), 100 * alternation(values));
    EXPECT_LT(alternation(values), 0.02) << oracle;
  }
}

// A closed room with a block on its floor and a light under its ceiling: every power it emits
// is absorbed, and only the block's visibility is estimated.
Scene room_with_block() {
  const Rgb grey{0.6, 0.6, 0.6};
  std::vector<test::TestFace> faces;
  for (const Polygon& p : test::cube_faces(1)) faces.push_back({p, grey, {}});
  faces.push_back({rectangle(0, 0.3, 0.3, 0.6, 0, 0.4, true), grey, {}});
  faces.push_back({rectangle(0, 0.6, 0.3, 0.6, 0, 0.4), grey, {}});
  faces.push_back({rectangle(1, 0.3, 0, 0.4, 0.3, 0.6, true), grey, {}});
  faces.push_back({rectangle(1, 0.6, 0, 0.4, 0.3, 0.6), grey, {}});
  faces.push_back({rectangle(2, 0.4, 0.3, 0.6, 0.3, 0.6), grey, {}});
  faces.push_back({rectangle(2, 0.999, 0.4, 0.6, 0.4, 0.6, true), {}, {10, 10, 10}});
  return test::make_scene(faces, true);
}

TEST(RowCorrections, AClosedRoomWithABlockAbsorbsWhatItEmits) {
  // Measured at 2,000 leaves: 0.24% lost (TP), 0.31% (KS), 0.35% (MI); with eight lines for
  // every leaf and link, 0.2% (TP, MI) and 0.7% (KS). Each link delivers exactly what is sent
  // along it, so only the leaves' columns lose power, where they are kept to 1 (so that none is
  // created); with one factor per ancestor and level and the links' own visibility, 1.6% (TP,
  // MI) and 4.9% (KS) were lost.
  Scene scene = room_with_block();
  RayCaster caster(scene);
  for (std::string oracle : {"tp", "ks", "mi"}) {
    const SolveOptions o = at_budget(oracle, 2000);
    const Solution s = solve(scene, caster, o);
    const double lost = 1 - s.stats.absorbed.g / s.stats.emitted.g;
    std::printf("measured: %s loses %.2f%% of the power\n", oracle.c_str(), 100 * lost);
    EXPECT_GE(lost, -1e-9) << oracle;
    EXPECT_LT(lost, 0.01) << oracle;
  }
}

class ClosedBox : public testing::TestWithParam<std::string> {};

// The budget; instrumented, where the test looks for memory errors and not for the
// figure, a smaller one spares the suite some minutes (RS alone would take three).
#ifdef HRAD_SANITIZED
constexpr int closed_box_leaves = 2000;
#else
constexpr int closed_box_leaves = 5000;
#endif

TEST_P(ClosedBox, AbsorbsWhatItEmits) {
  // The embedded cornell_box_closed (a black front wall facing in) at 5,000 leaves: what is
  // lost is what the leaves' columns, kept to 1, cut off their lines' noise. Measured 0.23%
  // (TP, TI, RS) to 0.40% (IS, MI); with eight lines for every leaf and link, KS lost 0.73%.
  Scene scene = read_scene("cornell_box_closed");
  RayCaster caster(scene);
  const SolveOptions o = at_budget(GetParam(), closed_box_leaves);
  const Solution s = solve(scene, caster, o);
  const double lost = 1 - s.stats.absorbed.g / s.stats.emitted.g;
  std::printf("measured: %s loses %.2f%% of the power\n", o.oracle.c_str(), 100 * lost);
  EXPECT_GE(lost, -1e-9);
  EXPECT_LT(lost, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Oracles, ClosedBox, testing::Values("tp", "ks", "rs", "ti", "is", "mi"),
                         [](const auto& info) { return info.param; });

// A leaf's irradiance (green) gathered anew from the solution's own leaves: cosine-weighted
// rays for the reflected light, the emitters' areas sampled for the direct light.
double final_gather(const Scene& scene, const RayCaster& caster, const Solution& s, int leaf, int rays) {
  const Hierarchy& h = s.hierarchy;
  const Surface& x = h.elements[leaf].surface;
  RandomStream rng(stream_key(17, leaf));
  double reflected = 0, direct = 0;
  for (int k = 0; k < rays; ++k) {
    const Vec3 p = sample_point(x.shape, rng.next(), rng.next());
    const Vec3 d = cosine_direction(x.normal, rng.next(), rng.next());
    if (auto hit = caster.closest_hit(p, d)) {
      const Patch& patch = scene.patches[hit->patch];
      if (dot(patch.normal, d) < 0 && is_black(scene.material(patch).emission)) {
        int e = hit->patch;
        while (!h.elements[e].is_leaf()) e = child_containing(h, e, hit->point);
        reflected += h.elements[e].radiosity.g;
      }
    }
    for (int light = 0; light < static_cast<int>(scene.patches.size()); ++light) {
      const Patch& l = scene.patches[light];
      if (is_black(scene.material(l).emission)) continue;
      const Vec3 y = sample_point(l.shape, rng.next(), rng.next());
      const double f = point_kernel(p, x.normal, y, l.normal);
      if (f > 0 && !caster.occluded(Segment{p, y, x.patch, light})) direct += f * l.area * scene.material(l).emission.g;
    }
  }
  return (reflected + direct) / rays;
}

TEST(RowCorrections, TheFloorsLeavesGatherWhatAFinalGatherOfTheSolutionSees) {
  // Measured at 2,000 leaves (TP): 2.2% RMS over the floor, the final gather's own noise
  // included; 5.7% with each link's visible fraction for all the leaves below it, where a
  // coarse floor element straddling a block's shadow gave its leaves in the shadow the light
  // of its lit part (a floor strip at the short block's foot gathered 0.039 for 0.021).
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  const SolveOptions o = at_budget("tp", 2000);
  const Solution s = solve(scene, caster, o);
  double area = 0, squares = 0, gathered = 0;
  for (int e = 0; e < static_cast<int>(s.hierarchy.elements.size()); ++e) {
    const Element& el = s.hierarchy.elements[e];
    if (!el.is_leaf() || scene.patches[el.surface.patch].face != 0) continue;
    const double again = final_gather(scene, caster, s, e, 512);
    area += el.surface.area;
    squares += el.surface.area * std::pow(el.irradiance.g - again, 2);
    gathered += el.surface.area * again;
  }
  const double rms = std::sqrt(squares / area) / (gathered / area);
  std::printf("measured: the floor's leaves are %.2f%% RMS from a final gather\n", 100 * rms);
  EXPECT_LT(rms, 0.035);
}

// The links smooth at an end take their leaves' factors from a quadratic across it, not one
// per leaf: the same solution to within the quadratics' error (0.04% RMS, 0.3% at most), and
// 0.06% less power absorbed: against a tight cubature (a scratch build, over TI's smooth pairs
// at its fixed epsilon for 20,000 leaves) the leaves' own rules read them 0.05% high on
// average, the quadratics 0.006%.
TEST(RowCorrections, SmoothLinksGatherAsFactorsPerLeafDo) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  const SolveOptions o = at_budget("ti", 3000);
  const Solution per_leaf = [&] {
    SolveOptions without = o;
    without.smooth_links = false;
    return solve(scene, caster, without);
  }();
  const Solution smooth = solve(scene, caster, o);
  ASSERT_EQ(smooth.hierarchy.elements.size(), per_leaf.hierarchy.elements.size());
  double area = 0, squares = 0, mean = 0, worst = 0;
  for (size_t e = 0; e < smooth.hierarchy.elements.size(); ++e) {
    const Element &a = smooth.hierarchy.elements[e], &b = per_leaf.hierarchy.elements[e];
    if (!a.is_leaf() || !(b.radiosity.g > 0)) continue;
    const double difference = a.radiosity.g - b.radiosity.g;
    area += a.surface.area, squares += a.surface.area * difference * difference;
    mean += a.surface.area * b.radiosity.g;
    worst = std::max(worst, std::fabs(difference) / b.radiosity.g);
  }
  const double rms = std::sqrt(squares / area) / (mean / area);
  const double absorbed = smooth.stats.absorbed.g / per_leaf.stats.absorbed.g - 1;
  std::printf("measured: the leaves' radiosity %.4f%% RMS apart, %.3f%% at most; absorbed power %+.4f%%\n", 100 * rms,
              100 * worst, 100 * absorbed);
  EXPECT_GT(rms, 0);  // some links were smooth
  EXPECT_LT(rms, 1e-3);
  EXPECT_LT(worst, 5e-3);
  EXPECT_LT(std::fabs(absorbed), 1e-3);
}

// A link whose lines all stopped carries nothing: solving leaves it out (group_carrying_by_*),
// and then neither its receiver's leaves nor its source's get a factor for it, while every
// other link's receiving factors are what they were with it in.
TEST(RowCorrections, TheLinksThatCarryNothingGetNoFactors) {
  const Scene scene = test::cornell_box();
  const RayCaster caster(scene);
  const SolveOptions o = at_budget("tp", 2000);
  const Solution s = solve(scene, caster, o);
  const Hierarchy& h = s.hierarchy;
  const std::vector<Link>& links = s.links;
  const auto hidden = [&](int l) { return links[l].visibility <= 0; };
  LinksByElement carrying = group_carrying_by_receiver(h, links), all = group_by_receiver(h, links);
  const LinksByElement carrying_sources = group_carrying_by_source(h, links);
  int hidden_links = 0;
  for (int l = 0; l < static_cast<int>(links.size()); ++l) hidden_links += hidden(l);
  ASSERT_GT(hidden_links, 0);  // the blocks hide some
  EXPECT_EQ(carrying.order.size(), links.size() - hidden_links);
  EXPECT_EQ(carrying_sources.order.size(), links.size() - hidden_links);
  EXPECT_TRUE(std::none_of(carrying.order.begin(), carrying.order.end(), hidden));
  EXPECT_TRUE(std::none_of(carrying_sources.order.begin(), carrying_sources.order.end(), hidden));

  // Every link with factors per leaf, not from a quadratic (RowScales::smooth_from), so that
  // each has its place in `received`.
  const RowCorrection how{.smooth = false, .caster = &caster};
  const RowScales without = row_scales(h, links, carrying, carrying_sources, how);
  const RowScales with = row_scales(h, links, all, group_by_source(h, links), how);
  EXPECT_LT(without.received.size(), with.received.size());
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (!hidden(l)) continue;
    EXPECT_EQ(without.sent_first[l + 1], without.sent_first[l]) << l;  // whatever the grouping
    EXPECT_EQ(with.sent_first[l + 1], with.sent_first[l]) << l;
  }
  // Handed the hidden links too, the sending pass passes them by: every weight is the same.
  ASSERT_EQ(without.sent.size(), with.sent.size());
  EXPECT_TRUE(std::equal(without.sent.begin(), without.sent.end(), with.sent.begin()));
  // Per leaf, its ancestors' links root first, each one's in the grouping's order.
  auto received_by_link = [&](const RowScales& rows, const LinksByElement& by, int leaf) {
    std::vector<int> ancestors;
    for (int a = h.elements[leaf].parent; a >= 0; a = h.elements[a].parent) ancestors.push_back(a);
    std::map<int, float> of_link;
    std::size_t slot = rows.received_first[leaf];
    for (auto a = ancestors.rbegin(); a != ancestors.rend(); ++a)
      for (int k = by.offset[*a]; k < by.offset[*a + 1]; ++k) of_link[by.order[k]] = rows.received[slot++];
    return of_link;
  };
  int compared = 0;
  for (int leaf = 0; leaf < static_cast<int>(h.elements.size()); ++leaf) {
    if (!h.elements[leaf].is_leaf()) continue;
    const std::map<int, float> kept = received_by_link(without, carrying, leaf);
    for (const auto& [l, value] : received_by_link(with, all, leaf)) {
      if (hidden(l)) {
        EXPECT_EQ(value, 0.0f);
        EXPECT_FALSE(kept.contains(l));
      } else {
        ASSERT_TRUE(kept.contains(l));
        EXPECT_EQ(kept.at(l), value) << "leaf " << leaf << ", link " << l;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

}  // namespace
}  // namespace hrad
