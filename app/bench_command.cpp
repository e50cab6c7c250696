#include <malloc.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <tuple>

#include "app/commands.h"
#include "app/run_control.h"
#include "io/atomic_file.h"
#include "io/scene_reader.h"
#include "io/solution_error.h"
#include "io/solution_writer.h"
#include "solver/oracle.h"
#include "solver/ray_caster.h"
#include "solver/reference.h"
#include "vis/display.h"
#include "vis/plot.h"

namespace hrad {

namespace {

struct BenchOptions {
  std::string scene = default_scene, output = "out/bench";
  MgfOptions mgf;
  SceneBuildOptions build;
  std::vector<std::string> oracles = {"all"};
  std::vector<std::string> methods = {"hr", "hmcr"};
  int rays_per_leaf = 200;  // hmcr's budget at each leaf budget
  std::vector<int> elements = {500, 1000, 2000, 3000, 5000, 7000, 10000, 20000};
  int threads = 0, reference_points = 4000, reference_paths = 1024;
  std::uint64_t seed = 1;
  Limits limits;
  std::string office;  // RenderPark's office (office.mgf), for clustering's target on it; empty: not measured
};

struct Row {
  std::string method, oracle;
  int budget = 0;
  SolveStats stats;
  double wall_seconds = 0, peak_bytes = 0, rays_per_second = 0;
  SolutionError error;
};

// Linux's peak resident set, which writing 5 to clear_refs resets, so each run has its own.
double status_kib(const char* field) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(field, 0) == 0) return std::stod(line.substr(std::string(field).size()));
  return 0;
}
// What the last run freed is first handed back to the system, or this run would reuse it unseen.
void reset_peak() {
  ::malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

// A solve with its wall time and the peak resident memory it added.
struct MeasuredSolve {
  Solution solution;
  double seconds, peak_bytes;
};
MeasuredSolve measured_solve(const Scene& scene, const RayCaster& caster, const SolveOptions& options) {
  reset_peak();
  const double before = status_kib("VmRSS:");
  const auto start = std::chrono::steady_clock::now();
  Solution s = solve(scene, caster, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {std::move(s), seconds, 1024 * (status_kib("VmHWM:") - before)};
}

// The figures of a measured solve alone: its solution is not kept while the next one solves.
MeasuredSolve figures_only(MeasuredSolve m) {
  Solution figures;
  figures.stats = m.solution.stats;
  m.solution = std::move(figures);
  return m;
}

// A reference of the scene as given, not cut at its contacts (as `hrad reference`): a path
// tracer needs no mesh.
std::vector<ReferencePoint> reference_as_given(const std::string& path, const BenchOptions& o, int paths) {
  SceneBuildOptions as_given = o.build;
  as_given.contacts.cut = false;
  const Scene whole = read_scene(path, as_given, o.mgf);
  const RayCaster caster(whole);
  return reference_radiosity(whole, caster, {o.reference_points, paths, o.seed + 1, o.limits.stop});
}

double raw_rays_per_second(const Scene& scene, const RayCaster& caster) {
  const auto segments = random_surface_segments(scene, 1 << 18, 11);
  std::vector<std::uint8_t> blocked(segments.size());
  occluded_in_parallel(caster, segments, blocked);  // warm up
  const auto start = std::chrono::steady_clock::now();
  int rounds = 0;
  double seconds = 0;
  while (seconds < 1) {
    occluded_in_parallel(caster, segments, blocked);
    ++rounds;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return rounds * static_cast<double>(segments.size()) / seconds;
}

// The radiosity rays of hmcr over its whole time; the visibility rays of hr's refinement over its time.
double rays_per_second(const SolveStats& s) {
  const double seconds = s.method == "hmcr" ? s.refine_seconds + s.solve_seconds : s.refine_seconds;
  const std::uint64_t rays = s.method == "hmcr" ? s.radiosity_rays : s.rays - s.correction_rays;
  return seconds > 0 ? static_cast<double>(rays) / seconds : 0;
}

// hr: 1 KiB per leaf and 256 B per link; hmcr, which stores no links: 1 KiB per element.
double memory_budget_bytes(const Row& r) {
  return r.method == "hmcr" ? 1024.0 * r.stats.elements : 1024.0 * r.stats.leaves + 256.0 * r.stats.links;
}
double compute_seconds(const Row& r) { return r.stats.refine_seconds + r.stats.solve_seconds; }

// The error a run is judged by: link HR's through the linear reconstruction, the least error;
// hmcr's through Gouraud, since its leaves' values are Monte Carlo estimates and gradients
// through them spread their noise (MI at 5,000 leaves: linear 9.0%, Gouraud 5.4%).
const ErrorMeasures& judged(const Row& r) { return r.method == "hmcr" ? r.error.gouraud : r.error.linear; }
const std::map<int, ErrorMeasures>& judged_by_face(const Row& r) {
  return r.method == "hmcr" ? r.error.gouraud_by_face : r.error.linear_by_face;
}

// The targets, each with what this run measured and whether it is met.
std::string series_name(const Row& r) { return r.method == "hr" ? r.oracle : r.oracle + " (hmcr)"; }

std::string targets(const std::vector<Row>& rows, double raw, double bench_seconds) {
  std::vector<std::string> oracles;
  for (const Row& r : rows)
    if (std::find(oracles.begin(), oracles.end(), series_name(r)) == oracles.end()) oracles.push_back(series_name(r));
  std::ostringstream md;
  md << std::fixed << "\n## Targets\n\n";
  md << "Rays per second at least 50% of the raw rate (hr: the refinement's visibility rays over its time; hmcr: "
        "the radiosity rays over the whole solve):\n";
  for (const std::string& oracle : oracles) {
    double low = INFINITY, high = 0;
    int met = 0, runs = 0;
    for (const Row& r : rows)
      if (series_name(r) == oracle) {
        const double ratio = r.rays_per_second / raw;
        low = std::min(low, ratio), high = std::max(high, ratio), met += ratio >= 0.5, ++runs;
      }
    md << "- " << oracle << ": " << std::setprecision(0) << 100 * low << "-" << 100 * high << "%, met at " << met
       << " of " << runs << " budgets\n";
  }
  md << "\nPeak memory at most 1 KiB per leaf + 256 B per link, at the budget nearest 20,000 leaves:\n";
  for (const std::string& oracle : oracles) {
    const Row* nearest = nullptr;
    for (const Row& r : rows)
      if (series_name(r) == oracle && (!nearest || std::abs(r.budget - 20000) < std::abs(nearest->budget - 20000)))
        nearest = &r;
    const double budget = memory_budget_bytes(*nearest);
    md << "- " << oracle << " at " << nearest->stats.leaves << " leaves: " << std::setprecision(1)
       << nearest->peak_bytes / 1048576 << " MiB against " << budget / 1048576 << " MiB, "
       << (nearest->peak_bytes <= budget ? "met" : "not met") << "\n";
  }
  md << "\nLink HR's row corrections at most a quarter of refine + solve (issue 13; on the bench's 2 threads, where "
        "the issue measured one), at the budgets nearest 5,000 and 20,000 leaves:\n";
  for (const std::string& oracle : oracles) {
    std::string shares;
    int met = 0, runs = 0;
    const Row* previous = nullptr;
    for (int target : {5000, 20000}) {
      const Row* nearest = nullptr;
      for (const Row& r : rows)
        if (series_name(r) == oracle && r.method == "hr" && r.oracle != "uniform" &&  // uniform: one factor a leaf
            (!nearest || std::abs(r.budget - target) < std::abs(nearest->budget - target)))
          nearest = &r;
      if (!nearest || nearest == previous) continue;
      previous = nearest;
      const double share = nearest->stats.correction_seconds /
                           std::max(1e-9, nearest->stats.refine_seconds + nearest->stats.solve_seconds);
      std::ostringstream one;
      one << std::fixed << std::setprecision(0) << 100 * share << "% at " << nearest->stats.leaves;
      shares += (shares.empty() ? "" : ", ") + one.str();
      met += share <= 0.25, ++runs;
    }
    if (runs > 0) md << "- " << oracle << ": " << shares << " leaves, met at " << met << " of " << runs << "\n";
  }
  md << "\nThe whole bench in under 10 minutes: " << std::setprecision(1) << bench_seconds / 60 << " minutes, "
     << (bench_seconds < 600 ? "met" : "not met") << "\n";
  // The orientation: a RenderPark-lineage Galerkin solver's error (image space, grey
  // box) and time; hrad aims at each error in a tenth of the time. Ours is surface-point error.
  md << "\nAgainst a RenderPark-lineage solver's (error, one-core time) - hrad aims at a tenth of the time; "
        "its error is per surface point, theirs in image space, so this is orientation only:\n";
  for (auto [error, seconds] : {std::pair{0.023, 0.16}, {0.014, 1.9}, {0.011, 19.0}}) {
    const Row *fastest = nullptr, *best = &rows.front();
    for (const Row& r : rows) {
      if (judged(r).rms < judged(*best).rms) best = &r;
      if (judged(r).rms <= error && (!fastest || compute_seconds(r) < compute_seconds(*fastest))) fastest = &r;
    }
    md << "- " << std::setprecision(1) << 100 * error << "% in " << std::setprecision(2) << seconds << " s: ";
    if (fastest)
      md << series_name(*fastest) << " at " << fastest->budget << " reaches " << 100 * judged(*fastest).rms << "% in "
         << compute_seconds(*fastest) << " s\n";
    else
      md << "not reached at these budgets (the least error: " << series_name(*best) << " at " << best->budget << ", "
         << 100 * judged(*best).rms << "% in " << compute_seconds(*best) << " s)\n";
  }
  return md.str();
}

// The accuracy targets of a faithful instrument (link HR on the Cornell box): every oracle within
// 2.5% at 20,000 leaves and the best within 1.5%; the best within 2.5% at 5,000; and the best
// oracle's error against time. Judged on the linear reconstruction, with Gouraud beside it.
std::string accuracy_targets(const std::vector<Row>& rows) {
  std::ostringstream md;
  // An rms below the reference's resolution is only known to be below it.
  auto linear = [](const Row& r) {
    std::ostringstream text;
    text << std::fixed << std::setprecision(2);
    if (r.error.linear.rms < r.error.linear.resolution)
      text << "below " << 100 * r.error.linear.resolution << "% (the reference's resolution)";
    else
      text << 100 * r.error.linear.rms << "%";
    text << " (Gouraud " << 100 * r.error.gouraud.rms << "%)";
    return text.str();
  };
  // Met only where the reference resolves the target: below its resolution, nothing is known.
  auto verdict = [](const Row& r, double target) {
    if (r.error.linear.rms > target) return "not met";
    return r.error.linear.resolution > target ? "not resolved by the reference" : "met";
  };
  md << std::fixed << std::setprecision(2) << "\nLink HR's accuracy (linear reconstruction):\n";
  auto at = [&](int budget) {
    std::vector<const Row*> found;
    for (const Row& r : rows)
      if (r.method == "hr" && r.budget == budget && r.oracle != "uniform" && r.oracle != "none") found.push_back(&r);
    return found;
  };
  for (auto [budget, every, best] : {std::tuple{20000, 0.025, 0.015}, {5000, 0.0, 0.025}}) {
    const auto found = at(budget);
    if (found.empty()) continue;
    const Row *worst = found.front(), *least = found.front();
    for (const Row* r : found) {
      if (r->error.linear.rms > worst->error.linear.rms) worst = r;
      if (r->error.linear.rms < least->error.linear.rms) least = r;
    }
    if (every > 0)
      md << "- every oracle at " << budget << " leaves within " << 100 * every << "%: the worst " << worst->oracle
         << " " << linear(*worst) << ", " << verdict(*worst, every) << "\n";
    md << "- the best at " << budget << " leaves within " << 100 * best << "%: " << least->oracle << " "
       << linear(*least) << ", " << verdict(*least, best) << "\n";
  }
  for (auto [error, seconds] : {std::pair{0.023, 1.0}, {0.014, 3.0}}) {
    const Row* fastest = nullptr;
    for (const Row& r : rows)
      if (r.method == "hr" && r.oracle != "uniform" && r.oracle != "none" && r.error.linear.rms <= error &&
          (!fastest || compute_seconds(r) < compute_seconds(*fastest)))
        fastest = &r;
    md << "- " << std::setprecision(1) << 100 * error << "% within " << seconds << " s: ";
    if (fastest)
      md << fastest->oracle << " at " << fastest->budget << " reaches " << linear(*fastest) << " in "
         << std::setprecision(2) << compute_seconds(*fastest) << " s, "
         << (compute_seconds(*fastest) <= seconds ? verdict(*fastest, error) : "not met") << "\n";
    else
      md << "not reached at these budgets, not met\n";
  }
  return md.str();
}

// hmcr's own targets: error against time beside stochastic Jacobi of the RenderPark lineage, and
// the cost of the same scene given as many more patches (every quad cut 16 x 16), same oracle,
// same rays and leaves, measured here in one run.
std::string hmcr_targets(const std::vector<Row>& rows, const Scene& scene, const RayCaster& caster,
                         const BenchOptions& o, int threads) {
  std::ostringstream md;
  md << std::fixed
     << "\n## hmcr\n\nAgainst stochastic Jacobi of the RenderPark lineage (error, one-core time), "
        "hrad aiming at a tenth of the time on "
     << threads << " threads (orientation only: their error in image space, ours per surface point):\n";
  for (auto [error, seconds] : {std::pair{0.039, 3.1}, {0.023, 33.0}}) {
    const Row* fastest = nullptr;
    for (const Row& r : rows)
      if (r.method == "hmcr" && r.error.gouraud.rms <= error &&
          (!fastest || compute_seconds(r) < compute_seconds(*fastest)))
        fastest = &r;
    md << "- " << std::setprecision(1) << 100 * error << "% in " << seconds << " s (target " << std::setprecision(2)
       << seconds / 10 << " s): ";
    if (fastest)
      md << fastest->oracle << " at " << fastest->budget << " leaves reaches " << 100 * fastest->error.gouraud.rms
         << "% in " << compute_seconds(*fastest) << " s, "
         << (compute_seconds(*fastest) <= seconds / 10 ? "met" : "not met") << "\n";
    else
      md << "not reached at these budgets, not met\n";
  }
  const std::string oracle =
      std::find(o.oracles.begin(), o.oracles.end(), "mi") != o.oracles.end() ? "mi" : o.oracles.front();
  const Scene cut = cut_quads(scene, 16);
  const RayCaster cut_caster(cut);
  SolveOptions options;
  options.method = "hmcr";
  options.oracle = oracle;
  options.target_elements = 5000;
  options.rays = static_cast<std::uint64_t>(o.rays_per_leaf) * 5000;
  options.seed = o.seed;
  options.information_samples = 0;
  options.limits = o.limits;
  const SolveStats whole = solve(scene, caster, options).stats, parts = solve(cut, cut_caster, options).stats;
  const double ratio = (parts.refine_seconds + parts.solve_seconds) / (whole.refine_seconds + whole.solve_seconds);
  md << "\nThe scene with every quad cut 16 x 16 (" << cut.patches.size() << " patches against " << scene.patches.size()
     << "), " << oracle << " at " << options.rays << " rays: " << parts.leaves << " leaves in " << std::setprecision(2)
     << parts.refine_seconds + parts.solve_seconds << " s against " << whole.leaves << " in "
     << whole.refine_seconds + whole.solve_seconds << " s, " << ratio
     << "x (target at most 1.5x): " << (ratio <= 1.5 ? "met" : "not met") << "\n";
  return md.str();
}

// Clustering's scaling targets: link HR with clustering on the scene as given, with every quad
// cut 16 x 16 (the same answer from many more patches) and furnished with 300 small boxes on its
// floor, same oracle, at 20,000 leaves; the whole solve's time, search included, and its peak
// memory, measured here in one run.
std::string clustering_targets(const Scene& scene, const BenchOptions& o) {
  constexpr int leaves = 20000, boxes = 300;
  std::ostringstream md;
  md << std::fixed << "\n## Clustering\n\n";
  if (std::find(o.methods.begin(), o.methods.end(), "hr") == o.methods.end()) return {};
  if (std::find(o.elements.begin(), o.elements.end(), leaves) == o.elements.end()) {
    md << "The scene with every quad cut 16 x 16, and furnished with " << boxes
       << " boxes, against the scene as given: not measured (it needs the " << leaves << "-leaf budget)\n";
    return md.str();
  }
  const std::string oracle =
      std::find(o.oracles.begin(), o.oracles.end(), "tp") != o.oracles.end() ? "tp" : o.oracles.front();
  SolveOptions options;
  options.oracle = oracle;
  options.target_elements = leaves;
  options.clustering = true;
  options.seed = o.seed;
  options.limits = o.limits;
  auto run = [&](const Scene& s) { return figures_only(measured_solve(s, RayCaster(s), options)); };
  const MeasuredSolve whole = run(scene);
  md << "Link HR with clustering, " << oracle << " at " << leaves
     << " leaves, the whole solve (search included), against the scene as given (" << scene.patches.size()
     << " patches: " << whole.solution.stats.leaves << " leaves and " << whole.solution.stats.links << " links in "
     << std::setprecision(1) << whole.seconds << " s and " << whole.peak_bytes / 1048576 << " MiB):\n";
  auto against_whole = [&](const std::string& what, const Scene& larger) {
    const MeasuredSolve m = run(larger);
    const double time_ratio = m.seconds / whole.seconds, memory_ratio = m.peak_bytes / whole.peak_bytes;
    const double budget = estimated_bytes(m.solution.stats.leaves, m.solution.stats.links);
    md << "- " << what << " (" << larger.patches.size() << " patches): " << m.solution.stats.leaves << " leaves and "
       << m.solution.stats.links << " links in " << std::setprecision(1) << m.seconds << " s and "
       << m.peak_bytes / 1048576 << " MiB; time " << std::setprecision(2) << time_ratio
       << "x (target at most 2x): " << (time_ratio <= 2 ? "met" : "not met") << "; memory " << memory_ratio
       << "x (target at most 2x): " << (memory_ratio <= 2 ? "met" : "not met")
       << "; its peak within 1 KiB per leaf + 256 B per link (" << std::setprecision(1) << budget / 1048576
       << " MiB): " << (m.peak_bytes <= budget ? "met" : "not met") << "\n";
  };
  against_whole("every quad cut 16 x 16", cut_quads(scene, 16));
  const std::string furnished = "furnished with " + std::to_string(boxes) + " boxes on its floor";
  try {
    against_whole(furnished, with_boxes_on_floor(scene, boxes));
  } catch (const SceneError& e) {
    md << "- " << furnished << ": not measured (" << e.what() << ")\n";
  }
  return md.str();
}

// Clustering's target on RenderPark's office: link HR with clustering, TP at 19,000 leaves, the
// whole solve (search included) in under 30 s and its peak within the memory budget, and its
// error against a reference next to hmcr's at the paper's 268,500 radiosity rays, in one run.
std::string office_target(const BenchOptions& o) {
  constexpr int leaves = 19000;
  constexpr std::uint64_t paper_rays = 268500;
  // The office's errors sit at a few bright spots and its light comes from small lamps: 1,024
  // paths a point leave the reference's noise near the errors being compared.
  constexpr int office_paths = 16384;
  std::ostringstream md;
  md << std::fixed << "\n## RenderPark's office\n\n";
  const Scene scene = read_scene(o.office, o.build, o.mgf);
  const auto reference = reference_as_given(o.office, o, office_paths);
  const RayCaster caster(scene);
  SolveOptions options;
  options.oracle = "tp";
  options.target_elements = leaves;
  options.seed = o.seed;
  options.limits = o.limits;
  auto run = [&](const SolveOptions& with) {
    MeasuredSolve m = measured_solve(scene, caster, with);
    const SolutionError error = solution_error(leaves_grid(scene, m.solution), reference);
    return std::pair{figures_only(std::move(m)), error};
  };
  SolveOptions hr = options;
  hr.clustering = true;
  SolveOptions hmcr = options;
  hmcr.method = "hmcr";
  hmcr.rays = paper_rays;
  const auto [link_hr, link_hr_error] = run(hr);
  const auto [mc, mc_error] = run(hmcr);
  const SolveStats& st = link_hr.solution.stats;
  const double budget = estimated_bytes(st.leaves, st.links);
  md << o.office << " (" << scene.patches.size() << " patches), link HR with clustering, tp at " << leaves
     << " leaves, the whole solve (search included): " << st.leaves << " leaves and " << st.links << " links in "
     << std::setprecision(1) << link_hr.seconds
     << " s (target under 30 s): " << (link_hr.seconds < 30 ? "met" : "not met") << "; its peak "
     << link_hr.peak_bytes / 1048576 << " MiB, within 1 KiB per leaf + 256 B per link (" << budget / 1048576
     << " MiB): " << (link_hr.peak_bytes <= budget ? "met" : "not met") << "\n\n"
     << "Against a reference of " << o.reference_points << " points x " << office_paths << " paths ("
     << std::setprecision(0) << link_hr_error.reflecting_points
     << " reflecting points), flat RMS, then without the point of the largest "
        "squared error, and linear:\n\n| method | leaves | time s | flat | without that point | linear "
        "|\n|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const MeasuredSolve& m, const SolutionError& e) {
    md << "| " << name << " | " << m.solution.stats.leaves << " | " << std::setprecision(1) << m.seconds << " | "
       << 100 * e.flat.rms << "% | " << 100 * e.flat.rms_without_largest << "% | " << 100 * e.linear.rms << "% |\n";
  };
  row("link HR, clustering, tp", link_hr, link_hr_error);
  row("hmcr, tp, " + std::to_string(paper_rays) + " rays", mc, mc_error);
  return md.str();
}

// Each face's error and bias, as judged() reads them, by the face's own mean, at the largest
// budget, per method and oracle: a global RMS hides where the errors sit, at contacts, edges and emitters.
std::string per_face_table(const std::vector<Row>& rows, const Scene& scene) {
  std::ostringstream md;
  int largest = 0;
  for (const Row& r : rows) largest = std::max(largest, r.budget);
  std::vector<const Row*> at_largest;
  for (const Row& r : rows)
    if (r.budget == largest) at_largest.push_back(&r);
  if (at_largest.empty()) return {};
  md << "\n## Per face, at " << largest
     << " leaves\n\nRMS (bias) of reflected luminance (link HR: linear reconstruction; hmcr: Gouraud), each face by "
        "its own mean; emitters and points no light reaches are left out. The smallest RMS the reference resolves on "
        "each face is in the last column: an RMS below it is within the reference's noise (0.0%: its noise-removed "
        "mean square fell below 0).\n\n| face |";
  for (const Row* r : at_largest) md << " " << r->oracle << (r->method == "hmcr" ? " (hmcr)" : "") << " |";
  md << " resolved to |\n|---|";
  for (size_t k = 0; k <= at_largest.size(); ++k) md << "---|";
  md << "\n";
  double worst_bias = 0, baseline_bias = 0;  // of an oracle; of the uniform baseline
  std::string worst, baseline;
  std::map<int, int> group_of_face;
  for (const Patch& p : scene.patches) group_of_face.emplace(p.face, p.group);
  for (const auto& [face, points] : at_largest.front()->error.points_by_face) {
    md << "| " << face << " " << scene.groups[static_cast<size_t>(group_of_face[face])] << " (" << points
       << " points) |";
    for (const Row* r : at_largest) {
      const auto it = judged_by_face(*r).find(face);
      if (it == judged_by_face(*r).end()) {
        md << " - |";
        continue;
      }
      md << std::fixed << std::setprecision(1) << " " << 100 * it->second.rms << "% (" << std::showpos
         << 100 * it->second.bias << std::noshowpos << "%) |";
      const bool oracle = r->oracle != "uniform" && r->oracle != "none";
      double& largest_bias = oracle ? worst_bias : baseline_bias;
      if (std::fabs(it->second.bias) > std::fabs(largest_bias)) {
        largest_bias = it->second.bias;
        (oracle ? worst : baseline) = series_name(*r) + " on face " + std::to_string(face);
      }
    }
    const auto noise = at_largest.front()->error.linear_by_face.find(face);
    if (noise != at_largest.front()->error.linear_by_face.end()) md << " " << 100 * noise->second.resolution << "% |";
    md << "\n";
  }
  md << "\nThe largest bias of an oracle on a face: " << std::setprecision(1) << 100 * worst_bias << "%, " << worst
     << " (target: none beyond 3%): " << (std::fabs(worst_bias) <= 0.03 ? "met" : "not met") << "\n";
  if (!baseline.empty()) md << "The uniform baseline's largest: " << 100 * baseline_bias << "%, " << baseline << "\n";
  const ErrorMeasures& whole = at_largest.front()->error.linear;
  md << "\nOver all reflecting points the reference resolves an RMS down to " << std::setprecision(2)
     << 100 * whole.resolution << "%.\n";
  return md.str();
}

void run_bench(BenchOptions o) {
  namespace fs = std::filesystem;
  const fs::path dir(o.output);
  require_writable_directory(dir);
  const auto x_server = ensure_display();  // for the plots: fail now, not after the runs
  if (!o.office.empty() && !std::ifstream(o.office)) throw std::runtime_error(o.office + ": cannot be read");
  if (o.oracles == std::vector<std::string>{"all"}) o.oracles = oracle_names();
  for (const std::string& method : o.methods)
    if (method != "hr" && method != "hmcr") throw std::runtime_error("unknown method " + method + " (hr, hmcr)");
  o.oracles.push_back("uniform");
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);
  const auto bench_start = std::chrono::steady_clock::now();
  Scene scene = read_scene(o.scene, o.build, o.mgf);
  RayCaster caster(scene);
  const bool terminal = ::isatty(STDERR_FILENO);

  std::cerr << "hrad bench: reference (" << o.reference_points << " points x " << o.reference_paths << " paths)\n";
  const auto reference = reference_as_given(o.scene, o, o.reference_paths);
  const double raw = raw_rays_per_second(scene, caster);

  std::vector<Row> rows;
  const size_t total = o.methods.size() * o.oracles.size() * o.elements.size();
  for (const std::string& method : o.methods)
    for (const std::string& oracle : o.oracles)
      for (int budget : o.elements) {
        const size_t done = rows.size();
        if (terminal) {
          const int filled = static_cast<int>(30 * done / total);
          std::cerr << "\r\033[K[" << std::string(filled, '#') << std::string(30 - filled, '.') << "] " << done << "/"
                    << total << "  " << method << " " << oracle << " at " << budget << std::flush;
        }
        SolveOptions options;
        options.method = method;
        options.rays = static_cast<std::uint64_t>(o.rays_per_leaf) * static_cast<std::uint64_t>(budget);
        options.oracle = oracle;
        options.target_elements = budget;
        options.seed = o.seed;
        options.limits = o.limits;
        const MeasuredSolve m = measured_solve(scene, caster, options);
        const Solution& s = m.solution;
        Row row;
        row.wall_seconds = m.seconds;
        row.peak_bytes = m.peak_bytes;
        row.method = method;
        row.oracle = oracle;
        row.budget = budget;
        row.stats = s.stats;
        row.rays_per_second = rays_per_second(s.stats);
        row.error = solution_error(leaves_grid(scene, s), reference);
        rows.push_back(row);
      }
  if (terminal) std::cerr << "\r\033[K";

  std::ostringstream csv, md;
  csv << "method,oracle,budget,leaves,links,rays,radiosity_rays,refine_seconds,solve_seconds,search_seconds,wall_"
         "seconds,peak_bytes,"
         "memory_budget_bytes,rays_per_second,raw_rays_per_second,rms_flat,rms_gouraud,rms_linear,bias\n";
  md << "| method | oracle | budget | leaves | links | rays | refine + solve s | wall s | peak MiB (budget) | rays/s "
        "vs raw | "
        "RMS flat | RMS Gouraud | RMS linear | bias |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::json json;
  json["machine"] = {{"threads", threads}, {"hardware_concurrency", std::thread::hardware_concurrency()}};
  json["seed"] = o.seed;
  json["hrad_version"] = HRAD_VERSION;
  json["scene"] = o.scene;
  json["scene_sha256"] = scene_sha256(o.scene);
  json["reference"] = {{"points", o.reference_points}, {"paths", o.reference_paths}};
  json["raw_rays_per_second"] = raw;
  for (const Row& r : rows) {
    const SolveStats& s = r.stats;
    const double memory_budget = memory_budget_bytes(r);
    csv << r.method << "," << r.oracle << "," << r.budget << "," << s.leaves << "," << s.links << "," << s.rays << ","
        << s.radiosity_rays << "," << s.refine_seconds << "," << s.solve_seconds << "," << s.search_seconds << ","
        << r.wall_seconds << "," << r.peak_bytes << "," << memory_budget << "," << r.rays_per_second << "," << raw
        << "," << r.error.flat.rms << "," << r.error.gouraud.rms << "," << r.error.linear.rms << ","
        << r.error.flat.bias << "\n";
    md << std::fixed << "| " << r.method << " | " << r.oracle << " | " << r.budget << " | " << s.leaves << " | "
       << s.links << " | " << s.rays << " | " << std::setprecision(3) << compute_seconds(r) << " | "
       << std::setprecision(1) << r.wall_seconds << " | " << r.peak_bytes / 1048576 << " (" << memory_budget / 1048576
       << ") | " << std::setprecision(0) << 100 * r.rays_per_second / raw << "% | " << std::setprecision(2)
       << 100 * r.error.flat.rms << "% | " << 100 * r.error.gouraud.rms << "% | " << 100 * r.error.linear.rms << "% | "
       << 100 * r.error.flat.bias << "% |\n";
    json["runs"].push_back({{"method", r.method},
                            {"oracle", r.oracle},
                            {"radiosity_rays", s.radiosity_rays},
                            {"elements", s.elements},
                            {"budget", r.budget},
                            {"leaves", s.leaves},
                            {"links", s.links},
                            {"rays", s.rays},
                            {"refine_seconds", s.refine_seconds},
                            {"solve_seconds", s.solve_seconds},
                            {"correction_seconds", s.correction_seconds},
                            {"search_seconds", s.search_seconds},
                            {"wall_seconds", r.wall_seconds},
                            {"peak_bytes", r.peak_bytes},
                            {"memory_budget_bytes", memory_budget},
                            {"rays_per_second", r.rays_per_second},
                            {"rms_flat", r.error.flat.rms},
                            {"rms_gouraud", r.error.gouraud.rms},
                            {"rms_linear", r.error.linear.rms},
                            {"bias", r.error.flat.bias}});
  }
  md << per_face_table(rows, scene);
  md << "\nRaw Embree rate on this scene: " << std::setprecision(1) << raw / 1e6 << " M segments/s with " << threads
     << " threads.\n";
  if (std::find(o.methods.begin(), o.methods.end(), "hmcr") != o.methods.end())
    md << hmcr_targets(rows, scene, caster, o, threads);
  md << clustering_targets(scene, o);
  if (!o.office.empty()) md << office_target(o);
  const double bench_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - bench_start).count();
  md << targets(rows, raw, bench_seconds) << accuracy_targets(rows);
  json["bench_seconds"] = bench_seconds;
  write_atomically(dir / "bench.csv", [&](const fs::path& tmp) { std::ofstream(tmp) << csv.str(); });
  write_atomically(dir / "bench.md", [&](const fs::path& tmp) { std::ofstream(tmp) << md.str(); });
  write_atomically(dir / "bench.json", [&](const fs::path& tmp) { std::ofstream(tmp) << json.dump(2) << "\n"; });

  // Error against cost: link HR dashed, hierarchical Monte Carlo radiosity solid.
  auto series = [&](auto x_of) {
    std::vector<PlotSeries> all;
    for (const std::string& method : o.methods)
      for (const std::string& oracle : o.oracles) {
        PlotSeries line{method == "hr" ? oracle : oracle + " (hmcr)", {}, {}, method == "hr"};
        for (const Row& r : rows)
          if (r.method == method && r.oracle == oracle && judged(r).rms > 0)
            line.x.push_back(x_of(r)), line.y.push_back(judged(r).rms);
        all.push_back(line);
      }
    return all;
  };
  write_line_plot(series(compute_seconds),
                  {"Error against time", "refine + solve time (s)", "relative RMS error (hr linear, hmcr Gouraud)"},
                  dir / "error_vs_time.png");
  write_line_plot(series([](const Row& r) { return static_cast<double>(r.stats.leaves); }),
                  {"Error against leaves", "leaves", "relative RMS error (hr linear, hmcr Gouraud)"},
                  dir / "error_vs_leaves.png");
  std::cout << md.str();
  for (const char* f : {"bench.csv", "bench.json", "bench.md", "error_vs_time.png", "error_vs_leaves.png"})
    std::cout << "wrote " << (dir / f).string() << "\n";
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Error against cost for each oracle over leaf budgets");
  cmd->add_option("scene", o->scene, "Scene file or embedded scene name")->capture_default_str();
  add_scene_options(cmd, o->mgf, o->build);
  add_limit_options(cmd, o->limits);
  cmd->add_option("--oracles", o->oracles, "Oracles, comma separated, or all (the uniform baseline is added)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--methods", o->methods, "Solvers, comma separated (hr, hmcr)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--rays-per-leaf", o->rays_per_leaf, "hmcr: radiosity rays per leaf of the budget")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_option("--elements", o->elements, "Leaf budgets, comma separated")->delimiter(',')->capture_default_str();
  cmd->add_option("--reference-points", o->reference_points, "Reference points")->capture_default_str();
  cmd->add_option("--reference-paths", o->reference_paths, "Paths per reference point")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output directory")->capture_default_str();
  cmd->add_option("--office", o->office,
                  "RenderPark's office (office.mgf): also measure link HR with clustering on it, tp at 19,000 "
                  "leaves, against 30 s, and its error next to hmcr's at 268,500 rays");
  cmd->callback([o] {
    for (const std::string& oracle : o->oracles)
      if (oracle != "all" && !make_oracle(oracle)) throw std::runtime_error("unknown oracle " + oracle);
    run_bench(*o);
  });
}

}  // namespace hrad
