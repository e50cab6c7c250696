#include <tbb/global_control.h>
#include <vtkFieldData.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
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
#include "solver/oracle.h"
#include "solver/ray_caster.h"
#include "vis/display.h"
#include "vis/render.h"

namespace hrad {

namespace {

struct CompareCommandOptions {
  std::string scene = default_scene, output = "out/compare";
  MgfOptions mgf;
  SceneBuildOptions build;
  std::vector<std::string> oracles = {"tp", "ks", "rs", "ti", "is", "mi"};
  int target_elements = 5000, threads = 0, panel = 480;
  std::uint64_t seed = 1;
  int seeds = 1;  // solves per oracle, with seeds seed, seed + 1, ...
  std::string method = "hr";
  bool clustering = false;
  std::uint64_t rays = 268500;
  std::vector<std::string> views;  // empty: every view the scene has
  std::string deposit = "leaf";
  std::string reference;  // a .vtp to measure each solution against; "" for none
  Limits limits;
};

// One solve of an oracle.
struct Run {
  std::uint64_t seed = 0;
  SolveStats stats;
  std::optional<SolutionError> error;  // with a reference
};

struct Entry {
  std::string oracle;
  std::vector<Run> runs;               // one per seed, the first drawn and written
  vtkSmartPointer<vtkDataSet> leaves;  // the first run's
};

// The mean of a figure over an oracle's runs, and its standard deviation between them.
struct Spread {
  double mean = 0, deviation = 0;
};
template <typename Figure>
Spread spread(const std::vector<Run>& runs, Figure figure) {
  double sum = 0, squares = 0;
  for (const Run& r : runs) {
    const double x = static_cast<double>(figure(r));
    sum += x, squares += x * x;
  }
  const double n = static_cast<double>(runs.size()), mean = sum / n;
  return {mean, n > 1 ? std::sqrt(std::max(0.0, (squares - n * mean * mean) / (n - 1))) : 0};
}

// The paper's Fig. 1 order: rows TP|TI, KS|IS, RS|MI, each classic oracle left of its
// information-theory counterpart; oracles not asked for are left out, others follow.
std::vector<std::string> paper_order(const std::vector<std::string>& asked) {
  std::vector<std::string> order;
  for (const char* o : {"tp", "ti", "ks", "is", "rs", "mi"})
    if (std::find(asked.begin(), asked.end(), o) != asked.end()) order.push_back(o);
  for (const std::string& o : asked)
    if (std::find(order.begin(), order.end(), o) == order.end()) order.push_back(o);
  return order;
}

// The views to draw: those asked for by name, or every view of the scene (its one camera, or
// none: a view of the bounds).
std::vector<std::optional<Camera>> chosen_views(const Scene& scene, const std::vector<std::string>& names) {
  std::vector<std::optional<Camera>> views;
  for (const std::string& name : names) {
    auto it = std::find_if(scene.views.begin(), scene.views.end(), [&](const Camera& c) { return c.name == name; });
    if (it == scene.views.end()) {
      std::string known;
      for (const Camera& c : scene.views)
        if (!c.name.empty()) known += (known.empty() ? "" : ", ") + c.name;
      throw std::runtime_error("the scene has no view '" + name + "'" +
                               (known.empty() ? " (it has no named views)" : " (its views: " + known + ")"));
    }
    views.push_back(*it);
  }
  if (views.empty()) views.assign(scene.views.begin(), scene.views.end());
  if (views.empty()) views.push_back(std::nullopt);
  return views;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

void run_compare(const CompareCommandOptions& o) {
  namespace fs = std::filesystem;
  const fs::path dir(o.output);
  require_writable_directory(dir);
  const auto x_server = ensure_display();  // before hours of solving, not after
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);
  const SceneIdentity identity = scene_identity(o.scene, o.mgf);
  const ReferenceFile reference = o.reference.empty() ? ReferenceFile{} : read_reference_for(o.reference, identity);
  Scene scene = read_scene(o.scene, o.build, o.mgf);
  const std::vector<std::optional<Camera>> views = chosen_views(scene, o.views);
  if (scene.views.empty())
    note_view_of_bounds(o.scene, "put a <scene>.camera beside the scene (README, Scene conventions)");
  const std::string& sha256 = identity.sha256;
  RayCaster caster(scene);

  std::vector<Entry> entries;
  std::vector<CollectionEntry> bundle;
  for (const std::string& oracle : paper_order(o.oracles)) {
    Entry& entry = entries.emplace_back(Entry{oracle, {}, nullptr});
    for (int k = 0; k < o.seeds; ++k) {
      SolveOptions options;
      options.method = o.method;
      options.rays = o.rays;
      options.deposit = o.deposit;
      options.clustering = o.clustering;
      options.oracle = oracle;
      options.target_elements = o.target_elements;
      options.seed = o.seed + static_cast<std::uint64_t>(k);
      options.limits = o.limits;
      std::cerr << "hrad compare: " << o.method << " " << oracle
                << (o.seeds > 1 ? " (seed " + std::to_string(options.seed) + ")" : "") << "\n";
      Solution s = solve(scene, caster, options);
      auto grid = leaves_grid(scene, s);
      Run& run = entry.runs.emplace_back(Run{options.seed, s.stats, std::nullopt});
      if (!o.reference.empty()) run.error = error_against(grid, reference, o.reference);
      if (k > 0) continue;
      const fs::path file = oracle + ".vtu";
      VtuOptions vtu;
      vtu.metadata = run_metadata({o.scene, sha256, "point_to_polygon", threads, options, scene.camera(),
                                   scene.contacts, identity.curve_divisions},
                                  s.stats);
      add_metadata(grid->GetFieldData(), vtu);  // the camera too, for the figures
      write_grid(grid, dir / file, vtu);
      bundle.push_back({oracle, file});
      entry.leaves = grid;
    }
  }
  write_bundle_vtm(dir / "compare.vtm", bundle);

  // One exposure and one colour range for all panels of a figure.
  double exposure = 0;
  int deepest = 0;
  for (const Entry& e : entries) {
    exposure += automatic_exposure(e.leaves) / static_cast<double>(entries.size());
    deepest = std::max(deepest, static_cast<int>(field_range(e.leaves, "level", false).second));
  }
  OffscreenRenderer renderer;
  auto figure = [&](const std::string& name, RenderOptions base) {
    std::vector<vtkSmartPointer<vtkImageData>> panels;
    for (const Entry& e : entries) {
      RenderOptions r = base;
      r.width = r.height = o.panel;
      const Run& drawn = e.runs.front();
      std::ostringstream label;
      label << upper(e.oracle) << "  " << drawn.stats.leaves << " leaves  " << std::fixed << std::setprecision(2)
            << drawn.stats.refine_seconds + drawn.stats.solve_seconds << " s";
      if (drawn.error) label << "  RMS " << 100 * drawn.error->gouraud.rms << "%";  // the shaded panels' own
      r.label = label.str();
      o.limits.stop.check();  // a panel renders in well under a second
      panels.push_back(renderer.render(e.leaves, r));
    }
    write_png(tile(panels, 2), dir / name);
  };
  std::vector<std::string> figures;
  for (const std::optional<Camera>& view : views) {
    const std::string suffix = view && !view->name.empty() ? "_" + view->name : "";
    RenderOptions shaded;
    shaded.exposure = exposure;
    shaded.camera = view;
    RenderOptions mesh = shaded;
    mesh.edges = true;
    RenderOptions level;
    level.field = "level";
    level.range = std::pair<double, double>{0, std::max(1, deepest)};
    level.camera = view;
    for (const auto& [kind, options] : {std::pair{"shaded", shaded}, {"mesh", mesh}, {"level", level}}) {
      figures.push_back(std::string("compare_") + kind + suffix + ".png");
      figure(figures.back(), options);
    }
  }

  // With a reference, each solution's error (the reference's noise removed; the metric of
  // `hrad error`) in rms per reconstruction and the linear one's bias. The csv has a row per
  // solve; the table per oracle, with several seeds their means and each error's standard
  // deviation between the seeds: Monte Carlo noise can be larger than the oracles' differences.
  const bool measured = !o.reference.empty();
  std::ostringstream csv, md;
  csv << "oracle,seed,leaves,links,rays,refine_seconds,solve_seconds,search_seconds,epsilon"
      << (measured ? ",flat_rms,gouraud_rms,linear_rms,linear_bias,resolution" : "") << "\n";
  for (const Entry& e : entries)
    for (const Run& run : e.runs) {
      const SolveStats& s = run.stats;
      csv << e.oracle << "," << run.seed << "," << s.leaves << "," << s.links << "," << s.rays << ","
          << s.refine_seconds << "," << s.solve_seconds << "," << s.search_seconds << "," << s.eps;
      if (const auto& x = run.error)
        csv << "," << x->flat.rms << "," << x->gouraud.rms << "," << x->linear.rms << "," << x->linear.bias << ","
            << x->linear.resolution;
      csv << "\n";
    }
  md << "| oracle | leaves | links | rays | refine s | solve s | search s | epsilon |"
     << (measured ? " flat RMS | Gouraud RMS | linear RMS | bias |" : "") << "\n|---|---|---|---|---|---|---|---|"
     << (measured ? "---|---|---|---|" : "") << "\n";
  for (const Entry& e : entries) {
    auto mean = [&](auto figure) { return spread(e.runs, figure).mean; };
    md << "| " << e.oracle << std::fixed << std::setprecision(0) << " | "
       << mean([](const Run& r) { return r.stats.leaves; }) << " | " << mean([](const Run& r) { return r.stats.links; })
       << " | " << mean([](const Run& r) { return static_cast<double>(r.stats.rays); }) << std::setprecision(3) << " | "
       << mean([](const Run& r) { return r.stats.refine_seconds; }) << " | "
       << mean([](const Run& r) { return r.stats.solve_seconds; }) << " | "
       << mean([](const Run& r) { return r.stats.search_seconds; }) << " | " << std::defaultfloat
       << mean([](const Run& r) { return r.stats.eps; }) << " |";
    if (measured) {
      md << std::fixed << std::setprecision(2);
      auto percent = [&](auto figure, bool sign) {
        const Spread x = spread(e.runs, [&](const Run& r) { return 100 * figure(*r.error); });
        md << " " << (sign ? std::showpos : std::noshowpos) << x.mean << std::noshowpos;
        if (o.seeds > 1) md << " ± " << x.deviation;
        md << "% |";
      };
      percent([](const SolutionError& x) { return x.flat.rms; }, false);
      percent([](const SolutionError& x) { return x.gouraud.rms; }, false);
      percent([](const SolutionError& x) { return x.linear.rms; }, false);
      percent([](const SolutionError& x) { return x.linear.bias; }, true);
      md << std::defaultfloat;
    }
    md << "\n";
  }
  if (o.seeds > 1)
    md << "\nMeans over seeds " << o.seed << " to " << o.seed + static_cast<std::uint64_t>(o.seeds) - 1
       << (measured ? "; each error with its standard deviation between them" : "") << ".\n";
  if (measured) {
    const SolutionError& first = *entries.front().runs.front().error;
    md << (o.seeds > 1 ? "" : "\n") << "Against " << o.reference << " (" << first.reflecting_points
       << " reflecting points), its noise removed; it resolves an rms down to " << std::fixed << std::setprecision(2)
       << 100 * first.linear.resolution << "%.\n";
  }
  write_atomically(dir / "compare.csv", [&](const fs::path& tmp) { std::ofstream(tmp) << csv.str(); });
  write_atomically(dir / "compare.md", [&](const fs::path& tmp) { std::ofstream(tmp) << md.str(); });
  std::cout << md.str();
  figures.insert(figures.begin(), "compare.vtm");
  for (const char* f : {"compare.md", "compare.csv"}) figures.push_back(f);
  for (const std::string& f : figures) std::cout << "wrote " << (dir / f).string() << "\n";
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto o = std::make_shared<CompareCommandOptions>();
  CLI::App* cmd = app.add_subcommand("compare", "Solve with several oracles at one element count and compare them");
  cmd->add_option("scene", o->scene, "Scene file or embedded scene name")->capture_default_str();
  add_scene_options(cmd, o->mgf, o->build);
  add_limit_options(cmd, o->limits);
  cmd->add_option("--oracles", o->oracles, "Oracles, comma separated")
      ->delimiter(',')
      ->check(CLI::IsMember(oracle_names()))
      ->capture_default_str();
  cmd->add_option("--method", o->method, "hr: link hierarchical radiosity; hmcr: hierarchical Monte Carlo radiosity")
      ->check(CLI::IsMember(method_names()))
      ->capture_default_str();
  // The same as solve's: link HR's message for a scene of many patches asks for it.
  cmd->add_flag("--clustering,!--no-clustering", o->clustering,
                "hr: refine through a cluster tree over the patches, from the root cluster linked to itself; hmcr: "
                "descend each ray's pair from the root cluster's with itself");
  cmd->add_option("--rays", o->rays, "hmcr: radiosity rays per solution (the paper: 268,500)")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_option("--deposit", o->deposit,
                  "hmcr: a ray's power goes to the leaf at its end, or where the oracle accepted")
      ->check(CLI::IsMember({"leaf", "accepted"}))
      ->capture_default_str();
  cmd->add_option("--target-elements", o->target_elements, "Leaves per solution (within 3%)")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_option("--view", o->views, "Named views to draw, comma separated (default: all the scene's views)")
      ->delimiter(',');
  cmd->add_option("--panel", o->panel, "Panel size in pixels (square)")
      ->check(CLI::Range(64, 4096))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  cmd->add_option("--seeds", o->seeds,
                  "Solves per oracle, with seeds --seed, --seed + 1, ...: the table gives their means, and with "
                  "--reference each error's standard deviation between them; the figures show the first")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output directory")->capture_default_str();
  cmd->add_option("--reference", o->reference,
                  "A reference .vtp of the scene (hrad reference): the table and panels add each solution's error");
  cmd->callback([o] { run_compare(*o); });
}

}  // namespace hrad
