#include <tbb/global_control.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "app/error_report.h"
#include "app/run_control.h"
#include "app/run_metadata.h"
#include "io/atomic_file.h"
#include "io/scene_reader.h"
#include "io/solution_writer.h"
#include "solver/information.h"
#include "solver/oracle.h"
#include "solver/ray_caster.h"

namespace hrad {

namespace {

struct SolveCommandOptions {
  std::string scene = default_scene;
  MgfOptions mgf;
  SceneBuildOptions build;
  std::string output = "out";
  int threads = 0;
  bool links = false, write_passes = false, ascii = false;
  std::string form_factor = "point_to_polygon";
  std::string reference;  // a .vtp to measure the solution against; "" for none
  SolveOptions solve;
};

void run_solve(const SolveCommandOptions& o) {
  namespace fs = std::filesystem;
  const fs::path dir(o.output);
  require_writable_directory(dir);  // before any work
  SolveOptions options = o.solve;
  options.form_factor =
      o.form_factor == "point_pairs" ? FormFactorMethod::point_pairs : FormFactorMethod::point_to_polygon;
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);

  const SceneIdentity identity = scene_identity(o.scene, o.mgf);
  // Before solving: a reference of another scene would be found out only after it.
  const ReferenceFile reference = o.reference.empty() ? ReferenceFile{} : read_reference_for(o.reference, identity);
  Scene scene = read_scene(o.scene, o.build, o.mgf);
  warn_of_dropped_faces(scene);
  const std::string& sha256 = identity.sha256;
  RayCaster caster(scene);
  const bool terminal = ::isatty(STDERR_FILENO);
  Progress progress;
  if (terminal) progress = [](const std::string& stage) { std::cerr << "\r\033[K" << stage << std::flush; };
  auto vtu_options = [&](const SolveStats& stats) {
    return VtuOptions{.ascii = o.ascii,
                      .metadata = run_metadata({o.scene, sha256, o.form_factor, threads, o.solve, scene.camera(),
                                                scene.contacts, identity.curve_divisions},
                                               stats)};
  };

  std::vector<CollectionEntry> passes;
  PassObserver on_pass;
  if (o.write_passes) {
    fs::create_directories(dir / "passes");
    on_pass = [&](const Solution& s) {
      const int k = static_cast<int>(passes.size()) + 1;
      const bool final = s.stats.rows_corrected || k > s.stats.passes;
      const fs::path file = fs::path("passes") / ("pass_" + std::to_string(k) + ".vtu");
      write_leaves_vtu(scene, s, dir / file, vtu_options(s.stats));
      passes.push_back({final ? "final" : "pass " + std::to_string(k), file, static_cast<double>(k)});
    };
  }
  Solution solution = solve(scene, caster, options, progress, on_pass);
  if (terminal) std::cerr << "\r\033[K";

