#pragma once
// The path-traced reference as a VTK XML poly data file (.vtp): one vertex per point, with
// point data `radiosity` (3), `stderr` (3), `patch_id` and `normal` (3).

#include <filesystem>
#include <vector>

#include "io/vtu_writer.h"
#include "solver/reference.h"

namespace hrad {

void write_reference_vtp(const std::vector<ReferencePoint>& points, const std::filesystem::path& path,
                         const VtuOptions& options = {});
// Throws naming the file if it is not such a file.
std::vector<ReferencePoint> read_reference_vtp(const std::filesystem::path& path);

}  // namespace hrad
