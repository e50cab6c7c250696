#include "tests/support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "io/scene_reader.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"

namespace hrad::test {

namespace fs = std::filesystem;

Polygon rectangle(int axis, double offset, double u0, double u1, double v0, double v1, bool flip) {
  auto point = [&](double u, double v) {
    double c[3];
    c[axis] = offset;
    c[(axis + 1) % 3] = u;
    c[(axis + 2) % 3] = v;
    return Vec3{c[0], c[1], c[2]};
  };
  // (u, v, axis) is right-handed, so counter-clockwise in (u, v) faces +axis.
  Vec3 a = point(u0, v0), b = point(u1, v0), c = point(u1, v1), d = point(u0, v1);
  return flip ? make_quad(a, d, c, b) : make_quad(a, b, c, d);
}

Scene make_scene(const std::vector<TestFace>& faces, bool require_emitter, const ContactOptions& contacts) {
  SceneInput input;
  input.name = "test scene";
  for (size_t i = 0; i < faces.size(); ++i) {
    input.materials.push_back(
        {std::string("m").append(std::to_string(i)), faces[i].reflectance, faces[i].emission, ""});
    const auto v = faces[i].shape.vertices();
    input.faces.push_back(
        {{v.begin(), v.end()}, static_cast<int>(i), 0, std::string("face ").append(std::to_string(i))});
  }
  SceneBuildOptions options;
  options.require_emitter = require_emitter;
  options.contacts = contacts;
  return build_scene(std::move(input), options);
}

Scene cornell_box() { return read_scene("cornell_box"); }

std::vector<Polygon> cube_faces(double s) {
  return {rectangle(0, 0, 0, s, 0, s),       rectangle(0, s, 0, s, 0, s, true), rectangle(1, 0, 0, s, 0, s),
          rectangle(1, s, 0, s, 0, s, true), rectangle(2, 0, 0, s, 0, s),       rectangle(2, s, 0, s, 0, s, true)};
}

BothWays solve_with_and_without_clustering(const Scene& scene, SolveOptions options) {
  const RayCaster caster(scene);
  BothWays both;
  options.clustering = true;
  both.with = solve(scene, caster, options);
  options.clustering = false;
  both.without = solve(scene, caster, options);
  return both;
}

Scene furnished_room() {
  std::vector<TestFace> faces;
  const Rgb grey{0.5, 0.5, 0.5};
  for (const Polygon& wall : cube_faces(1)) faces.push_back({wall, grey, {}});
  faces.push_back({rectangle(1, 0.999, 0.4, 0.6, 0.4, 0.6, true), {}, {20, 20, 20}});
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const double x = 0.1 + 0.14 * i, z = 0.1 + 0.14 * j, w = 0.06, top = 0.08;
      faces.push_back({rectangle(1, top, z, z + w, x, x + w), grey, {}});  // y = top, facing up
      faces.push_back({rectangle(0, x, 0, top, z, z + w, true), grey, {}});
      faces.push_back({rectangle(0, x + w, 0, top, z, z + w), grey, {}});
      faces.push_back({rectangle(2, z, x, x + w, 0, top, true), grey, {}});
      faces.push_back({rectangle(2, z + w, x, x + w, 0, top), grey, {}});
    }
  return make_scene(faces, true);
}

TempDir::TempDir() {
  std::random_device seed;
  path_ = fs::temp_directory_path() / ("hrad-test-" + std::to_string(::getpid()) + "-" + std::to_string(seed()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ignored);
  fs::remove_all(path_, ignored);
}

fs::path TempDir::write(const std::string& name, const std::string& text) const {
  fs::path p = path_ / name;
  std::ofstream(p) << text;
  return p;
}

namespace {
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

RunResult run_hrad(const std::vector<std::string>& args) {
  TempDir dir;
  std::string command = quote(HRAD_EXECUTABLE);
  for (const auto& a : args) command.append(" ").append(quote(a));
  command.append(" >").append(quote((dir.path() / "out").string()));
  command.append(" 2>").append(quote((dir.path() / "err").string())).append(" </dev/null");
  int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir.path() / "out");
  r.err = slurp(dir.path() / "err");
  return r;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace hrad::test
