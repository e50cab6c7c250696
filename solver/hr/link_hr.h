#pragma once
// Link hierarchical radiosity (Hanrahan, Salzman, Aupperle 1991) with Monte Carlo form factors:
// refine / solve / refine with plain hierarchical radiosity, as the paper's oracles assume (the
// first refinement uses B = E); the row corrections (rows.h), which do not change what is
// refined, are left to the end.

#include <cstdint>
#include <optional>

#include "solver/solution.h"

namespace hrad {

class RayCaster;

// One run at epsilon. With leaf_limit > 0, gives up (nullopt) as soon as the leaves exceed it.
std::optional<Solution> solve_link_hr(const Scene& scene, const RayCaster& caster, const SolveOptions& options,
                                      double eps, const Progress& progress, const PassObserver& on_pass,
                                      int leaf_limit);

// Corrects each leaf's row and column (rows.h) and solves again, if options.correct_rows.
void correct_rows_and_solve(const Scene& scene, const RayCaster& caster, Solution& solution,
                            const SolveOptions& options, const Progress& progress);

// The largest oracle value on the initial links: where the epsilon search starts.
// Link HR's initial links: the pairs of patches that face each other. It grows with the square
// of the input, so a furnished scene is refused before memory runs out.
std::uint64_t count_initial_links(const Scene& scene, const StopToken& stop = {});

double largest_initial_oracle(const Scene& scene, const RayCaster& caster, const SolveOptions& options);

}  // namespace hrad
