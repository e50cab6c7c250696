// Clustering (solver/cluster.h): the tree, the form factor of a link with a cluster end against
// the patches it stands for, and link HR through clusters against link HR from all pairs.

#include "solver/cluster.h"

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkUnstructuredGrid.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <string>

#include "io/scene_reader.h"
#include "io/solution_error.h"
#include "io/solution_writer.h"
#include "solver/fields.h"
#include "solver/form_factor.h"
#include "solver/hr/link_hr.h"
#include "solver/hr/refiner.h"
#include "solver/oracle.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::rectangle;

// The solvers' quadrature tolerance, for the transports tested alone.
const double tolerance = SolveOptions{}.quadrature_tolerance;

TEST(Clusters, EveryPatchIsHeldOnceAndEveryClusterBoundsItsPatches) {
  const Scene scene = test::cornell_box();
  const ClusterTree t = build_cluster_tree(scene);
  const int n = static_cast<int>(scene.patches.size());
  ASSERT_EQ(static_cast<int>(t.clusters.size()), n - 1);  // a binary tree down to single patches
  std::vector<int> held(n, 0);
  for (int p : t.order) ++held[p];
  for (int p = 0; p < n; ++p) EXPECT_EQ(held[p], 1) << p;
  EXPECT_NEAR(t.clusters[0].area, scene.total_area, 1e-9 * scene.total_area);
  for (size_t c = 0; c < t.clusters.size(); ++c) {
    const Cluster& cl = t.clusters[c];
    int count = 0;
    double area = 0;
    for (int child : cl.children) {
      if (is_cluster(child)) {
        const Cluster& sub = t.clusters[cluster_index(child)];
        EXPECT_EQ(sub.parent, static_cast<int>(c));
        count += sub.count, area += sub.area;
      } else {
        EXPECT_EQ(t.parent[child], static_cast<int>(c));
        count += 1, area += scene.patches[child].area;
      }
    }
    EXPECT_EQ(count, cl.count);
    EXPECT_NEAR(area, cl.area, 1e-9 * cl.area);
    for (int k = cl.first; k < cl.first + cl.count; ++k)
      for (const Vec3& v : scene.patches[t.order[k]].shape.vertices()) {
        EXPECT_GE(v.x, cl.bounds.lower.x);
        EXPECT_LE(v.x, cl.bounds.upper.x);
        EXPECT_GE(v.y, cl.bounds.lower.y);
        EXPECT_LE(v.y, cl.bounds.upper.y);
        EXPECT_GE(v.z, cl.bounds.lower.z);
        EXPECT_LE(v.z, cl.bounds.upper.z);
      }
  }
}

// A wall cut into pieces is, cluster by cluster, one plane: no light passes between two of its
// clusters, nor to what lies behind it, and the links that joined them carried nothing.
TEST(Clusters, APlaneOfPatchesExchangesNothingWithinItOrBehindIt) {
  const Scene scene = cut_quads(test::cornell_box(), 4);
  const ClusterTree t = build_cluster_tree(scene);
  const Hierarchy h = make_hierarchy(scene);
  std::vector<int> planar;
  for (size_t c = 0; c < t.clusters.size(); ++c) {
    const Cluster& cl = t.clusters[c];
    bool one_plane = true;
    const Patch& first = scene.patches[t.order[cl.first]];
    for (int k = cl.first; k < cl.first + cl.count; ++k) {
      const Patch& p = scene.patches[t.order[k]];
      one_plane = one_plane && dot(p.normal, first.normal) > 1 - 1e-9;
      for (const Vec3& v : p.shape.vertices())
        one_plane = one_plane && std::abs(dot(v - first.centroid, first.normal)) < 1e-9;
    }
    EXPECT_EQ(cl.planar, one_plane) << c;
    if (cl.planar) planar.push_back(cluster_node(static_cast<int>(c)));
  }
  ASSERT_GT(planar.size(), 20u);  // the walls' 16 pieces each, in clusters of 2 to 16
  int coplanar_pairs = 0, facing_pairs = 0;
  for (int a : planar)
    for (int b : planar) {
      if (a == b) continue;
      const Cluster &A = t.clusters[cluster_index(a)], &B = t.clusters[cluster_index(b)];
      const bool same_plane =
          dot(A.plane_normal, B.plane_normal) > 1 - 1e-9 && std::abs(A.plane_offset - B.plane_offset) < 1e-9;
      const bool facing = dot(A.plane_normal, B.plane_normal) < -1 + 1e-9;  // the floor and the ceiling
      if (same_plane) {
        ++coplanar_pairs;
        EXPECT_FALSE(nodes_can_interact(t, h, a, b)) << a << " " << b;
      }
      if (facing) {
        ++facing_pairs;
        EXPECT_TRUE(nodes_can_interact(t, h, a, b)) << a << " " << b;
      }
    }
  EXPECT_GT(coplanar_pairs, 0);
  EXPECT_GT(facing_pairs, 0);
  // A planar cluster with each patch: none in its plane or behind it interacts with it.
  for (int a : planar) {
    const Cluster& A = t.clusters[cluster_index(a)];
    for (int p = 0; p < h.patch_count; ++p) {
      double ahead = 0;
      for (const Vec3& v : scene.patches[p].shape.vertices())
        ahead = std::max(ahead, dot(v, A.plane_normal) - A.plane_offset);
      if (ahead < 1e-9) {
        EXPECT_FALSE(nodes_can_interact(t, h, a, p)) << a << " " << p;
      }
    }
  }
}

