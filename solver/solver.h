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
  std::string oracle = "mi";  // tp ks rs ti is mi, or the baselines uniform and none
  double eps = 0;             // refine while the oracle's value >= eps (ignored with target_elements)
  int target_elements = 0;    // > 0: search epsilon for this many leaves, within 3%
  int samples = 0;            // oracle lines; 0: the paper's counts
  int transport_samples = 10; // lines per link where the oracle casts none (TP, TI, baselines)
  // Exact inner integral by default: it stays bounded next to shared edges, where point pairs
  // have infinite variance (see the README for the measurement).
  FormFactorMethod form_factor = FormFactorMethod::point_to_polygon;
  double min_area = 1e-5;     // no element below this fraction of A_T is split
  int max_depth = 12;
  std::uint64_t seed = 1;
  int max_passes = 4;         // refine/solve rounds
  double tolerance = 1e-6;    // relative change of B between iterations that ends a solve
  int max_iterations = 2000;
};

struct SolveStats {
  std::string oracle;
  double eps = 0;
  int leaves = 0, elements = 0, links = 0;
  int passes = 0, iterations = 0, searches = 0;
  std::uint64_t rays = 0;
  double refine_seconds = 0, solve_seconds = 0, search_seconds = 0;
  double residual = 0;
  bool converged = false;
  int clamped_rows = 0;  // leaves whose form factors summed above 1 (Monte Carlo noise), scaled to 1
  Rgb emitted, absorbed, escaped;  // W
  double entropy = 0;              // H_dv (6), bits
  double mutual_information = 0;   // I_dv (7), bits
  double continuous_mi = 0;        // I_v (8), bits, estimated from the links' lines
  double delta = 0;                // I_v - I_dv, bits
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

Solution solve(const Scene& scene, const RayCaster& caster, const SolveOptions& options,
               const Progress& progress = {});

}  // namespace hrad
