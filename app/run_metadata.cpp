#include "app/run_metadata.h"

#include <sstream>

#include "solver/information.h"

namespace hrad {

std::vector<std::pair<std::string, std::string>> run_metadata(const RunDescription& run, const SolveStats& s) {
  auto str = [](auto v) {
    std::ostringstream out;
    out.precision(10);
    out << v;
    return out.str();
  };
  auto vec = [&](const auto& v) { return str(v.x) + " " + str(v.y) + " " + str(v.z); };
  std::vector<std::pair<std::string, std::string>> m = {
      {"scene", run.scene},
      {"scene_sha256", run.scene_sha256},
      {"hrad_version", HRAD_VERSION},
      {"method", s.method},
      {"oracle", s.oracle},
      {"epsilon", str(s.eps)},
      {"samples", str(run.options.samples)},
      {"transport_samples", str(run.options.transport_samples)},
      {"form_factor", run.form_factor},
      {"min_area", str(run.options.min_area)},
      {"seed", str(run.options.seed)},
      {"threads", str(run.threads)},
      {"log_base", str(log_base)},
      {"rays", str(s.rays)},
      {"leaves", str(s.leaves)},
      {"elements", str(s.elements)},
      {"links", str(s.links)},
      {"passes", str(s.passes)},
      {"refine_seconds", str(s.refine_seconds)},
      {"solve_seconds", str(s.solve_seconds)},
      {"search_seconds", str(s.search_seconds)},
      {"row_correction", s.rows_corrected ? "yes" : "no"},
      {"correction_noise", str(run.options.correction_noise)},
      {"correction_lines", str(run.options.correction_lines)},
      {"smooth_links", run.options.smooth_links ? "yes" : "no"},
      {"correction_rays", str(s.correction_rays)},
      {"contacts", describe(run.contacts)},
      {"emitted_power", vec(Vec3{s.emitted.r, s.emitted.g, s.emitted.b})},
      {"absorbed_power", vec(Vec3{s.absorbed.r, s.absorbed.g, s.absorbed.b})},
      {"H_dv", str(s.entropy)},
      {"I_dv", str(s.mutual_information)},
      {"I_v", str(s.continuous_mi)},
      {"I_v_standard_error", str(s.continuous_mi_error)},
      {"delta", str(s.delta)}};
  if (!run.curve_divisions.empty()) m.push_back({"curve_divisions", run.curve_divisions});
  if (s.method == "hmcr") {
    m.push_back({"radiosity_rays", str(s.radiosity_rays)});
    m.push_back({"ray_budget", str(run.options.rays)});
    m.push_back({"oracle_lines", str(s.oracle_lines)});
    m.push_back({"iterations", str(s.iterations)});
    m.push_back({"incremental_iterations", str(s.incremental_iterations)});
    m.push_back({"regular_iterations", str(s.regular_iterations)});
    m.push_back({"pairs_evaluated", str(s.pairs_evaluated)});
    m.push_back({"stratified", run.options.stratified ? "yes" : "no"});
    m.push_back({"deposit", run.options.deposit});
  }
  if (run.camera) {
    m.push_back({"camera_eye", vec(run.camera->eye)});
    m.push_back({"camera_direction", vec(run.camera->direction)});
    m.push_back({"camera_up", vec(run.camera->up)});
    m.push_back({"camera_fov", str(run.camera->vertical_fov_degrees)});
  }
  return m;
}

}  // namespace hrad