// A floor (emitting) and a wall, unit squares that meet along an edge, each cut 8 x 8: the tree keeps each
// one's pieces together, as flat clusters with the square as their outline, and a link between
// the two is kept though they touch, its form factor the closed form's, as between the uncut
// squares' elements. Pieces that tile no triangle or quad (an L of three squares) are planar,
// not flat.
TEST(Clusters, AWallCutIntoPiecesExchangesLightAsTheWholeWall) {
  const Rgb grey{0.5, 0.5, 0.5};
  const ContactOptions as_given{.cut = false};
  const Scene whole = test::make_scene(
      {{rectangle(1, 0, 0, 1, 0, 1), grey, {1, 1, 1}}, {rectangle(0, 0, 0, 1, 0, 1), grey, {}}}, false, as_given);
  const Scene scene = cut_quads(whole, 8);
  RayCaster caster(scene);
  const ClusterTree t = build_cluster_tree(scene);
  const Hierarchy h = make_hierarchy(scene);
  const auto [a, b] = t.clusters[0].children;
  ASSERT_TRUE(is_cluster(a) && is_cluster(b));
  for (int node : {a, b}) {
    const Cluster& c = t.clusters[cluster_index(node)];
    EXPECT_EQ(c.count, 64);
    ASSERT_TRUE(c.flat);
    EXPECT_NEAR(c.outline.area, 1, 1e-12);
    EXPECT_GT(dot(c.outline.normal, c.plane_normal), 1 - 1e-12);
    ASSERT_EQ(node_polygon(t, h, node), &c.outline);
  }
  int flat = 0;
  for (const Cluster& c : t.clusters) flat += c.flat;
  EXPECT_EQ(flat, static_cast<int>(t.clusters.size()) - 1);  // the root is in no one plane
  const int floor = t.clusters[cluster_index(a)].plane_normal.y > 0.5 ? a : b, wall = floor == a ? b : a;
  ASSERT_TRUE(well_separated(t, h, floor, wall));
  // Two unit squares at a right angle along a common edge: F = 0.2000438 (Howell's catalogue, C-14).
  constexpr double closed_form = 0.2000438;
  const ClusterTransport transport = cluster_transport(t, h, floor, wall, 16, 5, caster, tolerance);
  std::printf("measured: F between the cut floor and wall %.6f, closed form %.6f\n", transport.form_factor,
              closed_form);
  EXPECT_NEAR(transport.form_factor, closed_form, 2e-3 * closed_form);
  EXPECT_EQ(transport.visibility, 1);
  EXPECT_TRUE(transport.receiving.empty() && transport.sending.empty());  // the leaves weigh by the outline
  // TP's value, as the uncut squares' element link has it.
  const auto tp = make_oracle("tp", 0);
  EXPECT_NEAR(cluster_oracle_factor(*tp, t, h, floor, wall, scene.total_area, 10, 5, caster),
              tp->geometric_factor(element_oracle_input(whole.patches[0], whole.patches[1], whole.total_area, {})),
              1e-12);

  const Scene l_shape = test::make_scene({{rectangle(1, 0, 0, 1, 0, 1), grey, {1, 1, 1}},
                                          {rectangle(1, 0, 1, 2, 0, 1), grey, {}},
                                          {rectangle(1, 0, 0, 1, 1, 2), grey, {}}},
                                         false, as_given);
  const ClusterTree l_tree = build_cluster_tree(l_shape);
  EXPECT_TRUE(l_tree.clusters[0].planar);
  EXPECT_FALSE(l_tree.clusters[0].flat);
}

// The Cornell box's floor is cut around the blocks' footprints into 5 quads and 4 triangles;
// cut 4 x 4 more, each quad's 16 pieces make one flat cluster (the cluster tree follows how the
// pieces tile, not the median of their centroids), and the triangles stay whole.
TEST(Clusters, AFloorCutAroundBlocksMakesAFlatClusterOfEachPiece) {
  const Scene scene = cut_quads(test::cornell_box(), 4);
  const ClusterTree t = build_cluster_tree(scene);
  auto on_floor = [](const Vec3& normal, double height) { return normal.y > 1 - 1e-9 && std::abs(height) < 1e-9; };
  int floor_patches = 0;
  for (const Patch& p : scene.patches) floor_patches += on_floor(p.normal, p.centroid.y);
  ASSERT_EQ(floor_patches, 5 * 16 + 4);
  int largest_flat = 0, covered = 0;
  for (const Cluster& c : t.clusters) {
    if (!c.flat || !on_floor(c.plane_normal, c.plane_offset) || (c.parent >= 0 && t.clusters[c.parent].flat)) continue;
    ++largest_flat;
    covered += c.count;
    EXPECT_EQ(c.count, 16);
  }
  EXPECT_EQ(largest_flat, 5);
  EXPECT_EQ(covered, 5 * 16);
}

// The same box given as many pieces gives the same answer through clusters: its pieces make flat
// clusters that exchange light as the walls they tile. TP at 2,000 leaves, the Cornell box and
// the box with every quad cut 4 x 4: each plane's power within 0.72% (0.20% at 20,000 leaves
// cut 16 x 16, a scratch program).
TEST(Clusters, TheBoxCutIntoPiecesGivesTheAnswerOfTheBoxAsGiven) {
  const Scene given = test::cornell_box(), cut = cut_quads(given, 4);
  SolveOptions o;
  o.oracle = "tp";
  o.target_elements = 2000;
  o.clustering = true;
  const Solution a = solve(given, RayCaster(given), o), b = solve(cut, RayCaster(cut), o);
  auto power_by_plane = [](const Solution& s) {
    std::map<std::array<long long, 4>, double> power;
    for (const Element& e : s.hierarchy.elements) {
      if (!e.is_leaf()) continue;
      const Vec3& n = e.surface.normal;
      power[{std::llround(n.x * 100), std::llround(n.y * 100), std::llround(n.z * 100),
             std::llround(dot(n, e.surface.centroid))}] += e.radiosity.g * e.surface.area;
    }
    return power;
  };
  const auto whole = power_by_plane(a), pieces = power_by_plane(b);
  ASSERT_EQ(whole.size(), pieces.size());
  double worst = 0;
  for (const auto& [plane, power] : whole) worst = std::max(worst, std::abs(pieces.at(plane) / power - 1));
  std::printf("measured: %zu and %zu patches, %d and %d leaves; each plane's power within %.2f%%\n",
              given.patches.size(), cut.patches.size(), a.stats.leaves, b.stats.leaves, 100 * worst);
  EXPECT_LT(worst, 0.015);
}

