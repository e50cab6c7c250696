#include <iostream>

#include "app/commands.h"
#include "io/atomic_file.h"
#include "io/scene_reader.h"
#include "io/vtu_writer.h"

namespace hrad {

namespace {

struct InfoOptions {
  std::string scene = default_scene;
  std::string vtu;
  SceneBuildOptions build;
};

void run_info(const InfoOptions& options) {
  if (!options.vtu.empty()) {
    std::filesystem::path out(options.vtu);
    require_writable_directory(out.has_parent_path() ? out.parent_path() : ".");
  }
  Scene scene = read_scene(options.scene, options.build);
  std::cout << "scene           " << options.scene << "\n" << describe(scene);
  for (size_t i = 0; i < scene.patches.size(); ++i) {
    const Patch& p = scene.patches[i];
    const Material& m = scene.material(p);
    if (is_black(m.emission)) continue;
    std::cout << "emitter         patch " << i << " '" << scene.groups[p.group] << "' area " << p.area << ", E = ("
              << m.emission.r << ", " << m.emission.g << ", " << m.emission.b << ")\n";
  }
  if (scene.dropped_faces > 0) std::cerr << "hrad: warning: dropped " << scene.dropped_faces << " zero-area face(s)\n";
  if (!options.vtu.empty()) {
    write_patches_vtu(scene, options.vtu, {.metadata = {{"scene", options.scene}, {"hrad_version", HRAD_VERSION}}});
    std::cout << "wrote           " << options.vtu << "\n";
  }
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* info = app.add_subcommand("info", "Describe a scene: patches, emitters, area, power");
  info->add_option("scene", options->scene, "Scene file (.obj, .ply, .off, .stl, .om) or embedded scene name")
      ->capture_default_str();
  info->add_option("-o,--vtu", options->vtu, "Write the patches as a VTK unstructured grid (.vtu)");
  info->add_option("--planarity-tolerance", options->build.planarity_tolerance,
                   "Split quads whose vertices leave their plane by more than this fraction of the diagonal")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  info->callback([options] { run_info(*options); });
}

}  // namespace hrad
