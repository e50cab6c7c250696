#include "solver/solver.h"

#include <limits>
#include <sstream>
#include <stdexcept>

#include "solver/epsilon_search.h"
#include "solver/hmcr/hmcr.h"
#include "solver/hr/link_hr.h"
#include "solver/information.h"
#include "solver/oracle.h"
#include "solver/parallel.h"
#include "solver/ray_caster.h"

namespace hrad {

std::vector<std::string> method_names() { return {"hr", "hmcr"}; }

Solution solve(const Scene& scene, const RayCaster& caster, const SolveOptions& options, const Progress& progress,
               const PassObserver& on_pass) {
  const bool hmcr = options.method == "hmcr";
  if (!hmcr && options.method != "hr")
    throw std::invalid_argument("unknown method '" + options.method + "' (hr, hmcr)");
  if (hmcr && options.rays == 0) throw std::invalid_argument("hmcr needs a ray budget > 0 (--rays)");
  if (hmcr && options.deposit != "leaf" && options.deposit != "accepted")
    throw std::invalid_argument("unknown deposit '" + options.deposit + "' (leaf, accepted)");
  if (!hmcr && !options.clustering && options.oracle != "uniform") {
    const std::uint64_t initial = count_initial_links(scene, options.limits.stop);
    if (initial > options.max_initial_links)
      throw std::runtime_error(
          "link HR would start from " + std::to_string(initial) + " initial links between the scene's " +
          std::to_string(scene.patches.size()) + " patches (every pair that faces each other), more than " +
          std::to_string(options.max_initial_links) +
          " (--max-initial-links): without clustering its cost grows with the square of the patches. Use "
          "--clustering, or --method hmcr, whose cost grows with the rays.");
  }
  const bool baseline = options.oracle == "uniform" || options.oracle == "none";
  if (!baseline) make_oracle(options.oracle);  // validates the name
  auto hmcr_trial = [&](double eps, int max_leaves, int leaf_limit, const PassObserver& observer) {
    SolveOptions o = options;
    if (max_leaves > 0) o.max_leaves = max_leaves;
    return solve_hmcr(scene, caster, o, eps, progress, observer, leaf_limit);
  };

  const auto nothing_asked = [&] {
    return std::runtime_error("oracle " + options.oracle + " asks for no refinement anywhere in this scene");
  };
  Solution s;
  if (options.target_elements > 0 && !baseline && hmcr) {
    const double start = largest_sampled_oracle(scene, caster, options);
    if (!(start > 0)) throw nothing_asked();
    s = search_epsilon(options.target_elements, start, hmcr_trial, progress, on_pass);
  } else if (options.target_elements > 0 && !baseline) {
    SolveOptions o = options;
    o.max_leaves = options.target_elements;
    const RefineFurther refine = [&](Solution& s, double eps, int passes) {
      o.max_passes = passes;
      refine_link_hr(scene, caster, o, eps, s, progress, on_pass);
    };
    // At an infinite epsilon only what must be split is (clusters too close for a link), and
    // every link's oracle is evaluated with B = E: the largest is where the search starts.
    const auto search_start = Clock::now();
    s = start_link_hr(scene, caster, o);
    refine(s, std::numeric_limits<double>::infinity(), 1);
    const double start = largest_oracle(s);
    if (!(start > 0)) throw nothing_asked();
    s = descend_epsilon(options.target_elements, start, options.max_passes, std::move(s), refine, progress);
    s.stats.searches += 1;
    s.stats.search_seconds = seconds_since(search_start);
  } else {
    if (!baseline && !(options.eps > 0))
      throw std::invalid_argument("give --eps > 0 or --target-elements for oracle " + options.oracle);
    if (hmcr) {
      s = *hmcr_trial(options.eps, 0, 0, on_pass);
    } else {
      s = start_link_hr(scene, caster, options);
      refine_link_hr(scene, caster, options, options.eps, s, progress, on_pass);
    }
  }
  if (!hmcr) correct_rows_and_solve(scene, caster, s, options, progress);
  SolveStats& st = s.stats;
  const McEstimate iv = estimate_continuous_mi(scene, caster, options.information_samples, options.seed);
  st.continuous_mi = iv.value;
  st.continuous_mi_error = iv.standard_error;
  st.delta = st.continuous_mi - st.mutual_information;
  if (on_pass) on_pass(s);
  return s;
}

std::string describe(const SolveStats& s) {
  std::ostringstream o;
  o.precision(6);
  o << "method          " << s.method << "\n"
    << "oracle          " << s.oracle << "\n"
    << "epsilon         " << s.eps
    << (s.leaf_budget > 0 ? " with a budget of " + std::to_string(s.leaf_budget) + " leaves" : "") << "\n"
    << "leaves          " << s.leaves << " (" << s.elements << " elements)\n";
  if (s.method == "hmcr") {
    o << "accepted pairs  " << s.links << " (distinct, last iteration";
    if (s.clusters > 0) o << "; " << s.cluster_links << " with a cluster end; " << s.clusters << " clusters";
    o << ")\n"
      << "rays            " << s.rays << " (" << s.radiosity_rays << " radiosity rays, " << s.oracle_lines
      << " oracle lines)\n"
      << "iterations      " << s.iterations << " (" << s.incremental_iterations << " incremental, "
      << s.regular_iterations << " regular)\n"
      << "oracle pairs    " << s.pairs_evaluated << " evaluated\n"
      << "refine time     " << s.refine_seconds << " s (descent and oracles)\n"
      << "solve time      " << s.solve_seconds << " s (tracing, deposits, push-pull, fields)\n";
  } else {
    o << "links           " << s.links;
    if (s.clusters > 0) o << " (" << s.cluster_links << " with a cluster end; " << s.clusters << " clusters)";
    o << "\n"
      << "rays            " << s.rays
      << (s.correction_rays > 0 ? " (" + std::to_string(s.correction_rays) + " of them the row corrections')" : "")
      << "\n"
      << "passes          " << s.passes << " (" << s.iterations << " iterations, residual " << s.residual
      << (s.converged ? "" : ", NOT CONVERGED") << ")\n"
      << "refine time     " << s.refine_seconds << " s\n"
      << "solve time      " << s.solve_seconds << " s";
    if (s.rows_corrected) o << " (row corrections " << s.correction_seconds << " s)";
    o << "\n";
  }
  if (s.searches > 0)
    o << "epsilon search  " << s.searches << (s.method == "hmcr" ? " trials, " : " steps, ") << s.search_seconds
      << " s\n";
  o << "emitted power   " << s.emitted.r << " " << s.emitted.g << " " << s.emitted.b << " W\n"
    << "absorbed power  " << s.absorbed.r << " " << s.absorbed.g << " " << s.absorbed.b << " W\n"
    << "escaped power   " << s.escaped.r << " " << s.escaped.g << " " << s.escaped.b << " W\n";
  if (s.method != "hmcr") o << "clamped rows    " << s.clamped_rows << "\n";
  o << "H_dv            " << s.entropy << " bits\n"
    << "I_dv            " << s.mutual_information << " bits\n"
    << "I_v             " << s.continuous_mi << " +- " << s.continuous_mi_error << " bits (scene estimate, eq. 8)\n"
    << "delta           " << s.delta << " bits (I_v - I_dv; the links' own delta_ij sum to " << s.link_delta << ")\n";
  return o.str();
}

}  // namespace hrad