// Two shelves' tops at different heights above a floor: every patch of their cluster has the
// floor behind its plane, so no light passes, though the floor faces them and they are in no
// one plane. With one top turned over (a shelf's underside) light passes again.
TEST(Clusters, AClusterWhosePatchesAllFaceAwayExchangesNothing) {
  const Rgb grey{0.5, 0.5, 0.5};
  for (bool underside : {false, true}) {
    const Scene scene = test::make_scene({{rectangle(1, 0, 0, 1, 0, 1), grey, {}},
                                          {rectangle(1, 0.5, 0, 0.4, 0, 0.4), grey, {}},
                                          {rectangle(1, 0.7, 0.6, 1, 0.6, 1, underside), grey, {}}});
    const ClusterTree t = build_cluster_tree(scene);
    const Hierarchy h = make_hierarchy(scene);
    int shelves = -1;  // the cluster of the two tops
    for (size_t c = 0; c < t.clusters.size(); ++c)
      if (t.clusters[c].count == 2) shelves = cluster_node(static_cast<int>(c));
    ASSERT_LT(shelves, 0);
    const Cluster& c = t.clusters[cluster_index(shelves)];
    ASSERT_FALSE(c.planar);
    int floor = -1;
    for (int p = 0; p < 3; ++p)
      if (t.order[c.first] != p && t.order[c.first + 1] != p) floor = p;
    ASSERT_EQ(scene.patches[floor].centroid.y, 0);
    EXPECT_EQ(nodes_can_interact(t, h, shelves, floor), underside);
    EXPECT_EQ(nodes_can_interact(t, h, floor, shelves), underside);
  }
}

// Two groups of three patches a unit apart, nothing between them: the first split of the tree
// separates them.
Scene two_groups() {
  const Rgb grey{0.5, 0.5, 0.5};
  Polygon tilted = make_quad({0.1, 0.6, 0.2}, {0.4, 0.6, 0.1}, {0.4, 0.9, 0.3}, {0.1, 0.9, 0.4});
  return test::make_scene({{rectangle(2, 0, 0, 0.5, 0, 0.5), grey, {}},
                           {rectangle(2, 0, 0.5, 0.8, 0, 0.3), grey, {}},
                           {tilted, grey, {}},
                           {rectangle(2, 1.5, 0, 0.4, 0, 0.4, true), grey, {}},
                           {rectangle(2, 1.5, 0.4, 0.8, 0.2, 0.6, true), grey, {}},
                           {rectangle(0, 0.8, 0, 0.6, 1.1, 1.5, true), grey, {}}});
}

TEST(Clusters, ALinksFormFactorIsThatOfThePatchesItStandsFor) {
  // F_RS = 1/A_R sum_{p in R} sum_{q in S} A_p F_pq, F_pq integrated to 1e-6 (nothing blocks).
  const Scene scene = two_groups();
  RayCaster caster(scene);
  const ClusterTree t = build_cluster_tree(scene);
  Hierarchy h = make_hierarchy(scene);
  const auto [low, high] = t.clusters[0].children;
  ASSERT_TRUE(is_cluster(low) && is_cluster(high));
  for (auto [r, s] : {std::pair{low, high}, std::pair{high, low}}) {
    const Cluster &R = t.clusters[cluster_index(r)], &S = t.clusters[cluster_index(s)];
    ASSERT_EQ(R.count, 3);
    ASSERT_TRUE(well_separated(t, h, r, s));
    double exact = 0;
    for (int i = R.first; i < R.first + R.count; ++i)
      for (int j = S.first; j < S.first + S.count; ++j) {
        const Patch &p = scene.patches[t.order[i]], &q = scene.patches[t.order[j]];
        exact += p.area * unoccluded_form_factor(p, q, 1e-6, 9).value / R.area;
      }
    const int lines = 40000;
    const LinkSamples samples = sample_nodes(t, h, r, s, lines, 1, 3, caster);
    double sum = 0, sum2 = 0;
    for (double k : samples.kernel) sum += k, sum2 += k * k;
    const double mean = sum / lines, se = S.area * std::sqrt((sum2 / lines - mean * mean) / lines);
    const double estimate = samples.unoccluded * samples.visibility;
    std::printf("measured: F_RS %.5f against %.5f (standard error %.5f)\n", estimate, exact, se);
    EXPECT_GT(samples.visibility, 0.999);
    EXPECT_NEAR(estimate, exact, 4 * se);
    EXPECT_LT(se, 0.01 * exact);  // so that the comparison above means something

    // The transport's own estimate, which the solve takes: to the cluster, and to each patch.
    const ClusterTransport transport = cluster_transport(t, h, r, s, lines, 5, caster, tolerance);
    std::printf("measured: transport F_RS %.5f\n", transport.form_factor);
    EXPECT_NEAR(transport.form_factor, exact, 4 * se);
    for (int j = S.first; j < S.first + S.count; ++j) {
      const int q = t.order[j];
      double to_patch = 0;
      for (int i = R.first; i < R.first + R.count; ++i) {
        const Patch& p = scene.patches[t.order[i]];
        to_patch += p.area * unoccluded_form_factor(p, scene.patches[q], 1e-6, 9).value / R.area;
      }
      const double from_points = cluster_transport(t, h, r, q, lines, 5, caster, tolerance).form_factor;
      const double reciprocal = cluster_transport(t, h, q, r, lines, 5, caster, tolerance).form_factor;
      EXPECT_NEAR(from_points, to_patch, 0.01 * to_patch) << q;
      EXPECT_NEAR(reciprocal * scene.patches[q].area, to_patch * R.area, 0.01 * to_patch * R.area) << q;
    }
  }
}

