#pragma once
// The search for the epsilon that gives a target leaf count: hmcr's by independent trials, link
// HR's by refining one solution at falling epsilons.

#include <functional>
#include <optional>

#include "solver/solution.h"

namespace hrad {

// One solve at epsilon under a leaf budget (max_leaves > 0: granted to what asks most); nullopt
// as soon as its leaves pass leaf_limit (> 0). Must be deterministic: the best trial may be
// run again (with the observer, or if it was not the last).
using TrialSolve =
    std::function<std::optional<Solution>(double eps, int max_leaves, int leaf_limit, const PassObserver& on_pass)>;

// Within 3% of `target` leaves, starting from `start`, an epsilon at which nothing is refined.
// Returns the best trial's solution, with stats.searches and stats.search_seconds filled.
Solution search_epsilon(int target, double start, const TrialSolve& trial, const Progress& progress,
                        const PassObserver& on_pass);

// Refines `s` further at eps, in at most `passes` refine / solve rounds, under the leaf budget
// it was made with.
using RefineFurther = std::function<void(Solution& s, double eps, int passes)>;

// From `start` (the largest oracle value on s's links) down, refines `s` at each epsilon of the
// search in turn, one round each, until its leaves come within 3% of `target`, which is also its
// leaf budget; then rounds at the last epsilon until nothing more is refined (`passes` at
// most). Each step costs what it adds and one solve, so the search costs about one refinement at
// the target and the solves between. Fills stats.searches (the steps) and stats.search_seconds.
Solution descend_epsilon(int target, double start, int passes, Solution s, const RefineFurther& refine,
                         const Progress& progress);

}  // namespace hrad
