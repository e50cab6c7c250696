#pragma once
// Link-based hierarchical radiosity (Hanrahan, Salzman, Aupperle 1991) with Monte Carlo form
// factors and the refinement oracles of oracle.h; refine / solve / refine until no link
// changes (the first refinement uses B = E).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "solver/link.h"

namespace hrad {

class RayCaster;

struct SolveOptions {
  std::string oracle = "mi";           // tp ks rs ti is mi, or the baselines uniform and none
  double eps = 0;                      // refine while the oracle's value >= eps (ignored with target_elements)
  int target_elements = 0;             // > 0: search epsilon for this many leaves, within 3%
  int max_leaves = 0;                  // > 0: a leaf budget, granted to the links whose oracle asks most
  int samples = 0;                     // oracle lines; 0: the paper's counts
  int transport_samples = 10;          // lines per link where the oracle casts none (TP, TI, baselines)
  double quadrature_tolerance = 1e-2;  // of the adaptive cubature of unoccluded form factors
  // Exact inner integral by default: it stays bounded next to shared edges, where point pairs
  // have infinite variance (see the README for the measurement).
  FormFactorMethod form_factor = FormFactorMethod::point_to_polygon;
  bool correct_rows = true;  // finally, correct each leaf's row and column (rows.h) and solve again
  double min_area = 1e-5;    // no element below this fraction of A_T is split
  int max_depth = 12;
  std::uint64_t seed = 1;
  int max_passes = 4;       // refine/solve rounds
  double tolerance = 1e-6;  // relative change of B between iterations that ends a solve
  int max_iterations = 2000;
  int information_samples = 200000;  // rays for the estimate of I_v
};

struct SolveStats {
  std::string oracle;
  double eps = 0;
  int leaves = 0, elements = 0, links = 0;
  int passes = 0, iterations = 0, searches = 0;
  int leaf_budget = 0;  // the max_leaves refinement ran under, 0 if none
  std::uint64_t rays = 0;
  double refine_seconds = 0, solve_seconds = 0, search_seconds = 0;
  double correction_seconds = 0;  // part of solve_seconds
  bool rows_corrected = false;
  double residual = 0;
  bool converged = false;
  int clamped_rows = 0;            // leaves whose form factors summed above 1 (Monte Carlo noise), scaled to 1
  Rgb emitted, absorbed, escaped;  // W
  double entropy = 0;              // H_dv (6), bits
  double mutual_information = 0;   // I_dv (7), bits
  double continuous_mi = 0;        // I_v (8), bits, estimated from the scene (estimate_continuous_mi)
  double continuous_mi_error = 0;  // its standard error
  double delta = 0;                // I_v - I_dv, bits
  double link_delta = 0;           // sum of the links' delta_ij (15), bits
};

std::string describe(const SolveStats& stats);

// Per element, over the links it gathers from, its ancestors' included.
struct ElementFields {
  double entropy = 0;             // -sum F_ij log F_ij, bits
  double mutual_information = 0;  // sum of I_ij, each scaled to this element's share of its receiver
  double delta = 0;               // sum of delta_ij, likewise
  double oracle = 0;              // largest oracle value / eps; >= 1 asked for refinement
};

struct Solution {
  Hierarchy hierarchy;
  std::vector<Link> links;
  std::vector<ElementFields> fields;  // per element
  SolveStats stats;
};

using Progress = std::function<void(const std::string& stage)>;
// Called with the solution after each refine/solve pass, then once more with the final
// (row-corrected) one; with --target-elements, for the chosen epsilon only.
using PassObserver = std::function<void(const Solution& solution)>;

Solution solve(const Scene& scene, const RayCaster& caster, const SolveOptions& options, const Progress& progress = {},
               const PassObserver& on_pass = {});

}  // namespace hrad
