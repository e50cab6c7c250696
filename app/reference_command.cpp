#include <tbb/global_control.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <iomanip>
#include <iostream>
#include <thread>

#include "app/commands.h"
#include "app/error_report.h"
#include "app/run_control.h"
#include "io/atomic_file.h"
#include "io/reference_io.h"
#include "io/scene_reader.h"
#include "io/solution_error.h"
#include "solver/ray_caster.h"

namespace hrad {

namespace {

struct ReferenceCommandOptions {
  std::string scene = default_scene, output = "reference.vtp";
  MgfOptions mgf;
  int threads = 0;
  ReferenceOptions reference;
};

void run_reference(const ReferenceCommandOptions& o) {
  require_writable_directory(std::filesystem::absolute(o.output).parent_path());
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);
  // The scene as given, not cut at its contacts: a path tracer needs no mesh, and a reference
  // must not share the solver's model of them.
  SceneBuildOptions as_given;
  as_given.contacts.cut = false;
  Scene scene = read_scene(o.scene, as_given, o.mgf);
  RayCaster caster(scene);
  const auto points = reference_radiosity(scene, caster, o.reference);
  double relative = 0;
  for (const ReferencePoint& p : points)
    if (luminance(p.radiosity) > 0) relative += luminance(p.standard_error) / luminance(p.radiosity) / points.size();
  const SceneIdentity traced = scene_identity(o.scene, o.mgf);
  VtuOptions file{.metadata = {{"scene", o.scene},
                               {"scene_sha256", traced.sha256},
                               {"points", std::to_string(o.reference.points)},
                               {"paths", std::to_string(o.reference.paths)},
                               {"seed", std::to_string(o.reference.seed)},
                               {"hrad_version", HRAD_VERSION}}};
  if (!traced.curve_divisions.empty()) file.metadata.push_back({"curve_divisions", traced.curve_divisions});
  write_reference_vtp(points, o.output, file);
  std::cout << "points          " << points.size() << "\n"
            << "paths per point " << o.reference.paths << "\n"
            << "mean relative standard error " << relative << "\n"
            << "wrote           " << o.output << "\n";
}

struct ErrorCommandOptions {
  std::string solution, reference;
  std::string points;  // a .vtp of the reference's points with the solution's values; "" for none
};

void print(const char* what, const ErrorMeasures& m) {
  std::cout << std::left << std::setw(22) << what << std::right << std::fixed << std::setprecision(4) << " rms "
            << std::setw(8) << m.rms << "  bias " << std::setw(8) << std::showpos << m.bias << std::noshowpos << "\n";
}

void run_error(const ErrorCommandOptions& o) {
  if (!o.points.empty()) require_writable_directory(std::filesystem::absolute(o.points).parent_path());
  // A solve's output folder stands for its leaves.
  std::filesystem::path solution = o.solution;
  if (std::filesystem::is_directory(solution)) solution /= "leaves.vtu";
  if (!std::filesystem::exists(solution)) throw std::runtime_error(solution.string() + ": no such file");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  // Asked first, quietly: reading would print VTK's parser errors before ours.
  if (!reader->CanReadFile(solution.c_str())) throw std::runtime_error(solution.string() + ": not a leaves .vtu");
  reader->SetFileName(solution.c_str());
  reader->Update();
  if (reader->GetErrorCode() != 0 || reader->GetOutput()->GetNumberOfCells() == 0)
    throw std::runtime_error(solution.string() + ": not a leaves .vtu");
  const ReferenceFile file = read_reference_for(o.reference, solution_identity(reader->GetOutput()->GetFieldData()));
  const std::vector<ReferencePoint>& reference = file.points;
  const SolutionError e = error_against(reader->GetOutput(), file, o.reference);
  std::cout << "reference points " << e.points << " (" << e.located
            << " located in their face's leaves: " << e.reflecting_points << " reflecting, " << e.emitter_points
            << " on emitters, " << e.unreached_points << " that no light reaches; " << e.outside_points
            << " in parts of their face the solution does not model)\n"
            << "relative error of reflected luminance, the reference's noise removed:\n";
  print("flat", e.flat);
  print("gouraud", e.gouraud);
  print("linear", e.linear);
  std::cout << std::left << std::setw(22) << "resolved down to" << std::right << " " << std::setprecision(4)
            << e.linear.resolution << " (the reference's noise: an rms below it is within that)\n";
  // A hot spot (beside a lamp's bulb) can hold most of a scene's error in one point.
  std::cout << "the point with the largest error: its share of the squared error, the rms without it\n";
  for (const auto& [name, m] : {std::pair{"flat", &e.flat}, {"gouraud", &e.gouraud}, {"linear", &e.linear}}) {
    if (m->largest_point < 0) continue;
    const ReferencePoint& p = reference[static_cast<size_t>(m->largest_point)];
    std::cout << std::left << std::setw(22) << name << std::right << " share " << std::setprecision(3)
              << m->largest_share << "  rms " << std::setprecision(4) << m->rms_without_largest << "  (point "
              << m->largest_point << ", face " << p.face << ", at " << std::setprecision(4) << p.position.x << " "
              << p.position.y << " " << p.position.z << ")\n";
  }
  const char* channel[3] = {"flat R", "flat G", "flat B"};
  for (int c = 0; c < 3; ++c) print(channel[c], e.flat_channels[c]);
  std::cout << "apart:\n";
  print("emitters, flat", e.emitters);
  std::cout << std::left << std::setw(22) << "unreached, leaked" << std::right << " " << std::setprecision(4)
            << e.unreached_leak << " of the reflecting mean\n";
  std::cout << "the faces that hold most of the squared error:\n";
  for (const auto& [name, kind] : {std::pair{"flat", Reconstruction::flat},
                                   {"gouraud", Reconstruction::gouraud},
                                   {"linear", Reconstruction::linear}}) {
    std::cout << std::left << std::setw(22) << name << std::right;
    for (const FaceShare& f : largest_faces(e, kind, 5))
      std::cout << " face " << f.face << " (" << f.points << " points) " << std::setprecision(1) << 100 * f.share
                << "%;";
    std::cout << "\n";
  }
  for (const auto& [name, by_face] : {std::pair{"gouraud", &e.gouraud_by_face}, {"linear", &e.linear_by_face}}) {
    std::cout << "per face (its own mean), " << name << ":\n";
    for (const auto& [face, m] : *by_face)
      print(("face " + std::to_string(face) + " (" + std::to_string(e.points_by_face.at(face)) + " points)").c_str(),
            m);
  }
  if (o.points.empty()) return;
  vtkFieldData* metadata = reader->GetOutput()->GetFieldData();
  write_point_errors_vtp(reference, e, o.points,
                         {.metadata = {{"solution", solution.string()},
                                       {"reference", o.reference},
                                       {"scene", metadata_value(metadata, "scene")},
                                       {"scene_sha256", metadata_value(metadata, "scene_sha256")},
                                       {"hrad_version", HRAD_VERSION}}});
  std::cout << "wrote           " << o.points << "\n";
}

}  // namespace

