#pragma once
// Reads a scene file into the solver's scene model. Formats by extension: .obj (with .mtl);
// .mgf (mgf_reader.h); .ply, .off, .stl, .om through OpenMesh (geometry only, one grey default
// material). A sidecar <scene>.camera gives the standard camera or named views; for a scene
// kept elsewhere, a .camera file of data/ whose scene-sha256 matches the file's does. A name
// with no file behind it that matches a scene of data/ ("cornell_box", "office") reads the
// embedded copy.

#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "io/mgf_reader.h"
#include "solver/scene.h"

namespace hrad {

inline constexpr const char* default_scene = "cornell_box";

Scene read_scene(const std::string& path_or_name, const SceneBuildOptions& options = {}, const MgfOptions& mgf = {});

// SHA-256 of the scene file (for an embedded scene, of its embedded .obj), hex.
std::string scene_sha256(const std::string& path_or_name);

// Whether the scene is read as MGF, whose curved surfaces --curve-divisions tessellates.
bool is_mgf_scene(const std::string& path_or_name);

// A camera file: "eye x y z", "direction x y z", "up x y z", "fov degrees" (vertical), one per
// line; "view NAME" begins a named view, "scene-sha256 HEX" ties the views to one scene file.
struct ViewsFile {
  std::string scene_sha256;
  std::vector<Camera> views;
};
ViewsFile read_views(std::istream& in, const std::string& name);
Camera read_camera(std::istream& in, const std::string& name);  // the first view

}  // namespace hrad