  // Made once: the error is measured on the leaves that are written.
  const auto leaves = leaves_grid(scene, solution);
  std::string summary = "scene           " + o.scene + "\n" + describe(solution.stats);
  if (!o.reference.empty()) summary += describe_error(error_against(leaves, reference, o.reference), o.reference);
  std::cout << summary;
  if (!solution.stats.converged)
    std::cerr << "hrad: warning: the solution did not converge within " << options.max_iterations
              << " iterations (residual " << solution.stats.residual << ")\n";
  const VtuOptions vtu = vtu_options(solution.stats);
  std::vector<fs::path> written = {dir / "leaves.vtu", dir / "hierarchy.vtm"};
  const StopToken& stop = options.limits.stop;  // between files, each written whole or not at all
  stop.check();
  add_metadata(leaves->GetFieldData(), vtu);
  write_grid(leaves, written[0], vtu);
  stop.check();
  write_hierarchy_vtm(scene, solution, written[1], vtu);
  stop.check();
  if (o.links) write_links_vtu(solution, written.emplace_back(dir / "links.vtu"), vtu);
  if (o.write_passes) write_pvd(written.emplace_back(dir / "passes.pvd"), passes);
  write_atomically(dir / "summary.txt", [&](const fs::path& tmp) { std::ofstream(tmp) << summary; });
  for (const fs::path& f : written) std::cout << "wrote           " << f.string() << "\n";
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto o = std::make_shared<SolveCommandOptions>();
  CLI::App* cmd = app.add_subcommand("solve", "Hierarchical radiosity (link or Monte Carlo) with a refinement oracle");
  std::vector<std::string> oracles = oracle_names();
  oracles.push_back("uniform");
  oracles.push_back("none");
  cmd->add_option("scene", o->scene, "Scene file or embedded scene name")->capture_default_str();
  add_scene_options(cmd, o->mgf, o->build);
  add_limit_options(cmd, o->solve.limits);
  cmd->add_option("--method", o->solve.method,
                  "hr: link hierarchical radiosity; hmcr: hierarchical Monte Carlo radiosity (no links, a ray budget)")
      ->check(CLI::IsMember(method_names()))
      ->capture_default_str();
  cmd->add_option("--rays", o->solve.rays, "hmcr: radiosity rays (the paper: 268,500)")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_flag("!--no-stratification", o->solve.stratified,
                "hmcr: independent random rays instead of systematic sources and a lattice per source leaf");
  cmd->add_option("--deposit", o->solve.deposit,
                  "hmcr: a ray's power goes to the leaf holding its end, or to the receiver where the oracle accepted")
      ->check(CLI::IsMember({"leaf", "accepted"}))
      ->capture_default_str();
  cmd->add_option("--oracle", o->solve.oracle, "Refinement oracle, or a baseline (uniform, none)")
      ->check(CLI::IsMember(oracles))
      ->capture_default_str();
  auto eps = cmd->add_option("--eps", o->solve.eps, "Refine while the oracle's value >= eps")->check(positive_number);
  cmd->add_option("--target-elements", o->solve.target_elements,
                  "Search eps for this many leaves (within 3%); the uniform baseline's budget")
      ->check(positive_number)
      ->excludes(eps);
  cmd->add_option("--samples", o->solve.samples, "Oracle lines (RS: points and lines per point); 0: the paper's")
      ->check(non_negative_number)
      ->capture_default_str();
  cmd->add_option("--transport-samples", o->solve.transport_samples, "Lines per link where the oracle casts none")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_option("--form-factor", o->form_factor, "Link form factor estimator")
      ->check(CLI::IsMember({"point_to_polygon", "point_pairs"}))
      ->capture_default_str();
  cmd->add_option("--min-area", o->solve.min_area, "Smallest element split, as a fraction of the total area")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_option("--max-depth", o->solve.max_depth, "Deepest level split")->capture_default_str();
  cmd->add_option("--max-passes", o->solve.max_passes, "Refine/solve rounds")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_flag("--clustering,!--no-clustering", o->solve.clustering,
                "hr: start from the root cluster linked to itself and refine through a cluster tree over the "
                "patches, not from a link between every pair of patches that face each other; hmcr: descend each "
                "ray's pair from the root cluster's with itself, not from the patches it joins");
  cmd->add_option(
         "--max-initial-links", o->solve.max_initial_links,
         "hr with --no-clustering: refuse scenes whose initial links (patch pairs facing each other) pass this")
      ->capture_default_str();
  cmd->add_option("--max-leaves", o->solve.max_leaves, "Leaf budget, granted to the links whose oracle asks most")
      ->check(non_negative_number);
  cmd->add_flag("!--no-row-correction", o->solve.correct_rows,
                "Skip the final correction of each leaf's row and column (plain hierarchical radiosity)");
  cmd->add_option("--correction-noise", o->solve.correction_noise,
                  "Standard deviation allowed to the row corrections' lines in each leaf's row (relative to what it "
                  "gathers) and column; the lines go to the partly visible links by their shares of these")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_option("--correction-lines", o->solve.correction_lines,
                  "The most lines per leaf and partly visible link in the row corrections (0: the links' visible "
                  "fractions, no lines)")
      ->check(non_negative_number)
      ->capture_default_str();
  cmd->add_flag("!--no-smooth-links", o->solve.smooth_links,
                "Give the row corrections one factor per leaf for every link, also where the form factor is a "
                "quadratic across the link's end");
  cmd->add_option("--information-samples", o->solve.information_samples, "Rays for the estimate of I_v")
      ->check(non_negative_number)
      ->capture_default_str();
  cmd->add_option("--seed", o->solve.seed, "Random seed")->capture_default_str();
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores)")
      ->check(non_negative_number)
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output directory")->capture_default_str();
  cmd->add_option("--reference", o->reference,
                  "A reference .vtp of the scene (hrad reference): the summary adds the solution's error against it");
  cmd->add_flag("--links", o->links, "Also write the links as lines (links.vtu; can be large)");
  cmd->add_flag("--write-passes", o->write_passes, "Also write each refinement pass (passes.pvd, a time series)");
  cmd->add_flag("--ascii", o->ascii, "Write ASCII VTK files (for diffs) instead of compressed binary");
  cmd->callback([o] { run_solve(*o); });
}

}  // namespace hrad