// TP's and TI's F_ij leaves visibility out (eq. 3): on a link with a cluster end their value
// comes from the unoccluded kernel of point pairs, and no ray is cast for it. KS reads its
// lines' visibility, and casts them.
TEST(Clusters, TpAndTiCastNoRayForTheirValueOnALinkWithAClusterEnd) {
  const Scene scene = two_groups();
  RayCaster caster(scene);
  const ClusterTree t = build_cluster_tree(scene);
  const Hierarchy h = make_hierarchy(scene);
  const auto [low, high] = t.clusters[0].children;
  constexpr int lines = 10;
  const LinkSamples seen = sample_nodes(t, h, low, high, lines, 1, 7, caster);
  ASSERT_GT(seen.rays, 0);
  for (const char* name : {"tp", "ti", "ks"}) {
    const auto oracle = make_oracle(name);
    int rays = 0;
    const double value = cluster_oracle_factor(*oracle, t, h, low, high, scene.total_area, lines, 7, caster, &rays);
    if (std::string(name) == "ks") {
      EXPECT_GT(rays, 0);
      continue;
    }
    EXPECT_EQ(rays, 0) << name;
    const double expected = oracle->geometric_factor({.receiver_area = node_area(t, h, low),
                                                      .source_area = node_area(t, h, high),
                                                      .total_area = scene.total_area,
                                                      .cheap_form_factor = seen.unoccluded,
                                                      .samples = seen});
    EXPECT_GT(value, 0) << name;
    EXPECT_EQ(value, expected) << name;
  }
}

TEST(Clusters, ABlocksLinkToAWallCountsOnlyLinesThatLightCouldTake) {
  // A block's top and two sides as a cluster, and a wall facing it whose lower half lies below
  // the top. The block hides nothing from its own faces, so F_RS is the unoccluded one. A line
  // from the top to a point of the wall below the top's plane runs into the side facing the
  // wall: lines to points uniform on the wall had read the link 0.965 visible, F_RS 3.6% low.
  const Rgb grey{0.5, 0.5, 0.5};
  std::vector<test::TestFace> faces = {{rectangle(1, 1, 0, 1, 0, 1), grey, {}},  // the top
                                       {rectangle(0, 1, 0, 1, 0, 1), grey, {}},  // facing the wall
                                       {rectangle(0, 0, 0, 1, 0, 1, true), grey, {}},
                                       {rectangle(0, 3, 0, 2, 0, 1, true), grey, {}},    // the wall
                                       {rectangle(0, 3.5, 0, 1, 0, 1, true), grey, {}},  // behind it
                                       {rectangle(0, 3.5, 1, 2, 0, 1, true), grey, {}}};
  const Scene scene = test::make_scene(faces, false, {.cut = false});
  RayCaster caster(scene);
  const ClusterTree t = build_cluster_tree(scene);
  const Hierarchy h = make_hierarchy(scene);
  int wall = -1, block = 0;
  for (int p = 0; p < h.patch_count; ++p)
    if (std::fabs(scene.patches[p].centroid.x - 3) < 1e-9) wall = p;
  for (int child : t.clusters[0].children)
    if (is_cluster(child) && node_bounds(t, h, child).upper.x < 2) block = child;
  ASSERT_GE(wall, 0);
  ASSERT_LT(block, 0) << "the root's children are not the block and the wall's side";
  const Cluster& B = t.clusters[cluster_index(block)];
  for (int i = B.first; i < B.first + B.count; ++i) ASSERT_NE(t.order[i], wall);
  double exact = 0;
  for (int i = B.first; i < B.first + B.count; ++i) {
    const Patch& p = scene.patches[t.order[i]];
    exact += p.area * unoccluded_form_factor(p, scene.patches[wall], 1e-6, 9).value / B.area;
  }
  const ClusterTransport to_wall = cluster_transport(t, h, block, wall, 4096, 5, caster, tolerance);
  const ClusterTransport from_wall = cluster_transport(t, h, wall, block, 4096, 5, caster, tolerance);
  std::printf("measured: F_RS %.5f and, by reciprocity, %.5f against %.5f; visibility %.4f\n", to_wall.form_factor,
              from_wall.form_factor * scene.patches[wall].area / B.area, exact, to_wall.visibility);
  EXPECT_GT(to_wall.visibility, 0.999);
  EXPECT_NEAR(to_wall.form_factor, exact, 0.02 * exact);
  EXPECT_NEAR(from_wall.form_factor * scene.patches[wall].area / B.area, exact, 0.02 * exact);
}

TEST(Clusters, LinkHrThroughClustersMatchesLinkHrFromAllPairs) {
  // The Cornell box, TP at 2,000 leaves: the same mesh size, and patch by patch the same power
  // to within what links with a cluster end lose by not being corrected per leaf (rows.h):
  // measured 0.92% at most (0.80% with 64 points for every link's transport; 1.7% before the
  // lines of links with a cluster end went only where light could pass).
  const Scene scene = test::cornell_box();
  SolveOptions o;
  o.oracle = "tp";
  o.target_elements = 2000;
  const auto [with, without] = test::solve_with_and_without_clustering(scene, o);
  EXPECT_GT(with.stats.clusters, 0);
  EXPECT_EQ(without.stats.clusters, 0);
  // Power per patch: sum of the leaves' A B.
  auto per_patch = [&](const Solution& s) {
    std::vector<double> power(scene.patches.size(), 0);
    for (const Element& el : s.hierarchy.elements)
      if (el.is_leaf()) power[el.surface.patch] += el.radiosity.g * el.surface.area;
    return power;
  };
  const auto a = per_patch(with), b = per_patch(without);
  double worst = 0;
  for (size_t p = 0; p < a.size(); ++p) worst = std::max(worst, std::fabs(a[p] / b[p] - 1));
  std::printf("measured: %d and %d leaves; %d links with a cluster end; patches' power within %.3f%%\n",
              with.stats.leaves, without.stats.leaves, with.stats.cluster_links, 100 * worst);
  EXPECT_LT(worst, 0.04);
}

