#pragma once
// The scene model: planar convex patches with a diffuse material. Lengths are in scene units,
// areas in units^2, radiosity and emission in W/units^2, power in W.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "polygon.h"
#include "rgb.h"

namespace hrad {

struct Material {
  std::string name;
  Rgb reflectance;     // rho per channel, each in [0, 1)
  Rgb emission;        // emitted radiosity E = pi * L_e
  std::string origin;  // where it was defined ("file:line"), for error messages
};

// The normal of a patch is the side that emits and receives.
struct Patch : Surface {
  int material = 0;
  int group = 0;  // index into Scene::groups (OBJ object or group name)
  int twin = -1;  // a two-sided surface is two patches back to back, each its own radiosity
  int face = -1;  // the input face it was made of (a face may become several patches)
  // The input face lying on this patch within the contact tolerance (a light hung under a
  // ceiling, a carpet on a floor), or -1 (solver/contacts.h). Radiosity is discontinuous along
  // that face's outline, so a piece it covers is never smoothed with the uncovered pieces
  // around it; where the face emits into the gap, the covered piece is modelled and far brighter.
  int covered_by = -1;
};

struct Camera {
  Vec3 eye;
  Vec3 direction{0, 0, 1};
  Vec3 up{0, 1, 0};
  double vertical_fov_degrees = 40;
  std::string name;  // a named view ("overview", "chair"); empty for a scene's one camera
};

// A polygon as read from a file, before it becomes patches.
struct InputFace {
  std::vector<Vec3> vertices;  // counter-clockwise seen from the side it faces
  int material = 0;
  int group = 0;
  std::string origin;
  bool two_sided = false;  // becomes two patches, one facing each way
};

// Input that the solver does not model, or had to change, counted so that none of it vanishes
// silently.
struct Unmodelled {
  std::string what;  // "rs (specular reflection)"
  int count = 0;
  std::string first;  // where it first appeared, "file:line"
};

struct SceneInput {
  std::string name;  // prefixes errors about the scene as a whole
  std::vector<InputFace> faces;
  std::vector<Material> materials;
  std::vector<std::string> groups;
  std::vector<Camera> views;  // the first is the standard camera
  std::vector<Unmodelled> unmodelled;
};

// Where other geometry touches or nearly touches a patch (a block standing on the floor, a light
// hung just under the ceiling), radiosity is discontinuous and part of the patch may be out of
// every light's reach. solver/contacts.h cuts patches along those outlines.
struct ContactOptions {
  bool cut = true;
  double tolerance = -1;  // scene units: gaps up to this wide are contacts; negative: 1e-3 of the diagonal
};

struct ContactReport {
  bool looked_for = false;
  double tolerance = 0;  // as used, in scene units
  int cut_patches = 0;   // patches cut along contact outlines
  int pieces = 0;        // the pieces they became, hidden ones included
  int hidden = 0;        // pieces (or whole patches) no light can reach: not modelled
  double hidden_area = 0;
};

// What the scene builder accepts of a face, beyond finite coordinates and 3 vertices: faces of
// more vertices are triangulated by ear clipping, whose cost grows with the cube of their count
// at worst; coordinates beyond max_coordinate would overflow the fourth powers of lengths in
// form factors. Faces beyond either are errors, as are faces that cross themselves.
inline constexpr std::size_t max_face_vertices = 1000;
inline constexpr double max_coordinate = 1e30;
inline constexpr std::size_t max_dropped_listed = 20;

struct SceneBuildOptions {
  // A quad whose vertices leave its mean plane by more than this fraction of its longest
  // diagonal is split into two triangles.
  double planarity_tolerance = 1e-3;
  bool require_emitter = true;
  ContactOptions contacts;
};

struct Scene {
  std::vector<Patch> patches;
  std::vector<Material> materials;
  std::vector<std::string> groups;
  std::vector<Camera> views;  // the first is the standard camera
  std::vector<Unmodelled> unmodelled;

  double total_area = 0;  // A_T
  Rgb emitted_power;      // sum of E * A
  Box bounds;
  int emitter_count = 0;  // patches with non-zero emission

  int input_faces = 0;
  int dropped_faces = 0;             // zero area, or no part of them could be made
  std::vector<std::string> dropped;  // "origin: why" of the first max_dropped_listed of them
  int split_quads = 0;               // not planar within tolerance, or not convex
  int triangulated_polygons = 0;     // more than four vertices
  int two_sided_faces = 0;           // each made twice, once facing each way
  ContactReport contacts;
  std::vector<Patch> left_out;  // the pieces contacts left out (no light reaches them), to show where

  const Material& material(const Patch& p) const { return materials[static_cast<size_t>(p.material)]; }
  std::optional<Camera> camera() const { return views.empty() ? std::nullopt : std::optional(views.front()); }
};

// Thrown for input the solver cannot model; the message names the origin of the offending face
// or material.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Scene build_scene(SceneInput input, const SceneBuildOptions& options = {});

// The same scene with every quad patch cut into n x n (n a power of two) by regular
// subdivision; triangles stay whole. The answer is the same; only the input grows.
Scene cut_quads(const Scene& scene, int n);

// The same scene with `count` small boxes standing on its floor (the patches that face up at its
// lowest height), of its floor's material: a grid over the floor, a box in the middle of each
// cell whose footprint lies on the floor and clear of other geometry, the first `count` of them
// in row order. Throws SceneError where the floor has no room for them.
Scene with_boxes_on_floor(const Scene& scene, int count);

// One line per fact, as `hrad info` prints it.
std::string describe(const Scene& scene);
std::string describe(const ContactReport& contacts);  // one line

}  // namespace hrad
