#include <iostream>
#include <map>

#include "app/commands.h"
#include "io/atomic_file.h"
#include "io/scene_reader.h"
#include "io/vtu_writer.h"

namespace hrad {

namespace {

struct InfoOptions {
  std::string scene = default_scene;
  MgfOptions mgf;
  std::string vtu;
  SceneBuildOptions build;
};

void run_info(const InfoOptions& options) {
  if (!options.vtu.empty()) {
    std::filesystem::path out(options.vtu);
    require_writable_directory(out.has_parent_path() ? out.parent_path() : ".");
  }
  Scene scene = read_scene(options.scene, options.build, options.mgf);
  std::cout << "scene           " << options.scene << "\n" << describe(scene);
  // Emitters by object and material: a tessellated lamp is hundreds of patches.
  std::map<std::pair<int, int>, std::pair<int, double>> emitters;  // (group, material) -> (patches, area)
  for (const Patch& p : scene.patches)
    if (!is_black(scene.material(p).emission)) {
      auto& [count, area] = emitters[{p.group, p.material}];
      ++count, area += p.area;
    }
  for (const auto& [key, value] : emitters) {
    const Rgb& e = scene.materials[key.second].emission;
    std::cout << "emitter         '" << scene.groups[key.first] << "' material '" << scene.materials[key.second].name
              << "': " << value.first << " patch(es), area " << value.second << ", E = (" << e.r << ", " << e.g << ", "
              << e.b << ")\n";
  }
  warn_of_dropped_faces(scene);
  if (!options.vtu.empty()) {
    const VtuOptions vtu{.metadata = {{"scene", options.scene}, {"hrad_version", HRAD_VERSION}}};
    write_patches_vtu(scene, options.vtu, vtu);
    std::cout << "wrote           " << options.vtu << "\n";
    if (!scene.left_out.empty()) {
      // What contacts left out, in the same arrays, to see where in ParaView.
      Scene left_out = scene;
      left_out.patches = scene.left_out;
      std::filesystem::path out(options.vtu);
      out.replace_filename(out.stem().string() + "_left_out.vtu");
      write_patches_vtu(left_out, out, vtu);
      std::cout << "wrote           " << out.string() << " (the " << scene.left_out.size() << " pieces left out)\n";
    }
  }
}

}  // namespace

void warn_of_dropped_faces(const Scene& scene) {
  if (scene.dropped_faces == 0) return;
  std::cerr << "hrad: warning: dropped " << scene.dropped_faces << " face(s) of which no patch could be made"
            << (scene.dropped_faces > static_cast<int>(scene.dropped.size()) ? "; the first:\n" : ":\n");
  for (const std::string& why : scene.dropped) std::cerr << "  " << why << "\n";
}

void add_info_command(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* info = app.add_subcommand("info", "Describe a scene: patches, emitters, area, power");
  info->add_option("scene", options->scene, "Scene file (.obj, .ply, .off, .stl, .om) or embedded scene name")
      ->capture_default_str();
  add_scene_options(info, options->mgf, options->build);
  info->add_option(
      "-o,--vtu", options->vtu,
      "Write the patches as a VTK unstructured grid (.vtu), and those contacts left out beside it (NAME_left_out.vtu)");
  info->add_option("--planarity-tolerance", options->build.planarity_tolerance,
                   "Split quads whose vertices leave their plane by more than this fraction of the diagonal")
      ->capture_default_str()
      ->check(positive_number);
  info->callback([options] { run_info(*options); });
}

}  // namespace hrad
