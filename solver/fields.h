#pragma once
// Per-element information fields and the scene's information measures (eqs. 6-8), from the
// links each element and its ancestors gather from (for hmcr: the pairs its rays accepted).

#include "solver/solution.h"

namespace hrad {

// `light`: how the solve's links with a cluster end lit the leaves (cluster.h); their part of
// the leaves' rows is left out without it.
void compute_fields(const Scene& scene, Solution& solution, double eps, const ClusterLeafLight& light = {});

}  // namespace hrad
