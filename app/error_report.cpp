#include "app/error_report.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "io/scene_reader.h"
#include "io/vtu_writer.h"

namespace hrad {

SceneIdentity scene_identity(const std::string& scene, const MgfOptions& mgf) {
  return {scene, scene_sha256(scene), is_mgf_scene(scene) ? std::to_string(mgf.curve_divisions) : ""};
}

SceneIdentity solution_identity(vtkFieldData* metadata) {
  return {metadata_value(metadata, "scene"), metadata_value(metadata, "scene_sha256"),
          metadata_value(metadata, "curve_divisions")};
}

ReferenceFile read_reference_for(const std::string& path, const SceneIdentity& solution) {
  ReferenceFile reference = read_reference_file(path);
  if (!reference.scene_sha256.empty() && !solution.sha256.empty() && reference.scene_sha256 != solution.sha256)
    throw std::runtime_error(path + ": a reference of " + reference.scene + ", but the solution is of " +
                             solution.scene + ", another scene file (SHA-256 " + reference.scene_sha256.substr(0, 12) +
                             "... against " + solution.sha256.substr(0, 12) + "...)");
  if (!reference.curve_divisions.empty() && !solution.curve_divisions.empty() &&
      reference.curve_divisions != solution.curve_divisions)
    throw std::runtime_error(path + ": traced with --curve-divisions " + reference.curve_divisions +
                             ", but the solution is made with " + solution.curve_divisions +
                             ": the curved surfaces are other polygons");
  return reference;
}

SolutionError error_against(vtkUnstructuredGrid* leaves, const ReferenceFile& reference, const std::string& path) {
  SolutionError e = solution_error(leaves, reference.points);
  if (e.located == 0 && e.points > 0)
    throw std::runtime_error(path + ": none of its " + std::to_string(e.points) +
                             " points lies in the solution's leaves of its face: is it a reference of this scene?");
  return e;
}

std::string describe_error(const SolutionError& e, const std::string& path) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  out << "reference       " << path << " (" << e.reflecting_points
      << " reflecting points; its noise resolves rms down to " << e.linear.resolution << ")\n";
  for (const auto& [name, m] : {std::pair{"flat   ", &e.flat}, {"gouraud", &e.gouraud}, {"linear ", &e.linear}}) {
    out << "error " << name << "   rms " << m->rms << "  bias " << std::showpos << m->bias << std::noshowpos;
    if (m->largest_point >= 0)
      out << "  (its largest point " << std::setprecision(1) << 100 * m->largest_share << "% of the squared error)"
          << std::setprecision(4);
    out << "\n";
  }
  return out.str();
}

}  // namespace hrad
