#pragma once
// The run metadata stored as field data in every file a solve writes (docs/output.md).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "solver/solver.h"

namespace hrad {

struct RunDescription {
  std::string scene, scene_sha256, form_factor;
  int threads = 1;
  const SolveOptions& options;
  std::optional<Camera> camera;  // the scene's standard camera, for figures
  ContactReport contacts;        // how the scene was cut where geometry touches
  std::string curve_divisions;   // an MGF scene's polygons per quarter circle; "" for other formats
};

std::vector<std::pair<std::string, std::string>> run_metadata(const RunDescription& run, const SolveStats& stats);

}  // namespace hrad
