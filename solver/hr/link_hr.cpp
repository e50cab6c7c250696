#include "solver/hr/link_hr.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "solver/fields.h"
#include "solver/hr/gatherer.h"
#include "solver/hr/refiner.h"
#include "solver/parallel.h"
#include "solver/ray_caster.h"

namespace hrad {

namespace {

enum class Correction { none, full, patch_sources };

// Solves the linear system on the current links, with the leaves' row corrections (rows.h).
void solve_links(const Scene& scene, const RayCaster& caster, Solution& s, const SolveOptions& options,
                 Correction correction) {
  const auto t = Clock::now();
  SolveStats& st = s.stats;
  const LinksByElement by_receiver = group_by_receiver(s.hierarchy, s.links);
  // Only the corrections read the links by source.
  const LinksByElement by_source =
      correction == Correction::none ? LinksByElement{} : group_by_source(s.hierarchy, s.links);
  RowCorrection how{.correct = correction == Correction::full,
                    .tolerance = options.quadrature_tolerance,
                    .caster = &caster,
                    .noise = options.correction_noise,
                    .lines = options.correction_lines,
                    .seed = options.seed,
                    .limits = options.limits};
  // Per leaf visibility only in the final, corrected solve: the passes before guide refinement.
  const ClusterLeafLight leaf_light =
      cluster_leaf_light(s.clusters, s.hierarchy, s.cluster_links, caster, options.quadrature_tolerance,
                         correction == Correction::full ? 4 : 0, options.seed, weighed_patches, options.limits.stop);
  if (how.correct && !s.cluster_links.empty())
    how.cluster_column = cluster_columns(s.hierarchy, s.clusters, s.cluster_links, leaf_light);
  CorrectionCost cost;
  const RowScales rows = correction == Correction::patch_sources
                             ? patch_source_scales(s.hierarchy, s.links, by_receiver, by_source)
                             : row_scales(s.hierarchy, s.links, by_receiver, by_source, how, &cost);
  st.rays += cost.rays;
  st.correction_rays += cost.rays;
  if (correction != Correction::none) st.correction_seconds = seconds_since(t);
  st.rays += leaf_light.rays;
  st.correction_rays += leaf_light.rays;
  Gatherer gatherer(scene, s.hierarchy, s.links, by_receiver, rows, s.clusters, s.cluster_links, leaf_light);
  const Iteration it = gatherer.solve(options.tolerance, options.max_iterations, options.limits.stop);
  st.solve_seconds += seconds_since(t);
  st.iterations += it.count;
  st.residual = it.residual;
  st.converged = it.converged;
  st.clamped_rows = rows.clamped;
  st.rows_corrected = correction != Correction::none;
  st.absorbed = gatherer.absorbed();
  st.emitted = scene.emitted_power;
  st.escaped = st.emitted - st.absorbed;
  // Here, where the leaves' light from the cluster links is known (the final solve's with the
  // visibility of their lines).
  compute_fields(scene, s, st.eps, leaf_light);
}

void complete_stats(const RayCaster& caster, Solution& s, std::uint64_t rays_before) {
  SolveStats& st = s.stats;
  st.leaves = count_leaves(s.hierarchy);
  st.elements = static_cast<int>(s.hierarchy.elements.size());
  st.clusters = static_cast<int>(s.clusters.clusters.size());
  st.cluster_links = static_cast<int>(s.cluster_links.size());
  st.links = static_cast<int>(s.links.size()) + st.cluster_links;
  st.rays = caster.rays_cast() - rays_before;
}

}  // namespace

std::optional<Solution> solve_link_hr(const Scene& scene, const RayCaster& caster, const SolveOptions& options,
                                      double eps, const Progress& progress, const PassObserver& on_pass,
                                      int leaf_limit) {
  const auto rays_before = caster.rays_cast();
  Refiner refiner(scene, caster, options);
  Solution s;
  s.hierarchy = make_hierarchy(scene);
  SolveStats& st = s.stats;
  st.oracle = options.oracle;
  st.eps = eps;
  st.leaf_budget = options.max_leaves;

  const bool clustering = options.clustering && options.oracle != "uniform";
  if (options.oracle == "uniform") {
    s.links = refiner.uniform_links(s.hierarchy, options.target_elements > 0 ? options.target_elements : 1000);
  } else if (clustering) {
    s.clusters = build_cluster_tree(scene);
    if (!s.clusters.clusters.empty())
      s.cluster_links = {refiner.make_cluster_link(s.hierarchy, s.clusters, s.clusters.root(), s.clusters.root())};
  } else {
    s.links = refiner.initial_links(s.hierarchy);
  }
  for (int pass = 1; pass <= options.max_passes; ++pass) {
    const auto t = Clock::now();
    int refined = 0;
    if (clustering && (pass == 1 || refiner.oracle())) {
      pull_cluster_radiosity(s.clusters, s.hierarchy);
      const int split = refiner.refine_clusters(s.hierarchy, s.clusters, s.cluster_links, s.links, eps, leaf_limit);
      if (split < 0) return std::nullopt;
      refined += split;
    }
    if (refiner.oracle()) {
      const int split = refiner.refine(s.hierarchy, s.links, eps, leaf_limit);
      if (split < 0) return std::nullopt;
      refined += split;
    }
    if (pass > 1 && refined == 0) break;
    refiner.complete_transport(s.hierarchy, s.links);
    refiner.complete_cluster_transport(s.hierarchy, s.clusters, s.cluster_links);
    st.refine_seconds += seconds_since(t);
    st.passes = pass;
    if (progress)
      progress("pass " + std::to_string(pass) + ": " + std::to_string(count_leaves(s.hierarchy)) + " leaves, " +
               std::to_string(s.links.size()) + " links; solving");
    solve_links(scene, caster, s, options, Correction::none);
    if (on_pass) {
      complete_stats(caster, s, rays_before);
      on_pass(s);
    }
    if (!refiner.oracle()) break;
  }
  complete_stats(caster, s, rays_before);
  return s;
}

void correct_rows_and_solve(const Scene& scene, const RayCaster& caster, Solution& s, const SolveOptions& options,
                            const Progress& progress) {
  if (!options.correct_rows) return;
  if (progress) progress("correcting rows and solving again");
  // The uniform baseline's receivers are leaves, its sources whole patches: its rows need no
  // correction, and its sending one has a shortcut (the full one would cost leaves x links).
  solve_links(scene, caster, s, options, options.oracle == "uniform" ? Correction::patch_sources : Correction::full);
}

std::uint64_t count_initial_links(const Scene& scene, const StopToken& stop) {
  const size_t n = scene.patches.size();
  std::vector<std::uint64_t> per_receiver(n, 0);
  parallel_for_index(n, [&](size_t i) {
    stop.check();
    for (size_t j = 0; j < n; ++j) per_receiver[i] += can_interact(scene.patches[i], scene.patches[j]);
  });
  return std::accumulate(per_receiver.begin(), per_receiver.end(), std::uint64_t{0});
}

double largest_initial_oracle(const Scene& scene, const RayCaster& caster, const SolveOptions& options) {
  Refiner refiner(scene, caster, options);
  Hierarchy h = make_hierarchy(scene);
  std::vector<Link> links;
  std::vector<ClusterLink> cluster_links;
  ClusterTree clusters;
  if (options.clustering) {
    // The links that the root's link with itself is split into before any oracle is asked.
    clusters = build_cluster_tree(scene);
    pull_cluster_radiosity(clusters, h);
    if (!clusters.clusters.empty())
      cluster_links = {refiner.make_cluster_link(h, clusters, clusters.root(), clusters.root())};
    refiner.refine_clusters(h, clusters, cluster_links, links, std::numeric_limits<double>::infinity());
  } else {
    links = refiner.initial_links(h);
  }
  double largest = 0;
  for (const Link& l : links)
    largest = std::max(
        largest, l.oracle_factor * max_channel(refiner.reflectance(h, l.receiver) * h.elements[l.source].radiosity));
  for (const auto& [l, receiving, sending] : cluster_links)
    largest = std::max(largest, l.oracle_factor * max_channel(refiner.reflectance(h, clusters, l.receiver) *
                                                              node_radiosity(clusters, h, l.source)));
  return largest;
}

}  // namespace hrad
