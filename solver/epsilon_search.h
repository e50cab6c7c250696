#pragma once
// The search for the epsilon that gives a target leaf count, for either solver.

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

}  // namespace hrad
