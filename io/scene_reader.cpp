#include "io/scene_reader.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <utility>

#include "io/embedded_scenes.h"
#include "io/input_error.h"
#include "io/mgf_reader.h"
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

ViewsFile read_views(std::istream& in, const std::string& name) {
  ViewsFile file;
  struct Pending {
    Camera camera;
    bool has_eye = false;
    int line = 0;
  };
  std::vector<Pending> views;
  auto check = [&](const Pending& v) {
    const Camera& c = v.camera;
    const std::string which = c.name.empty() ? "camera" : "view '" + c.name + "'";
    if (!v.has_eye) throw InputError(name, v.line, which + " has no eye");
    if (length(c.direction) == 0 || length(cross(c.direction, c.up)) == 0)
      throw InputError(name, v.line, which + ": direction is zero or parallel to up");
    if (!(c.vertical_fov_degrees > 0 && c.vertical_fov_degrees < 180))
      throw InputError(name, v.line, which + ": fov must be in (0, 180) degrees");
  };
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
    if (key == "view") {
      Pending next;
      next.line = line;
      if (!(words >> next.camera.name)) throw InputError(name, line, "view needs a name");
      for (const Pending& v : views)
        if (v.camera.name == next.camera.name) throw InputError(name, line, "view '" + v.camera.name + "' twice");
      views.push_back(next);
      continue;
    }
    if (key == "scene-sha256") {
      if (!(words >> file.scene_sha256)) throw InputError(name, line, "scene-sha256 needs a hex digest");
      continue;
    }
    if (views.empty()) views.push_back({{}, false, line});  // keys before any view: the one camera
    Pending& v = views.back();
    if (key == "eye")
      v.camera.eye = vec(), v.has_eye = true;
    else if (key == "direction")
      v.camera.direction = vec();
    else if (key == "up")
      v.camera.up = vec();
    else if (key == "fov")
      v.camera.vertical_fov_degrees = camera_number(words, name, line);
    else
      throw InputError(name, line, "unknown camera key '" + key + "' (view, eye, direction, up, fov, scene-sha256)");
    std::string extra;
    if (words >> extra) throw InputError(name, line, "unexpected '" + extra + "'");
  }
  if (views.empty()) throw InputError(name, 0, "no camera (eye, direction, up, fov)");
  for (const Pending& v : views) {
    check(v);
    file.views.push_back(v.camera);
  }
  return file;
}

Camera read_camera(std::istream& in, const std::string& name) { return read_views(in, name).views.front(); }

namespace {

// Scene names whose embedded file is named otherwise: the office's file must not share its name
// with RenderPark's office.mgf, which the tests and the bench read from ../shared.
constexpr std::pair<std::string_view, std::string_view> embedded_aliases[] = {{"office", "office_room.mgf"}};

// The embedded scene a name stands for ("cornell_box.obj", "office_room.mgf"), when no file has it.
const EmbeddedFile* embedded_scene(const fs::path& path) {
  if (fs::exists(path) || path.has_parent_path()) return nullptr;
  for (const auto& [name, file] : embedded_aliases)
    if (path.string() == name) return find_embedded_file(file);
  for (const char* ext : {".obj", ".mgf"})
    if (path.extension().empty() || path.extension() == ext)
      if (const EmbeddedFile* f = find_embedded_file(path.stem().string() + ext)) return f;
  return nullptr;
}

// The views kept in data/ for a scene kept elsewhere (RenderPark's office), found by the
// scene file's digest.
std::vector<Camera> embedded_views_for(const std::string& sha256) {
  for (const EmbeddedFile& f : embedded_files()) {
    if (!f.name.ends_with(".camera")) continue;
    std::istringstream in{std::string(f.text)};
    ViewsFile views = read_views(in, std::string(f.name) + " (embedded)");
    if (views.scene_sha256 == sha256) return views.views;
  }
  return {};
}

}  // namespace

std::string scene_sha256(const std::string& path_or_name) {
  if (const EmbeddedFile* f = embedded_scene(path_or_name)) return sha256_hex(f->text);
  return sha256_hex_of_file(path_or_name);
}

bool is_mgf_scene(const std::string& path_or_name) {
  if (const EmbeddedFile* f = embedded_scene(path_or_name)) return std::string_view(f->name).ends_with(".mgf");
  return lower(fs::path(path_or_name).extension().string()) == ".mgf";
}

Scene read_scene(const std::string& path_or_name, const SceneBuildOptions& options, const MgfOptions& mgf) {
  fs::path path(path_or_name);
  const EmbeddedFile* embedded = embedded_scene(path);
  const std::string shown = embedded ? std::string(embedded->name) + " (embedded)" : path.string();

  SceneInput input;
  std::unique_ptr<std::istream> camera_in;
  std::string camera_name;
  if (embedded) {
    const std::string stem = path.stem().string();
    if (std::string_view(embedded->name).ends_with(".mgf")) {
      // Read under the scene's name, which becomes the top of its group names ("office/desk").
      const std::string main = stem + ".mgf";
      input = read_mgf(
          main,
          [&](const std::string& name) {
            const std::string file = name == main ? std::string(embedded->name) : name;
            return MgfSource{open_embedded(file), file + " (embedded)"};
          },
          mgf);
    } else {
      auto obj = open_embedded(std::string(embedded->name));
      input = read_obj(*obj, shown, [](const std::string& mtl) {
        return MtlSource{open_embedded(mtl), mtl + " (embedded)"};
      });
    }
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
    } else if (ext == ".mgf") {
      input = read_mgf(
          path.string(),
          [](const std::string& file) {
            return MgfSource{fs::is_regular_file(file) ? open_file(file) : nullptr, file};
          },
          mgf);
    } else if (ext == ".ply" || ext == ".off" || ext == ".stl" || ext == ".om") {
      input = read_mesh(path);
    } else {
      throw InputError(shown, 0, "unknown scene format '" + ext + "' (.obj, .mgf, .ply, .off, .stl, .om)");
    }
    fs::path camera_path = fs::path(path).replace_extension(".camera");
    camera_in = open_file(camera_path);
    camera_name = camera_path.string();
  }
  if (camera_in)
    input.views = read_views(*camera_in, camera_name).views;
  else if (!embedded)
    input.views = embedded_views_for(sha256_hex_of_file(path));

  input.name = shown;
  return build_scene(std::move(input), options);
}

}  // namespace hrad
