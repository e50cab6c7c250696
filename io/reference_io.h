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
// A reference file's points and the scene they were traced in, as its metadata records it
// (empty where an older file does not): `scene_sha256` of the scene file, and for an MGF scene
// `curve_divisions`, which decides the polygons of its curved surfaces.
struct ReferenceFile {
  std::vector<ReferencePoint> points;
  std::string scene, scene_sha256, curve_divisions;
};

// Each throws naming the file if it is not such a file.
ReferenceFile read_reference_file(const std::filesystem::path& path);
std::vector<ReferencePoint> read_reference_vtp(const std::filesystem::path& path);

}  // namespace hrad