// The measure: on the Cornell box at 5,000 leaves, the error against a path-traced
// reference (of the scene as given, as `hrad reference` makes it) with clustering within a tenth
// of the error without, linear RMS as in the README's tables. TP and TI at seed 1: measured
// 1.77% against 1.73% and 2.01% against 2.04% (ratios 0.95 and 1.01 against the README's larger
// reference). Over three seeds every oracle's mean but IS's is within a tenth, and over six all
// six are; a single seed of IS, KS or MI may not be (scripts/oracle_seeds.sh).
TEST(Clusters, TheCornellBoxsErrorWithClustersIsWithinATenthOfItsErrorWithout) {
  SceneBuildOptions as_given;
  as_given.contacts.cut = false;
  const Scene uncut = read_scene("cornell_box", as_given);
  const auto reference = reference_radiosity(uncut, RayCaster(uncut), {.points = 2000, .paths = 256, .seed = 2});
  const Scene scene = test::cornell_box();
  for (const char* oracle : {"tp", "ti"}) {
    SolveOptions o;
    o.oracle = oracle;
    o.target_elements = 5000;
    const auto [with, without] = test::solve_with_and_without_clustering(scene, o);
    const double e_with = solution_error(leaves_grid(scene, with), reference).linear.rms;
    const double e_without = solution_error(leaves_grid(scene, without), reference).linear.rms;
    std::printf("measured: %s, linear RMS %.2f%% with clustering, %.2f%% without\n", oracle, 100 * e_with,
                100 * e_without);
    EXPECT_NEAR(e_with / e_without, 1, 0.1) << oracle;
  }
}

TEST(Clusters, TheClosedCornellBoxThroughClustersAbsorbsWhatItEmits) {
  // Links with a cluster end are not corrected, so their noise may create power as well as lose
  // it: within 1% either way (the target). Measured 0.20% lost (0.47% before the lines
  // of links with a cluster end went only where light could pass).
  Scene scene = read_scene("cornell_box_closed");
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "tp";
  o.target_elements = 2000;
  o.clustering = true;
  const Solution s = solve(scene, caster, o);
  const double lost = 1 - s.stats.absorbed.g / s.stats.emitted.g;
  std::printf("measured: %d links with a cluster end; %.2f%% of the power lost\n", s.stats.cluster_links, 100 * lost);
  EXPECT_GT(s.stats.cluster_links, 0);
  EXPECT_LT(std::fabs(lost), 0.01);
}

TEST(Clusters, AFurnaceThroughClustersIsLitEvenly) {
  // The closed Cornell box with every patch emitting 1 and reflecting 0.5: B = 2 everywhere. RS
  // keeps more links with a cluster end than TP (52 at 5,000 leaves). Measured: every patch
  // within 0.91%, the mean -0.10% (-0.18% without clustering). Not the leaves' visibility: with
  // 4 lines for every receiving leaf the worst read 0.79%, with 256 1.10% (a version with 64
  // points for every link's transport, which read 1.07% as the leaves' lines are now). When a cluster
  // link's lines went to points behind the plane of the faces they left, the tall block's top
  // read -3.8%, the short block's -2.6%, and the closed box lost 1.2% of its power, against 0.2%
  // without.
  Scene scene = read_scene("cornell_box_closed");
  for (Material& m : scene.materials) m.reflectance = {0.5, 0.5, 0.5}, m.emission = {1, 1, 1};
  scene.emitted_power = {};
  for (const Patch& p : scene.patches) scene.emitted_power += Rgb{1, 1, 1} * p.area;
  scene.emitter_count = static_cast<int>(scene.patches.size());
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "rs";
  o.target_elements = 5000;
  o.clustering = true;
  const Solution s = solve(scene, caster, o);
  const Hierarchy& h = s.hierarchy;
  std::vector<double> area(h.patch_count, 0), deviation(h.patch_count, 0);
  for (const Element& e : h.elements)
    if (e.is_leaf()) {
      area[e.surface.patch] += e.surface.area;
      deviation[e.surface.patch] += e.surface.area * (e.radiosity.g / 2 - 1);
    }
  const double total_area = std::accumulate(area.begin(), area.end(), 0.0);
  const double mean = std::accumulate(deviation.begin(), deviation.end(), 0.0) / total_area;
  double worst = 0;
  for (int p = 0; p < h.patch_count; ++p)
    // Not the front wall's sliver, 3 mm wide, outside the right wall: no light reaches it.
    if (area[p] > 0.005 * total_area) worst = std::max(worst, std::fabs(deviation[p] / area[p]));
  std::printf("measured: %d links with a cluster end; B/2 - 1 %.3f%% on average, %.3f%% at worst\n",
              s.stats.cluster_links, 100 * mean, 100 * worst);
  EXPECT_GT(s.stats.cluster_links, 20);
  EXPECT_LT(std::fabs(mean), 0.005);
  EXPECT_LT(worst, 0.015);
}

// The furnished room at 1,500 leaves with TP, through clusters and from all pairs of patches:
// solved once for the tests that compare the two.
struct RoomSolutions {
  Scene scene;
  Solution with, without;  // clustering
};
const RoomSolutions& room_both_ways() {
  static const RoomSolutions solved = [] {
    RoomSolutions r{test::furnished_room(), {}, {}};
    SolveOptions o;
    o.oracle = "tp";
    o.target_elements = 1500;
    auto [with, without] = test::solve_with_and_without_clustering(r.scene, o);
    r.with = std::move(with), r.without = std::move(without);
    return r;
  }();
  return solved;
}

void expect_same_entries(const ClusterLeafLight& a, const ClusterLeafLight& b) {
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.leaf, b.leaf);
  EXPECT_EQ(a.factor, b.factor);
  EXPECT_EQ(a.sent_first, b.sent_first);
  EXPECT_EQ(a.sent_leaf, b.sent_leaf);
  EXPECT_EQ(a.sent_factor, b.sent_factor);
}

