#include "solver/hr/link_hr.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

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
  LinksByElement by_receiver = group_carrying_by_receiver(s.hierarchy, s.links);  // reordered by the corrections
  const auto corrections_start = Clock::now();  // the gathering needs by_receiver either way
  RowCorrection how{.correct = correction == Correction::full,
                    .tolerance = options.quadrature_tolerance,
                    .smooth = options.smooth_links,
                    .caster = &caster,
                    .noise = options.correction_noise,
                    .lines = options.correction_lines,
                    .seed = options.seed,
                    .limits = options.limits};
  // The cluster links' light on the leaves, kept from the last solve where nothing changed.
  // Only the final solve's leaves weigh their visibility by lines; before, they guide refinement.
  const int leaf_lines = correction == Correction::full ? 4 : 0;
  if (s.leaf_light.lines != leaf_lines) s.leaf_light = {};  // nothing to keep: freed first
  s.leaf_light = cluster_leaf_light(s.clusters, s.hierarchy, s.cluster_links, caster, options.quadrature_tolerance,
                                    leaf_lines, options.seed, weighed_patches, options.limits.stop, &s.leaf_light);
  const ClusterLeafLight& leaf_light = s.leaf_light;
  if (how.correct && !s.cluster_links.empty())
    how.cluster_column = cluster_columns(s.hierarchy, s.clusters, s.cluster_links, leaf_light);
  CorrectionCost cost;
  const RowScales rows = [&] {
    // Only the corrections read the links by source, and not while gathering.
    LinksByElement by_source =
        correction == Correction::none ? LinksByElement{} : group_carrying_by_source(s.hierarchy, s.links);
    return correction == Correction::patch_sources
               ? patch_source_scales(s.hierarchy, s.links, by_receiver, by_source)
               : row_scales(s.hierarchy, s.links, by_receiver, std::move(by_source), how, &cost);
  }();
  st.rays += cost.rays;
  st.correction_rays += cost.rays;
  if (correction != Correction::none) st.correction_seconds = seconds_since(corrections_start);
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
}

void complete_stats(Solution& s, std::uint64_t rays) {
  SolveStats& st = s.stats;
  st.leaves = count_leaves(s.hierarchy);
  st.elements = static_cast<int>(s.hierarchy.elements.size());
  st.clusters = static_cast<int>(s.clusters.clusters.size());
  st.cluster_links = static_cast<int>(s.cluster_links.size());
  st.links = static_cast<int>(s.links.size()) + st.cluster_links;
  st.rays = rays;
}

}  // namespace

Solution start_link_hr(const Scene& scene, const RayCaster& caster, const SolveOptions& options) {
  const auto rays_before = caster.rays_cast();
  Refiner refiner(scene, caster, options);
  Solution s;
  s.hierarchy = make_hierarchy(scene);
  s.stats.oracle = options.oracle;
  if (options.oracle == "uniform") {
    s.links = refiner.uniform_links(s.hierarchy, options.target_elements > 0 ? options.target_elements : 1000);
  } else if (options.clustering) {
    s.clusters = build_cluster_tree(scene);
    if (!s.clusters.clusters.empty())
      s.cluster_links = {refiner.make_cluster_link(s.hierarchy, s.clusters, s.clusters.root(), s.clusters.root())};
  } else {
    s.links = refiner.initial_links(s.hierarchy);
  }
  complete_stats(s, caster.rays_cast() - rays_before);
  return s;
}

void refine_link_hr(const Scene& scene, const RayCaster& caster, const SolveOptions& options, double eps, Solution& s,
                    const Progress& progress, const PassObserver& on_pass) {
  const auto rays_before = caster.rays_cast();
  SolveStats& st = s.stats;
  const std::uint64_t rays_until_now = st.rays;
  const auto rays = [&] { return rays_until_now + (caster.rays_cast() - rays_before); };
  Refiner refiner(scene, caster, options);
  st.leaf_budget = options.max_leaves;
  // A refined solution is solved already: it needs no solve unless something is refined.
  const bool solved = st.passes > 0;
  const bool clustering = !s.clusters.clusters.empty();
  for (int pass = 1; pass <= options.max_passes; ++pass) {
    const auto t = Clock::now();
    int refined = 0;
    // Under a leaf budget the element links go first as well: the budget may raise eps, and the
    // links with a cluster end are then refined to the raised one. The element links that their
    // refinement makes are refined after it.
    const bool elements_first = refiner.oracle() && options.max_leaves > 0;
    if (elements_first) refined += refiner.refine(s.hierarchy, s.links, eps);
    const bool refine_clusters = clustering && (pass == 1 || refiner.oracle());
    if (refine_clusters) {
      pull_cluster_radiosity(s.clusters, s.hierarchy);
      refined += refiner.refine_clusters(s.hierarchy, s.clusters, s.cluster_links, s.links, eps);
    }
    if (refiner.oracle() && (!elements_first || refine_clusters)) refined += refiner.refine(s.hierarchy, s.links, eps);
    if (refined == 0 && (pass > 1 || solved)) break;
    refiner.complete_transport(s.hierarchy, s.links);
    refiner.complete_cluster_transport(s.hierarchy, s.clusters, s.cluster_links);
    st.refine_seconds += seconds_since(t);
    ++st.passes;
    st.eps = eps;
    if (progress)
      progress("pass " + std::to_string(st.passes) + ": " + std::to_string(count_leaves(s.hierarchy)) + " leaves, " +
               std::to_string(s.links.size()) + " links; solving");
    solve_links(scene, caster, s, options, Correction::none);
    if (on_pass) {
      compute_fields(scene, s, st.eps, s.leaf_light);
      complete_stats(s, rays());
      on_pass(s);
    }
    if (!refiner.oracle()) break;
  }
  st.eps = eps;
  complete_stats(s, rays());
}

void correct_rows_and_solve(const Scene& scene, const RayCaster& caster, Solution& s, const SolveOptions& options,
                            const Progress& progress) {
  if (options.correct_rows) {
    if (progress) progress("correcting rows and solving again");
    // The uniform baseline's receivers are leaves, its sources whole patches: its rows need no
    // correction, and its sending one has a shortcut (the full one would cost leaves x links).
    solve_links(scene, caster, s, options, options.oracle == "uniform" ? Correction::patch_sources : Correction::full);
  }
  // Only the output reads the fields: made once, here, of the links' last oracle values and
  // epsilon (also where the search's last round refined nothing). Made after every pass (on one
  // thread, over every link) they were a tenth of a TP solve's wall time at 20,000 leaves.
  compute_fields(scene, s, s.stats.eps, s.leaf_light);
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

double largest_oracle(const Solution& s) {
  double largest = 0;
  for (const Link& l : s.links) largest = std::max(largest, l.oracle);
  for (const ClusterLink& l : s.cluster_links) largest = std::max(largest, l.link.oracle);
  return largest;
}

}  // namespace hrad
