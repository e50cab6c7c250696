#pragma once
// Reads a scene file into the solver's scene model. Formats by extension: .obj (with .mtl);
// .ply, .off, .stl, .om through OpenMesh (geometry only, one grey default material). A sidecar
// <scene>.camera, when present, gives the standard camera. A name with no file behind it that
// matches a scene of data/ ("cornell_box") reads the embedded copy.

#include <filesystem>
#include <istream>
#include <optional>
#include <string>

#include "solver/scene.h"

namespace hrad {

inline constexpr const char* default_scene = "cornell_box";

Scene read_scene(const std::string& path_or_name, const SceneBuildOptions& options = {});

// SHA-256 of the scene file (for an embedded scene, of its embedded .obj), hex.
std::string scene_sha256(const std::string& path_or_name);

// "eye x y z", "direction x y z", "up x y z", "fov degrees" (vertical), one per line.
Camera read_camera(std::istream& in, const std::string& name);

}  // namespace hrad