// A solve keeps the leaves' light of the links that refinement left unchanged: after a further
// refinement, what it keeps and weighs anew is what weighing every link anew gives, entry for
// entry, and only links whose ends gained leaves are weighed again.
TEST(Clusters, LeafLightKeptFromTheLastSolveIsWhatWeighingAnewGives) {
  const Scene scene = test::furnished_room();
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "tp";
  o.clustering = true;
  Solution s = start_link_hr(scene, caster, o);
  refine_link_hr(scene, caster, o, std::numeric_limits<double>::infinity(), s, {}, {});
  const double start = largest_oracle(s);
  refine_link_hr(scene, caster, o, start / 100, s, {}, {});
  const ClusterTree& t = s.clusters;
  ClusterLeafLight before = cluster_leaf_light(t, s.hierarchy, s.cluster_links, caster, 1e-2, 0);
  ClusterLeafLight before_too = before;
  refine_link_hr(scene, caster, o, start / 200, s, {}, {});
  const ClusterLeafLight kept =
      cluster_leaf_light(t, s.hierarchy, s.cluster_links, caster, 1e-2, 0, 1, weighed_patches, {}, &before);
  EXPECT_TRUE(before.leaf.empty());  // its arrays taken over: the links kept lead, in its order
  ClusterLeafLight anew = cluster_leaf_light(t, s.hierarchy, s.cluster_links, caster, 1e-2, 0);
  std::printf("measured: %d leaves, %zu links with a cluster end, %d kept\n", count_leaves(s.hierarchy),
              s.cluster_links.size(), kept.kept);
  EXPECT_GT(kept.kept, 0);
  EXPECT_LT(kept.kept, static_cast<int>(s.cluster_links.size()));
  EXPECT_EQ(anew.kept, 0);
  expect_same_entries(kept, anew);
  // The links in another order than the previous solve's: their entries are copied, the same.
  const std::vector<ClusterLink> reversed(s.cluster_links.rbegin(), s.cluster_links.rend());
  const ClusterLeafLight copied =
      cluster_leaf_light(t, s.hierarchy, reversed, caster, 1e-2, 0, 1, weighed_patches, {}, &before_too);
  const ClusterLeafLight reversed_anew = cluster_leaf_light(t, s.hierarchy, reversed, caster, 1e-2, 0);
  EXPECT_FALSE(before_too.leaf.empty());
  EXPECT_EQ(copied.kept, kept.kept);
  expect_same_entries(copied, reversed_anew);
  // Weighed with lines, nothing is kept from a solve without.
  const ClusterLeafLight with_lines =
      cluster_leaf_light(t, s.hierarchy, s.cluster_links, caster, 1e-2, 4, 1, weighed_patches, {}, &anew);
  EXPECT_EQ(with_lines.kept, 0);
}

// Two panels light a floor over a low wall, whose penumbra crosses the floor: a link from the
// panels' cluster to the floor, whose light is all the floor receives or a part of it. At one
// height the panels tile a square (a flat cluster); the second lower, they do not.
struct PanelsOverAWall {
  Scene scene;
  RayCaster caster;
  ClusterTree t;
  Hierarchy h;
  int floor = 0, panels = 0;

  explicit PanelsOverAWall(double second_panel_height = 2)
      : scene(test::make_scene({{rectangle(1, 0, 0, 4, 0, 4), grey, {}},  // the floor
                                {rectangle(1, 2, 1.5, 2, 1, 2, true), grey, {}},
                                {rectangle(1, second_panel_height, 2, 2.5, 1, 2, true), grey, {}},
                                {rectangle(0, 2.5, 0, 1, 0, 4, true), grey, {}}},  // the wall
                               false, {.cut = false})),
        caster(scene),
        t(build_cluster_tree(scene)),
        h(make_hierarchy(scene)) {
    for (int child : t.clusters[0].children)
      if (is_cluster(child) && node_bounds(t, h, child).lower.y > 1) panels = child;
    for (int p : {1, 2}) h.elements[p].radiosity = {1, 1, 1};
    pull_cluster_radiosity(t, h);
  }

  // The floor's leaves received, at the last solve, `times` what a link of form factor F brings.
  void floor_received(double times, double F) {
    for (Element& el : h.elements)
      if (el.is_leaf() && el.surface.patch == floor) el.irradiance = Rgb{1, 1, 1} * (times * F);
  }

  static constexpr Rgb grey{0.5, 0.5, 0.5};
};

// A leaf's share of a link's light follows its visible fraction, read from a few lines: where
// the link brings most of the leaf's light, that fraction's noise is the leaf's, so it takes
// more lines there.
TEST(Clusters, ALinkThatBringsMostOfALeafsLightReadsItsVisibilityWithMoreLines) {
  PanelsOverAWall s;
  auto& [scene, caster, t, h, floor, panels] = s;
  ASSERT_LT(panels, 0) << "the panels are not a cluster of their own";
  ASSERT_EQ(t.clusters[cluster_index(panels)].count, 2);
  for (int level = 0, first = floor, count = 1; level < 3; ++level) {  // 64 leaves
    const int next = static_cast<int>(h.elements.size());
    for (int e = first; e < first + count; ++e) split(h, e);
    first = next, count *= 4;
  }
  ClusterLink link;
  link.link.receiver = floor, link.link.source = panels;
  set_cluster_transport(link, t, h, 4096, 3, caster, scene.total_area, tolerance);
  ASSERT_GT(link.link.visibility, 0.1);
  ASSERT_LT(link.link.visibility, 0.9);
  // The floor's leaves received, at the last solve, as much as the link brings, or 1,000 times
  // more; the link lights them alone, or with copies of it (as a hundred links light each leaf
  // of RenderPark's office), where those that bring little take half the lines.
  auto weighed = [&](double received, int lines, int copies = 1) {
    s.floor_received(received, link.link.form_factor);
    const ClusterLeafLight light =
        cluster_leaf_light(t, h, std::vector<ClusterLink>(copies, link), caster, 1e-2, lines, 7);
    std::map<int, double> factor;
    for (std::size_t k = light.first[0]; k < light.first[1]; ++k) factor[light.leaf[k]] = light.factor[k];
    return std::pair{factor, light.receiving_lines[0]};
  };
  const auto [truth, truth_lines] = weighed(1e6, 1024);
  EXPECT_EQ(truth_lines, 1024);
  double mean = 0;
  for (const auto& [leaf, f] : truth) mean += f / 64;
  auto rms_off = [&](const std::map<int, double>& factor) {
    double sum = 0;
    for (const auto& [leaf, f] : truth) {
      const auto found = factor.find(leaf);
      const double off = (found == factor.end() ? 0 : found->second) - f;
      sum += off * off / 64;
    }
    return std::sqrt(sum) / mean;
  };
  const auto [most, most_lines] = weighed(1, 2);
  const auto [little, little_lines] = weighed(1000, 2);
  const auto [four, four_lines] = weighed(1000, 4);
  std::printf("measured: leaves' shares off by %.1f%% rms with %d lines a leaf, %.1f%% with %d, %.1f%% with %d\n",
              100 * rms_off(most), most_lines, 100 * rms_off(little), little_lines, 100 * rms_off(four), four_lines);
  EXPECT_EQ(most_lines, 2 * max_share_scale);
  EXPECT_EQ(little_lines, 2);
  EXPECT_EQ(four_lines, 4);
  EXPECT_LT(rms_off(most), 0.02);
  EXPECT_GT(rms_off(four), 2 * rms_off(most));  // the 4 lines every leaf took before
  // Copies enough that the scene's leaves are lit by 100 on average (the floor's 64 of 67).
  const int enough = (100 * count_leaves(h) + 63) / 64;
  EXPECT_EQ(weighed(1000, 4, enough).second, 2);
  EXPECT_EQ(weighed(1000, 4, enough - 1).second, 4);
}