void add_reference_commands(CLI::App& app) {
  auto r = std::make_shared<ReferenceCommandOptions>();
  CLI::App* cmd = app.add_subcommand("reference", "Path-traced radiosity at surface points, independent of any mesh");
  cmd->add_option("scene", r->scene, "Scene file or embedded scene name")->capture_default_str();
  add_scene_options(cmd, r->mgf);
  r->reference.stop = interrupt_token();
  cmd->add_option("--points", r->reference.points, "Stratified surface points")
      ->check(positive_number)
      ->capture_default_str();
  cmd->add_option("--paths", r->reference.paths, "Paths per point")->check(positive_number)->capture_default_str();
  cmd->add_option("--seed", r->reference.seed, "Random seed")->capture_default_str();
  cmd->add_option("--threads", r->threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("-o,--output", r->output, ".vtp to write")->capture_default_str();
  cmd->callback([r] { run_reference(*r); });

  auto e = std::make_shared<ErrorCommandOptions>();
  CLI::App* err = app.add_subcommand("error", "A solution's error against a reference");
  err->add_option("solution", e->solution, "Leaves .vtu, or hrad solve's output folder")->required();
  err->add_option("reference", e->reference, "Reference .vtp (hrad reference)")->required();
  err->add_option("-o,--points", e->points,
                  "Also write the reference's points with the solution's values and errors there (.vtp), to see in "
                  "ParaView where the error sits");
  err->callback([e] { run_error(*e); });
}

}  // namespace hrad
