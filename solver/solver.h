#pragma once
// The two solvers behind one call. Link hierarchical radiosity (hr/, Hanrahan, Salzman,
// Aupperle 1991) stores its links and solves by Jacobi iteration; hierarchical Monte Carlo
// radiosity (hmcr/, Bekaert et al. 1998) stores none and refines per ray. Both refine with the
// oracles of oracle.h, and both find epsilon for a target leaf count (epsilon_search.h).

#include "solver/solution.h"

namespace hrad {

class RayCaster;

Solution solve(const Scene& scene, const RayCaster& caster, const SolveOptions& options, const Progress& progress = {},
               const PassObserver& on_pass = {});

std::vector<std::string> method_names();  // hr hmcr

}  // namespace hrad