// A link's share of its receiver's light is read from the leaves' light at the last solve, so a
// leaf split since then takes its parent's: the receiver received as much as before.
TEST(Clusters, ALeafSplitSinceTheLastSolveKeepsItsLightForTheShares) {
  PanelsOverAWall s;
  auto& [scene, caster, t, h, floor, panels] = s;
  h.elements[floor].irradiance = {2, 3, 4};
  const Rgb before = received_by(t, received_light(t, h), floor);
  const int first = split(h, floor);
  split(h, first);
  const Rgb after = received_by(t, received_light(t, h), floor);
  for (double Rgb::*c : {&Rgb::r, &Rgb::g, &Rgb::b}) EXPECT_NEAR(after.*c, before.*c, 1e-9 * before.*c);
  EXPECT_NEAR(before.g, 3 * scene.patches[floor].area, 1e-9 * before.g);
}

// A link's form factor is as noisy as its points make it, and that noise moves its receiver's
// light by the share of it that the link brings: the link takes a quarter of cluster_samples
// where that share is small, up to 8 times as many where it is large, and a link kept from an
// earlier pass is sampled again when its share grows. Between two polygons (the panels at one
// height, a flat cluster) the form factor is integrated: the lines start from an element
// link's count, and only a partly visible link takes more.
TEST(Clusters, ALinkThatBringsMostOfItsReceiversLightTakesMorePoints) {
  for (double second_panel_height : {1.9, 2.0}) {
    PanelsOverAWall s(second_panel_height);
    auto& [scene, caster, t, h, floor, panels] = s;
    ASSERT_LT(panels, 0) << "the panels are not a cluster of their own";
    const bool integrated = t.clusters[cluster_index(panels)].flat;
    ASSERT_EQ(integrated, second_panel_height == 2.0);
    SolveOptions o;
    o.oracle = "tp";
    const Refiner refiner(scene, caster, o);
    std::vector<ClusterLink> links(1);
    links[0].link.receiver = floor, links[0].link.source = panels;
    s.floor_received(1e6, 1);  // the link brings a millionth of the floor's light at most
    refiner.complete_cluster_transport(h, t, links);
    const int fewest = integrated ? o.transport_samples : o.cluster_samples / 4;
    EXPECT_EQ(links[0].points, fewest);
    ClusterLink alone = links[0];
    set_cluster_transport(alone, t, h, fewest, o.seed, caster, scene.total_area, tolerance);
    EXPECT_EQ(links[0].link.form_factor, alone.link.form_factor);
    ASSERT_GT(links[0].link.visibility, 0);  // the wall's penumbra
    ASSERT_LT(links[0].link.visibility, 1);
    s.floor_received(1, links[0].link.form_factor);  // all the floor's light
    refiner.complete_cluster_transport(h, t, links);
    EXPECT_EQ(links[0].points, fewest * max_share_scale);
    set_cluster_transport(alone, t, h, fewest * max_share_scale, o.seed, caster, scene.total_area, tolerance);
    EXPECT_EQ(links[0].link.form_factor, alone.link.form_factor);
    s.floor_received(1e6, 1);  // a link sampled with more than it needs keeps them
    refiner.complete_cluster_transport(h, t, links);
    EXPECT_EQ(links[0].points, fewest * max_share_scale);
    if (!integrated) continue;
    // Wholly visible (the panels to the wall's top, which nothing hides), an integrated link
    // keeps its first lines, whatever share of its receiver's light it brings.
    links.assign(1, {});
    const int wall = 3;
    links[0].link.receiver = wall, links[0].link.source = panels;
    for (Element& el : h.elements) el.irradiance = {};  // so every share is the largest
    refiner.complete_cluster_transport(h, t, links);
    EXPECT_EQ(links[0].link.visibility, 1);
    EXPECT_EQ(links[0].points, fewest);
  }
  // share_scale's steps: 1 below 1/512, doubling with 1 + 512 share.
  EXPECT_EQ(share_scale(0), 1);
  EXPECT_EQ(share_scale(1.0 / 513), 1);
  EXPECT_EQ(share_scale(1.0 / 512), 2);
  EXPECT_EQ(share_scale(3.0 / 512), 4);
  EXPECT_EQ(share_scale(1), max_share_scale);
}

