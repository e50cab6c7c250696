#pragma once
// Helpers shared by the test suites: small scenes built in code, scratch directories, and
// running the hrad executable.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "solver/scene.h"
#include "solver/solution.h"

namespace hrad::test {

// An axis-aligned rectangle in the plane `axis = offset`, spanning [u0,u1] x [v0,v1] in the
// other two axes (in cyclic order), facing +axis (or -axis when flip).
Polygon rectangle(int axis, double offset, double u0, double u1, double v0, double v1, bool flip = false);

// A scene from polygons, each with its own reflectance and emission.
struct TestFace {
  Polygon shape;
  Rgb reflectance;
  Rgb emission;
};
Scene make_scene(const std::vector<TestFace>& faces, bool require_emitter = false, const ContactOptions& contacts = {});

// The embedded Cornell box.
Scene cornell_box();

// The six faces of the cube [0,size]^3, facing inwards.
std::vector<Polygon> cube_faces(double size);

// The same solve through clusters and without them (options.clustering is set for each).
struct BothWays {
  Solution with, without;
};
BothWays solve_with_and_without_clustering(const Scene& scene, SolveOptions options);

// The unit cube closed, grey, a 0.2 x 0.2 light under its ceiling and a 6 x 6 grid of small
// boxes on its floor: 186 patches, of which the boxes' faces, far from most others, are what
// clusters stand for.
Scene furnished_room();

// A fresh directory under the system's temporary directory, removed with the object.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};
// Runs the hrad executable with the given arguments (shell-quoted here).
RunResult run_hrad(const std::vector<std::string>& args);

// The message of what f throws, or "(no error)".
std::string message_of(const std::function<void()>& f);

}  // namespace hrad::test
