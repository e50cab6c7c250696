#include "io/scene_reader.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "io/embedded_scenes.h"
#include "io/input_error.h"
#include "io/obj_reader.h"
#include "io/sha256.h"

namespace hrad {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::unique_ptr<std::istream> open_file(const fs::path& path) {
  auto in = std::make_unique<std::ifstream>(path);
  if (!*in) return nullptr;
  return in;
}

std::unique_ptr<std::istream> open_embedded(const std::string& name) {
  const EmbeddedFile* f = find_embedded_file(name);
  if (!f) return nullptr;
  return std::make_unique<std::istringstream>(std::string(f->text));
}

SceneInput read_mesh(const fs::path& path) {
  using Mesh = OpenMesh::PolyMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;
  Mesh mesh;
  if (!OpenMesh::IO::read_mesh(mesh, path.string()))
    throw InputError(path.string(), 0, "OpenMesh cannot read this file (malformed, or not PLY/OFF/STL/OM)");
  SceneInput input;
  input.groups.push_back(path.stem().string());
  input.materials.push_back({"default", {0.5, 0.5, 0.5}, {}, path.string()});
  for (auto face : mesh.faces()) {
    InputFace f;
    f.origin = path.string() + ": face " + std::to_string(face.idx());
    for (auto vertex : face.vertices()) {
      const auto& p = mesh.point(vertex);
      f.vertices.push_back({p[0], p[1], p[2]});
    }
    input.faces.push_back(std::move(f));
  }
  if (input.faces.empty()) throw InputError(path.string(), 0, "no faces");
  return input;
}

double camera_number(std::istream& in, const std::string& name, int line) {
  double v;
  if (!(in >> v) || !std::isfinite(v)) throw InputError(name, line, "expected a finite number");
  return v;
}

}  // namespace

Camera read_camera(std::istream& in, const std::string& name) {
  Camera camera;
  bool has_eye = false;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    std::istringstream words(text.substr(0, text.find('#')));
    std::string key;
    if (!(words >> key)) continue;
    auto vec = [&] {
      Vec3 v;
      v.x = camera_number(words, name, line);
      v.y = camera_number(words, name, line);
      v.z = camera_number(words, name, line);
      return v;
    };
    if (key == "eye")
      camera.eye = vec(), has_eye = true;
    else if (key == "direction")
      camera.direction = vec();
    else if (key == "up")
      camera.up = vec();
    else if (key == "fov")
      camera.vertical_fov_degrees = camera_number(words, name, line);
    else
      throw InputError(name, line, "unknown camera key '" + key + "' (eye, direction, up, fov)");
    std::string extra;
    if (words >> extra) throw InputError(name, line, "unexpected '" + extra + "'");
  }
  if (!has_eye) throw InputError(name, 0, "camera has no eye");
  if (length(camera.direction) == 0 || length(cross(camera.direction, camera.up)) == 0)
    throw InputError(name, 0, "camera direction is zero or parallel to up");
  if (!(camera.vertical_fov_degrees > 0 && camera.vertical_fov_degrees < 180))
    throw InputError(name, 0, "camera fov must be in (0, 180) degrees");
  return camera;
}

namespace {
bool names_embedded_scene(const fs::path& path) {
  return !fs::exists(path) && find_embedded_file(path.stem().string() + ".obj") &&
         (path.extension().empty() || path.extension() == ".obj") && !path.has_parent_path();
}
}  // namespace

std::string scene_sha256(const std::string& path_or_name) {
  const fs::path path(path_or_name);
  if (names_embedded_scene(path)) return sha256_hex(find_embedded_file(path.stem().string() + ".obj")->text);
  return sha256_hex_of_file(path);
}

Scene read_scene(const std::string& path_or_name, const SceneBuildOptions& options) {
  fs::path path(path_or_name);
  const bool embedded = names_embedded_scene(path);
  const std::string stem = path.stem().string();
  const std::string shown = embedded ? stem + ".obj (embedded)" : path.string();

  SceneInput input;
  std::unique_ptr<std::istream> camera_in;
  std::string camera_name;
  if (embedded) {
    auto obj = open_embedded(stem + ".obj");
    input = read_obj(*obj, shown, [](const std::string& mtl) {
      return MtlSource{open_embedded(mtl), mtl + " (embedded)"};
    });
    camera_in = open_embedded(stem + ".camera");
    camera_name = stem + ".camera (embedded)";
  } else {
    if (!fs::exists(path)) throw InputError(shown, 0, "no such file");
    if (fs::is_directory(path)) throw InputError(shown, 0, "is a directory, not a scene file");
    const std::string ext = lower(path.extension().string());
    if (ext == ".obj") {
      auto obj = open_file(path);
      if (!obj) throw InputError(shown, 0, "cannot open for reading");
      const fs::path dir = path.parent_path();
      input = read_obj(*obj, shown, [&](const std::string& mtl) {
        return MtlSource{open_file(dir / mtl), (dir / mtl).string()};
      });
    } else if (ext == ".ply" || ext == ".off" || ext == ".stl" || ext == ".om") {
      input = read_mesh(path);
    } else {
      throw InputError(shown, 0, "unknown scene format '" + ext + "' (.obj, .ply, .off, .stl, .om)");
    }
    fs::path camera_path = fs::path(path).replace_extension(".camera");
    camera_in = open_file(camera_path);
    camera_name = camera_path.string();
  }
  if (camera_in) input.camera = read_camera(*camera_in, camera_name);

  input.name = shown;
  return build_scene(std::move(input), options);
}

}  // namespace hrad