// A link with a cluster end that its lines find wholly hidden delivers nothing: it lights no
// leaf and carries no leaf's light (most such links in RenderPark's office are), while every
// other link still lights some.
TEST(Clusters, AWhollyHiddenLinkLightsNoLeaf) {
  const auto& [scene, with, without] = room_both_ways();
  const ClusterLeafLight& light = with.leaf_light;
  ASSERT_EQ(light.first.size(), with.cluster_links.size() + 1);
  int hidden = 0, lit = 0;
  for (size_t k = 0; k < with.cluster_links.size(); ++k) {
    const Link& l = with.cluster_links[k].link;
    const std::size_t received = light.first[k + 1] - light.first[k],
                      sent = light.sent_first[k + 1] - light.sent_first[k];
    if (l.form_factor == 0) {
      ++hidden;
      EXPECT_EQ(received, 0u) << k;
      EXPECT_EQ(sent, 0u) << k;
    } else {
      ++lit;
      EXPECT_GT(received, 0u) << k;
      EXPECT_GT(sent, 0u) << k;
    }
  }
  std::printf("measured: %d links with a cluster end wholly hidden, %d lit\n", hidden, lit);
  EXPECT_GT(hidden, 0);
  EXPECT_GT(lit, 0);
}

TEST(Clusters, AFurnishedRoomNeedsFarFewerLinksThanAllPairs) {
  const auto& [scene, with, without] = room_both_ways();
  const double lost = 1 - with.stats.absorbed.g / with.stats.emitted.g;
  std::printf("measured: %zu patches; %d links (%d with a cluster end) against %d from all pairs; %.2f%% lost\n",
              scene.patches.size(), with.stats.links, with.stats.cluster_links, without.stats.links, 100 * lost);
  EXPECT_GT(with.stats.cluster_links, 0);
  EXPECT_LT(with.stats.links, without.stats.links);
  EXPECT_LT(std::fabs(lost), 0.01);
  const double total = (with.stats.absorbed.g + without.stats.absorbed.g) / 2;
  EXPECT_NEAR(with.stats.absorbed.g / total, without.stats.absorbed.g / total, 0.005);
}

// The information of the links with a cluster end reaches the leaves they light: the room's
// H_dv through clusters is that from all pairs of patches on the same number of leaves (1.1%
// apart), and I_dv 6% below it, as a link between coarser ends holds less of the mutual
// information (eq. 11; the rest is its delta). Without the cluster links' part, H_dv read 24%
// low and I_dv 11%.
TEST(Clusters, TheFieldsCarryTheInformationOfClusterLinks) {
  const auto& [scene, solved_with, without] = room_both_ways();
  const double entropy = solved_with.stats.entropy, mutual_information = solved_with.stats.mutual_information;
  std::printf("measured: H_dv %.4f through clusters, %.4f from all pairs; I_dv %.4f, %.4f; %d and %d leaves\n", entropy,
              without.stats.entropy, mutual_information, without.stats.mutual_information, solved_with.stats.leaves,
              without.stats.leaves);
  EXPECT_NEAR(entropy / without.stats.entropy, 1, 0.03);
  EXPECT_GT(mutual_information / without.stats.mutual_information, 0.9);
  Solution with = solved_with;
  compute_fields(scene, with, with.stats.eps);  // without the leaves' light from the cluster links
  std::printf("measured: without the cluster links' part, H_dv %.4f, I_dv %.4f\n", with.stats.entropy,
              with.stats.mutual_information);
  EXPECT_LT(with.stats.entropy, 0.9 * entropy);
  EXPECT_LT(with.stats.mutual_information, mutual_information);
}

TEST(Clusters, TheOutputShowsClustersAndTheirLinks) {
  const Scene scene = test::furnished_room();
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "tp";
  o.target_elements = 600;
  o.clustering = true;
  const Solution s = solve(scene, caster, o);
  const auto links = links_grid(s);
  ASSERT_EQ(links->GetNumberOfCells(), s.stats.links);
  vtkDataArray* receiver_cluster = links->GetCellData()->GetArray("receiver_cluster");
  vtkDataArray* receiver_id = links->GetCellData()->GetArray("receiver_id");
  ASSERT_NE(receiver_cluster, nullptr);
  int from_clusters = 0;
  for (size_t k = 0; k < s.cluster_links.size(); ++k) {
    const vtkIdType c = static_cast<vtkIdType>(s.links.size() + k);
    const Link& l = s.cluster_links[k].link;
    EXPECT_EQ(receiver_cluster->GetComponent(c, 0), is_cluster(l.receiver) ? cluster_index(l.receiver) : -1);
    EXPECT_EQ(receiver_id->GetComponent(c, 0), is_cluster(l.receiver) ? -1 : l.receiver);
    from_clusters += is_cluster(l.receiver);
  }
  EXPECT_GT(from_clusters, 0);
  const auto boxes = clusters_grid(s);
  ASSERT_EQ(boxes->GetNumberOfCells(), s.stats.clusters);
  vtkDataArray* patches = boxes->GetCellData()->GetArray("patches");
  ASSERT_NE(patches, nullptr);
  EXPECT_EQ(patches->GetComponent(0, 0), static_cast<double>(scene.patches.size()));  // the root holds all
  vtkDataArray* planarity = boxes->GetCellData()->GetArray("planarity");
  ASSERT_NE(planarity, nullptr);
  std::array<int, 3> kinds{};
  for (vtkIdType c = 0; c < boxes->GetNumberOfCells(); ++c) {
    const Cluster& cl = s.clusters.clusters[c];
    EXPECT_EQ(planarity->GetComponent(c, 0), cl.flat ? 2 : cl.planar ? 1 : 0) << c;
    ++kinds[cl.flat ? 2 : cl.planar ? 1 : 0];
  }
  EXPECT_GT(kinds[0], 0);             // the room's boxes
  EXPECT_GT(kinds[1] + kinds[2], 0);  // pieces of its floor
  double bounds[6];
  boxes->GetCell(0)->GetBounds(bounds);
  EXPECT_DOUBLE_EQ(bounds[0], s.clusters.clusters[0].bounds.lower.x);
  EXPECT_DOUBLE_EQ(bounds[5], s.clusters.clusters[0].bounds.upper.z);
}

}  // namespace
}  // namespace hrad
