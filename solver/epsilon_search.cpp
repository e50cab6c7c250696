#include "solver/epsilon_search.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "solver/parallel.h"

namespace hrad {

namespace {
// How far to lower epsilon after a step that gave `leaves`: along the power law through it and
// the step before, at most a decade (a step far below the target gives a poor fit, and a smaller
// epsilon makes more links per leaf as well as more leaves).
struct Step {
  double eps, leaves;
};
double decades_down(double target, const Step& last, const std::optional<Step>& before) {
  if (!before || before->leaves >= last.leaves) return 1;
  const double slope = std::log10(last.leaves / before->leaves) / std::log10(before->eps / last.eps);
  return std::clamp(std::log10(target / last.leaves) / slope, 0.05, 1.0);
}
}  // namespace

// Leaves fall as epsilon grows, roughly as a power of it. Start where nothing is refined and
// come down along the power law fitted to the last two trials (decades_down); then interpolate
// log(leaves) against log(epsilon) in the bracket. A trial gives up once its leaves pass 1.2 x
// the target, so that overshooting costs little more than the target does.
Solution search_epsilon(int target_leaves, double start_eps, const TrialSolve& trial, const Progress& progress,
                        const PassObserver& on_pass) {
  const auto start = Clock::now();
  const double target = target_leaves;
  const int leaf_limit = static_cast<int>(1.2 * target);
  double eps = start_eps;
  std::optional<Step> above, below, previous;  // leaves above and below the target; the trial before the last
  // Only the last trial is kept, so that the search needs the memory of one solve; the best is
  // solved again (deterministically) if it was not the last.
  std::optional<Solution> last;
  int best_budget = 0, best_leaves = 0;
  double best_error = INFINITY, best_eps = eps;
  auto keep = [&](std::optional<Solution> s, int budget, double error) {
    const bool better = s && error < best_error;
    if (better) best_error = error, best_eps = s->stats.eps, best_budget = budget, best_leaves = s->stats.leaves;
    last = better ? std::move(s) : std::nullopt;
  };
  // A trial that passes the memory budget or the element limit counts as one that passed the
  // target: the search goes on with a coarser epsilon, and fails only if none comes close.
  std::optional<std::string> limited;
  auto too_fine_if_limited = [&](double eps, int max_leaves, int leaf_limit) {
    try {
      return trial(eps, max_leaves, leaf_limit, {});
    } catch (const LimitExceeded& e) {
      limited = e.what();
      return std::optional<Solution>{};
    }
  };
  int searches = 0;
  for (; searches < 40; ++searches) {
    last.reset();
    std::optional<Solution> s = too_fine_if_limited(eps, 0, leaf_limit);
    const double leaves = s ? s->stats.leaves : leaf_limit;  // at least, when it gave up
    const double error = std::fabs(leaves - target) / target;
    if (progress)
      progress("search " + std::to_string(searches + 1) + ": eps " + std::to_string(eps) + " gives " +
               (s ? std::to_string(s->stats.leaves) : "over " + std::to_string(leaf_limit)) + " leaves");
    keep(std::move(s), 0, error);
    if (error <= 0.03) break;
    const Step t{eps, leaves};
    (leaves > target ? above : below) = t;
    if (!above) {
      eps /= std::pow(10, decades_down(target, t, previous));
      previous = t;
      continue;
    }
    if (!below) {
      eps *= 10;
      continue;
    }
    if (above->eps / below->eps > 0.999) {
      // The count jumps across the target (ties, a cascade of splits, or radiosity feeding back
      // between passes): refine with the target as a leaf budget, granted to what asks most, at
      // an epsilon low enough for the budget to bind.
      for (double low = above->eps; best_error > 0.03 && searches < 40; low /= 2, ++searches) {
        last.reset();
        std::optional<Solution> c = too_fine_if_limited(low, target_leaves, 0);
        if (!c) break;  // even the budget of leaves passed a limit: finer would pass it again
        const int leaves_capped = c->stats.leaves;
        if (progress)
          progress("search " + std::to_string(searches + 1) + ": eps " + std::to_string(low) + " with a budget gives " +
                   std::to_string(leaves_capped) + " leaves");
        keep(std::move(c), target_leaves, std::fabs(leaves_capped - target) / target);
      }
      break;
    }
    const double f = (std::log(target) - std::log(below->leaves)) / (std::log(above->leaves) - std::log(below->leaves));
    eps = std::exp(std::log(below->eps) + std::clamp(f, 0.1, 0.9) * (std::log(above->eps) - std::log(below->eps)));
  }
  if (limited && best_error > 0.03)
    throw LimitExceeded(*limited + " (for " + std::to_string(target_leaves) + " leaves; within the limits, eps " +
                        std::to_string(best_eps) + " gave " +
                        (best_leaves > 0 ? std::to_string(best_leaves) + " leaves" : "none") + ")");
  // Replayed with the observer, if any, for its passes.
  Solution best = last && !on_pass ? std::move(*last) : *trial(best_eps, best_budget, 0, on_pass);
  best.stats.searches = searches + 1;
  best.stats.search_seconds = seconds_since(start);
  return best;
}

// A link refined at epsilon would be refined at any smaller one, so the solution at the last step
// is one refinement through the steps' epsilons: none of it is thrown away. With the target as
// the leaf budget no step passes it, and the last one is granted to the links that ask most.
Solution descend_epsilon(int target_leaves, double start_eps, int passes, Solution s, const RefineFurther& refine,
                         const Progress& progress) {
  const auto start = Clock::now();
  const double target = target_leaves;
  double eps = start_eps;
  std::optional<Step> previous;
  int steps = 0;
  while (steps < 40) {
    bool reached = false;
    try {
      refine(s, eps, 1);
      reached = s.stats.leaves >= 0.97 * target;
      if (reached && passes > 1) refine(s, s.stats.eps, passes - 1);
    } catch (const LimitExceeded& e) {
      throw LimitExceeded(std::string(e.what()) + " (for " + std::to_string(target_leaves) +
                          " leaves; within the limits, eps " + std::to_string(previous ? previous->eps : eps) +
                          " gave " +
                          (previous ? std::to_string(static_cast<int>(previous->leaves)) + " leaves" : "none") + ")");
    }
    ++steps;
    const Step step{eps, static_cast<double>(s.stats.leaves)};
    if (progress)
      progress("search " + std::to_string(steps) + ": eps " + std::to_string(s.stats.eps) + " gives " +
               std::to_string(s.stats.leaves) + " leaves");
    if (reached) break;
    eps /= std::pow(10, decades_down(target, step, previous));
    previous = step;
  }
  s.stats.searches = steps;
  s.stats.search_seconds = seconds_since(start);
  return s;
}

}  // namespace hrad
