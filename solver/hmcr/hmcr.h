#pragma once
// Hierarchical Monte Carlo radiosity (Bekaert, Neumann, Neumann, Sbert, Willems 1998), the
// method the paper's oracles drove in RenderPark: stochastic Jacobi iterations that shoot rays
// in proportion to power, with the hierarchy refined per ray and no links stored.
//
// An iteration shoots N rays from the leaves, each leaf in proportion to the power it
// propagates (its unshot power in the first, incremental iterations; its total power in the
// regular iterations that follow, whose results are averaged), from a uniform point in a
// cosine-distributed direction. A ray's ends lie in a pair of patches; while the oracle asks
// for refinement of the pair, the larger element is split (lazily) and the descent goes on
// into the child that holds that end. The ray's power is deposited on the receiver element
// where the descent stops, and push-pull after the iteration makes every level consistent.
// With clustering the pair starts from the root cluster's with itself and descends through
// the cluster tree as link HR's links do (cluster.h): a pair accepted with a cluster end
// stops the refinement there, and its power goes to the patch or leaf it hit.
//
// Deterministic for a seed, whatever the threads: rays are keyed by (seed, iteration, ray),
// the descent reads a hierarchy that only changes between its rounds, splits and deposits are
// applied in ray order.

#include <optional>

#include "solver/solution.h"

namespace hrad {

class RayCaster;

// One run at epsilon with the ray budget options.rays. With leaf_limit > 0, gives up (nullopt)
// as soon as the leaves exceed it. Calls on_pass after every iteration.
std::optional<Solution> solve_hmcr(const Scene& scene, const RayCaster& caster, const SolveOptions& options, double eps,
                                   const Progress& progress, const PassObserver& on_pass, int leaf_limit);

// The largest oracle value on the patch pairs that rays from the emitters join (B = E): where
// the epsilon search starts. Samples rays instead of taking every pair of patches, so that it
// costs the same on a scene of many patches.
double largest_sampled_oracle(const Scene& scene, const RayCaster& caster, const SolveOptions& options);

// How the budget is spent: the first incremental iteration takes an eighth of it, later ones
// less in proportion to the unshot power, until that falls below 1% of the emitted power (or
// 3/8 of the budget is spent); the rest goes to regular iterations of about an eighth each.
struct RaySchedule {
  std::uint64_t first_incremental = 0, incremental_budget = 0, regular_size = 0;
  double unshot_fraction = 0.01;
};
RaySchedule ray_schedule(std::uint64_t rays);

}  // namespace hrad
