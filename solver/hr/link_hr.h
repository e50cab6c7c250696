#pragma once
// Link hierarchical radiosity (Hanrahan, Salzman, Aupperle 1991) with Monte Carlo form factors:
// refine / solve / refine with plain hierarchical radiosity, as the paper's oracles assume (the
// first refinement uses B = E); the row corrections (rows.h), which do not change what is
// refined, are left to the end.

#include <cstdint>

#include "solver/solution.h"

namespace hrad {

class RayCaster;

// The patches' hierarchy and the initial links: a link between every pair of patches that can
// interact, the root cluster's link with itself (options.clustering), or the uniform baseline's.
Solution start_link_hr(const Scene& scene, const RayCaster& caster, const SolveOptions& options);

// Refine / solve rounds at eps (at most options.max_passes) until no link asks for more. From a
// start, the first round's oracles see B = E; from a refined solution, its last solve, so that
// a solution can be refined further at a smaller epsilon (the epsilon search, epsilon_search.h).
// Costs and rays add up in s.stats. The fields (fields.h) are made only for the passes that
// on_pass observes; correct_rows_and_solve makes the final ones.
void refine_link_hr(const Scene& scene, const RayCaster& caster, const SolveOptions& options, double eps, Solution& s,
                    const Progress& progress, const PassObserver& on_pass);

// If options.correct_rows, corrects each leaf's row and column (rows.h) and solves again; either
// way, makes the solution's fields (fields.h).
void correct_rows_and_solve(const Scene& scene, const RayCaster& caster, Solution& solution,
                            const SolveOptions& options, const Progress& progress);

// Link HR's initial links: the pairs of patches that face each other. It grows with the square
// of the input, so a furnished scene is refused before memory runs out.
std::uint64_t count_initial_links(const Scene& scene, const StopToken& stop = {});

// The largest oracle value on a solution's links when they were last refined: refined at an
// infinite epsilon from the start, where the epsilon search starts.
double largest_oracle(const Solution& s);

}  // namespace hrad
