#pragma once
// What both solvers take and give: options, statistics, and the solution (hierarchy, links for
// link HR, per-element fields, and for the stochastic method each leaf's standard error).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "solver/cluster.h"
#include "solver/limits.h"
#include "solver/link.h"

namespace hrad {

struct SolveOptions {
  std::string method = "hr";   // hr: link hierarchical radiosity; hmcr: hierarchical Monte Carlo radiosity
  std::string oracle = "mi";   // tp ks rs ti is mi, or the baselines uniform and none
  double eps = 0;              // refine while the oracle's value >= eps (ignored with target_elements)
  int target_elements = 0;     // > 0: search epsilon for this many leaves, within 3%
  int max_leaves = 0;          // > 0: a leaf budget, granted to the links (rays) whose oracle asks most
  int samples = 0;             // oracle lines; 0: the paper's counts
  int transport_samples = 10;  // lines per link where the oracle casts none (TP, TI, baselines)
  int cluster_samples = 64;    // lines for the form factor of a link with a cluster end (hr: from a quarter as
                               // many to 8 times as many, by the light it brings: share_scale)
  // Of the adaptive cubature of unoccluded form factors: it bounds the difference of a cell's
  // estimate and its children's, and the value returned is their Richardson extrapolation,
  // far closer; it also sets where one midpoint is enough (form_factor.cpp): 0.045% error by
  // power on the row corrections' pairs, 1.2% at most
  // (UnoccludedFormFactor.TheRowCorrectionsPairsMatchATightCubature). 1e-2 made a TP solve at
  // 5,000 leaves 27% slower for the same error against the reference.
  double quadrature_tolerance = 3e-2;
  // Exact inner integral by default: it stays bounded next to shared edges, where point pairs
  // have infinite variance (see the README for the measurement).
  FormFactorMethod form_factor = FormFactorMethod::point_to_polygon;
  bool correct_rows = true;  // hr: finally, correct each leaf's row and column (rows.h) and solve again
  // hr: the corrections' lines (rows.h): from each leaf, shared among its partly visible links
  // by their shares of its row and column, enough for a standard deviation of correction_noise
  // in each; at most correction_lines per link (0: the links' visible fractions, no lines).
  double correction_noise = 1e-2;
  int correction_lines = 64;
  // hr: the corrections take the leaves' factors of links smooth at an end from a quadratic
  // across it (rows.h); false: one factor per leaf for every link.
  bool smooth_links = true;
  // hr: start from the root cluster linked to itself and refine through a cluster tree over the
  // patches (cluster.h); false: from a link between every pair of patches that face each other.
  // hmcr: each ray's pair descends from the root cluster's with itself, not from its patches'.
  // Off by default until links with a cluster end are as accurate as the corrected element
  // links they replace (the README's clustering section: measured).
  bool clustering = false;
  double min_area = 1e-5;  // no element below this fraction of A_T is split
  int max_depth = 12;
  std::uint64_t seed = 1;
  int max_passes = 4;  // hr: refine/solve rounds
  // hr without clustering: refuse a scene whose initial links (patch pairs that face each
  // other) pass this; they grow with the square of the patches
  std::uint64_t max_initial_links = 100000;
  double tolerance = 1e-6;  // hr: relative change of B between iterations that ends a solve
  int max_iterations = 2000;
  int information_samples = 200000;  // rays for the estimate of I_v
  std::uint64_t rays = 268500;       // hmcr: the radiosity ray budget (the paper's)
  // hmcr: systematic sampling of the sources and a randomly shifted lattice of origins and
  // directions per source leaf; false: every ray independent (for measuring what that buys)
  bool stratified = true;
  // hmcr: where a ray's power goes. "leaf": the leaf that holds its end point, so that every
  // leaf's estimate is unbiased; "accepted": the receiver element where the oracle accepted the
  // pair (Bekaert et al.), which smooths the noise but biases the leaves below a coarse
  // receiver by the hierarchical approximation (README: measured).
  std::string deposit = "leaf";
  // The memory budget, the element limit and the request to stop (limits.h).
  Limits limits;
};

struct SolveStats {
  std::string method = "hr";
  std::string oracle;
  double eps = 0;
  int leaves = 0, elements = 0, links = 0;  // links: those with a cluster end included
  int clusters = 0, cluster_links = 0;
  int passes = 0, iterations = 0, searches = 0;
  int leaf_budget = 0;               // the max_leaves refinement ran under, 0 if none
  std::uint64_t rays = 0;            // every ray cast: radiosity rays, oracle lines and visibility
  std::uint64_t radiosity_rays = 0;  // hmcr: rays that carried power (the paper's budget counts these)
  std::uint64_t oracle_lines = 0;    // hmcr: visibility rays of the oracles' lines
  int incremental_iterations = 0, regular_iterations = 0;  // hmcr
  std::uint64_t pairs_evaluated = 0;                       // hmcr: oracle evaluations (cache misses)
  double refine_seconds = 0, solve_seconds = 0, search_seconds = 0;
  double correction_seconds = 0;      // part of solve_seconds
  std::uint64_t correction_rays = 0;  // part of rays: the row corrections' own lines
  bool rows_corrected = false;
  double residual = 0;
  bool converged = false;
  int clamped_rows = 0;            // leaves whose row (uncorrected) or column (corrected) summed above 1, scaled to 1
  Rgb emitted, absorbed, escaped;  // W
  double entropy = 0;              // H_dv (6), bits
  double mutual_information = 0;   // I_dv (7), bits
  double continuous_mi = 0;        // I_v (8), bits, estimated from the scene (estimate_continuous_mi)
  double continuous_mi_error = 0;  // its standard error
  double delta = 0;                // I_v - I_dv, bits
  double link_delta = 0;           // sum of the links' delta_ij (15), bits
};

std::string describe(const SolveStats& stats);

// Per element, over the links (hmcr: its rays' pairs) it gathers from, its ancestors' included;
// for a leaf, also the links with a cluster end that light it (fields.cpp).
struct ElementFields {
  double entropy = 0;             // -sum F_ij log F_ij, bits
  double mutual_information = 0;  // sum of I_ij, each scaled to this element's share of its receiver
  double delta = 0;               // sum of delta_ij, likewise
  double oracle = 0;              // largest oracle value / eps; >= 1 asked for refinement
};

struct Solution {
  Hierarchy hierarchy;
  std::vector<Link> links;  // hr, between elements; hmcr: the distinct (deposit receiver, accepted source) pairs of the
                            // last iteration
  ClusterTree clusters;     // with clustering
  // hr: links with a cluster end (cluster.h); hmcr: the pairs of the last iteration whose
  // accepted source is a cluster
  std::vector<ClusterLink> cluster_links;
  ClusterLeafLight leaf_light;        // hr: how those lit the leaves at the last solve
  std::vector<ElementFields> fields;  // per element
  std::vector<Rgb> radiosity_stderr;  // hmcr: per element, the standard error of its radiosity; empty for hr
  SolveStats stats;
};

using Progress = std::function<void(const std::string& stage)>;
// Called with the solution after each refine/solve pass (hmcr: each iteration), then once more
// with the final one; with --target-elements, for the chosen epsilon only.
using PassObserver = std::function<void(const Solution& solution)>;

}  // namespace hrad
