#pragma once
// Writes a solution's leaves as a .vtu (the full output contract comes with docs/output.md).

#include <filesystem>

#include "io/vtu_writer.h"
#include "solver/solver.h"

namespace hrad {

// Cell data: radiosity (3, W/unit^2), luminance, emission (3), reflectance (3), level, patch_id, element_id, area,
// entropy, mutual_information, delta (bits) and oracle (largest oracle value / eps).
void write_leaves_vtu(const Scene& scene, const Solution& solution, const std::filesystem::path& path,
                      const VtuOptions& options = {});

}  // namespace hrad
