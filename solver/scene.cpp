#include "scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "contacts.h"

namespace hrad {

namespace {

std::string located(const std::string& origin, const std::string& message) {
  return origin.empty() ? message : origin + ": " + message;
}

bool valid_reflectance(double rho) { return rho >= 0 && rho < 1; }  // false for NaN too
bool valid_emission(double e) { return e >= 0 && std::isfinite(e); }

void check_material(const Material& m) {
  const Rgb& rho = m.reflectance;
  if (!valid_reflectance(rho.r) || !valid_reflectance(rho.g) || !valid_reflectance(rho.b)) {
    std::ostringstream s;
    s << "material '" << m.name << "': reflectance (" << rho.r << ", " << rho.g << ", " << rho.b
      << ") must be in [0, 1) per channel (rho >= 1 creates energy)";
    throw SceneError(located(m.origin, s.str()));
  }
  const Rgb& e = m.emission;
  if (!valid_emission(e.r) || !valid_emission(e.g) || !valid_emission(e.b))
    throw SceneError(located(m.origin, "material '" + m.name + "': emission must be finite and >= 0"));
}

// Why no patch could be made of a polygon (one that crosses itself, or whose coordinates are out
// of range, is an error before this): it is (nearly) a line or a point, or so is every triangle
// of it.
std::string why_dropped(const std::vector<Vec3>& v) {
  const double a = length(newell_normal(v)) / 2;
  if (v.size() > 3 && a > 0 && triangulate(v, newell_normal(v)).empty()) return "no triangle of it has an area";
  return "zero area";
}

// Appends the patches of one face: planar convex triangles and quads as they are, others split.
void add_face(const InputFace& face, int index, const SceneBuildOptions& options, Scene& scene) {
  const auto& v = face.vertices;
  auto add = [&](const Polygon& shape) {
    double a = area(shape);
    double extent = 0;
    for (const Vec3& p : shape.vertices()) extent = std::fmax(extent, length(p - shape.vertex[0]));
    if (!(a > 1e-12 * extent * extent)) return false;  // zero area, or a point
    Patch patch{make_surface(shape, static_cast<int>(scene.patches.size()))};
    patch.material = face.material;
    patch.group = face.group;
    patch.face = index;
    scene.patches.push_back(patch);
    return true;
  };
  const size_t before = scene.patches.size();
  if (v.size() == 3) {
    add(make_triangle(v[0], v[1], v[2]));
  } else if (v.size() == 4 && planarity_deviation(v) <= options.planarity_tolerance && is_convex(v, newell_normal(v))) {
    add(make_quad(v[0], v[1], v[2], v[3]));
  } else if (v.size() == 4) {
    Vec3 n = newell_normal(v);
    if (!is_convex(v, n)) {
      for (auto t : triangulate(v, n)) add(make_triangle(v[t[0]], v[t[1]], v[t[2]]));
    } else if (length(v[2] - v[0]) <= length(v[3] - v[1])) {
      // Not planar: split along the shorter diagonal, where the two triangles fold least.
      add(make_triangle(v[0], v[1], v[2]));
      add(make_triangle(v[0], v[2], v[3]));
    } else {
      add(make_triangle(v[1], v[2], v[3]));
      add(make_triangle(v[1], v[3], v[0]));
    }
    if (scene.patches.size() > before) ++scene.split_quads;
  } else {
    for (auto t : triangulate(v, newell_normal(v))) add(make_triangle(v[t[0]], v[t[1]], v[t[2]]));
    if (scene.patches.size() > before) ++scene.triangulated_polygons;
  }
  if (scene.patches.size() == before && scene.dropped_faces++ < static_cast<int>(max_dropped_listed))
    scene.dropped.push_back(located(face.origin, why_dropped(v)));
  if (!face.two_sided || scene.patches.size() == before) return;
  ++scene.two_sided_faces;
  const size_t front_end = scene.patches.size();
  for (size_t i = before; i < front_end; ++i) {
    Patch back = scene.patches[i];
    Polygon reversed = back.shape;
    std::reverse(reversed.vertex.begin() + 1, reversed.vertex.begin() + reversed.count);
    static_cast<Surface&>(back) = make_surface(reversed, static_cast<int>(scene.patches.size()));
    back.twin = static_cast<int>(i);
    scene.patches[i].twin = back.patch;
    scene.patches.push_back(back);
  }
}

// The totals that follow from the patches.
void add_up(Scene& scene) {
  scene.total_area = 0;
  scene.emitted_power = {};
  scene.emitter_count = 0;
  scene.bounds = {};
  for (const Patch& p : scene.patches) {
    scene.total_area += p.area;
    const Rgb& e = scene.material(p).emission;
    scene.emitted_power += e * p.area;
    if (!is_black(e)) ++scene.emitter_count;
    for (const Vec3& q : p.shape.vertices()) scene.bounds.extend(q);
  }
}

}  // namespace

std::string describe(const ContactReport& c) {
  if (!c.looked_for) return "not looked for (--no-contacts)";
  std::ostringstream s;
  s.precision(6);
  s << c.cut_patches << " patches cut into " << c.pieces << " pieces where other geometry is within " << c.tolerance
    << " of them; " << c.hidden << " pieces no light reaches, not modelled (area " << c.hidden_area << ")";
  return s.str();
}

Scene build_scene(SceneInput input, const SceneBuildOptions& options) {
  Scene scene;
  scene.materials = std::move(input.materials);
  scene.groups = std::move(input.groups);
  scene.views = std::move(input.views);
  scene.unmodelled = std::move(input.unmodelled);
  if (scene.groups.empty()) scene.groups.push_back("default");
  for (const Material& m : scene.materials) check_material(m);

  scene.input_faces = static_cast<int>(input.faces.size());
  for (size_t index = 0; index < input.faces.size(); ++index) {
    const InputFace& face = input.faces[index];
    if (face.vertices.size() < 3) throw SceneError(located(face.origin, "face with fewer than 3 vertices"));
    if (face.vertices.size() > max_face_vertices)
      throw SceneError(located(face.origin, "face has " + std::to_string(face.vertices.size()) +
                                                " vertices, more than " + std::to_string(max_face_vertices) +
                                                " (split it into smaller faces)"));
    for (const Vec3& p : face.vertices) {
      if (!is_finite(p)) throw SceneError(located(face.origin, "face has a NaN or infinite coordinate"));
      const double largest = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
      if (largest > max_coordinate) {
        std::ostringstream s;
        s << "face has a coordinate of " << largest << ", beyond " << max_coordinate
          << " (lengths to the fourth power would overflow)";
        throw SceneError(located(face.origin, s.str()));
      }
    }
    if (face.vertices.size() > 3) {
      const auto [i, j] = crossing_edges(face.vertices, newell_normal(face.vertices));
      if (i >= 0)
        throw SceneError(located(face.origin, "face crosses itself: its edges " + std::to_string(i + 1) + " and " +
                                                  std::to_string(j + 1) + " cross"));
    }
    if (face.material < 0 || static_cast<size_t>(face.material) >= scene.materials.size())
      throw SceneError(located(face.origin, "face refers to an undefined material"));
    if (face.group < 0 || static_cast<size_t>(face.group) >= scene.groups.size())
      throw SceneError(located(face.origin, "face refers to an undefined group"));
    add_face(face, static_cast<int>(index), options, scene);
  }

  if (scene.patches.empty())
    throw SceneError(located(input.name, "scene has no faces of non-zero area (" + scene.dropped.front() + ")"));
  add_up(scene);
  // Before the contacts, which take the longest and never hide an emitter.
  if (options.require_emitter && scene.emitter_count == 0)
    throw SceneError(located(input.name, "scene has no emitter (no face has a material with Ke > 0)"));
  if (options.contacts.cut) {
    cut_at_contacts(scene, options.contacts);
    add_up(scene);
  }
  return scene;
}

std::string describe(const Scene& scene) {
  std::ostringstream s;
  s.precision(9);
  const Box& b = scene.bounds;
  s << "faces           " << scene.input_faces << "\n"
    << "patches         " << scene.patches.size() << " (" << scene.split_quads << " quads split into triangles, "
    << scene.triangulated_polygons << " polygons triangulated)\n"
    << "dropped faces   " << scene.dropped_faces << " (zero area)\n"
    << "two-sided faces " << scene.two_sided_faces << " (a patch for each side)\n"
    << "contacts        " << describe(scene.contacts) << "\n"
    << "emitters        " << scene.emitter_count << "\n"
    << "materials       " << scene.materials.size() << "\n"
    << "total area A_T  " << scene.total_area << "\n"
    << "emitted power   " << scene.emitted_power.r << " " << scene.emitted_power.g << " " << scene.emitted_power.b
    << "\n"
    << "bounding box    (" << b.lower.x << ", " << b.lower.y << ", " << b.lower.z << ") - (" << b.upper.x << ", "
    << b.upper.y << ", " << b.upper.z << ")\n";
  for (const Camera& v : scene.views)
    if (!v.name.empty()) s << "view            " << v.name << "\n";
  for (const Unmodelled& u : scene.unmodelled)
    s << "not modelled    " << u.what << ": " << u.count << " (first at " << u.first << ")\n";
  return s.str();
}

namespace {

// The scene's patches as input faces again, each quad cut n x n (n a power of two).
SceneInput patches_as_input(const Scene& scene, int n) {
  SceneInput input;
  input.materials = scene.materials;
  input.groups = scene.groups;
  input.views = scene.views;
  input.unmodelled = scene.unmodelled;
  for (const Patch& p : scene.patches) {
    if (p.twin >= 0 && p.twin < p.patch) continue;  // made again from its front
    std::vector<Polygon> pieces{p.shape};
    for (int k = 1; p.shape.count == 4 && k < n; k *= 2) {
      std::vector<Polygon> finer;
      for (const Polygon& piece : pieces)
        for (const Polygon& child : subdivide(piece)) finer.push_back(child);
      pieces = std::move(finer);
    }
    for (const Polygon& piece : pieces) {
      InputFace face;
      face.vertices.assign(piece.vertices().begin(), piece.vertices().end());
      face.material = p.material;
      face.group = p.group;
      face.two_sided = p.twin >= 0;
      input.faces.push_back(std::move(face));
    }
  }
  return input;
}

Scene rebuilt(SceneInput input) {
  SceneBuildOptions options;
  options.planarity_tolerance = 1;  // the pieces of a patch are as planar as the patch
  return build_scene(std::move(input), options);
}

}  // namespace

Scene cut_quads(const Scene& scene, int n) { return rebuilt(patches_as_input(scene, n)); }

Scene with_boxes_on_floor(const Scene& scene, int count) {
  const double tolerance = 1e-6 * scene.bounds.diagonal();
  std::vector<const Patch*> floor;
  Box extent;
  for (const Patch& p : scene.patches)
    if (p.normal.y > 0.999 && p.centroid.y < scene.bounds.lower.y + tolerance) {
      floor.push_back(&p);
      for (const Vec3& v : p.shape.vertices()) extent.extend(v);
    }
  if (floor.empty()) throw SceneError("no floor to stand boxes on: no patch faces up at the scene's lowest height");
  auto on_floor = [&](const Vec3& x) {
    for (const Patch* p : floor)
      if (distance(x, *p) < tolerance) return true;
    return false;
  };
  std::vector<Box> patch_bounds(scene.patches.size());
  for (size_t k = 0; k < scene.patches.size(); ++k)
    for (const Vec3& v : scene.patches[k].shape.vertices()) patch_bounds[k].extend(v);
  SceneInput input = patches_as_input(scene, 1);
  const int material = floor.front()->material;
  const double y = extent.lower.y;
  // The coarsest grid with room for them; each box a third of its cell wide and as high.
  const int fewest = static_cast<int>(std::ceil(std::sqrt(count)));
  for (int cells = fewest; cells <= 2 * fewest; ++cells) {
    const double dx = (extent.upper.x - extent.lower.x) / cells, dz = (extent.upper.z - extent.lower.z) / cells;
    const double w = std::min(dx, dz) / 3;
    std::vector<InputFace> boxes;
    for (int i = 0; i < cells && static_cast<int>(boxes.size()) < 5 * count; ++i)
      for (int j = 0; j < cells && static_cast<int>(boxes.size()) < 5 * count; ++j) {
        const double x0 = extent.lower.x + (i + 0.5) * dx - w / 2, z0 = extent.lower.z + (j + 0.5) * dz - w / 2;
        const double x1 = x0 + w, z1 = z0 + w, y1 = y + w;
        if (!on_floor({x0, y, z0}) || !on_floor({x1, y, z0}) || !on_floor({x1, y, z1}) || !on_floor({x0, y, z1}))
          continue;
        const Box room{{x0 - w, y + tolerance, z0 - w}, {x1 + w, y1 + w, z1 + w}};  // clear by a box width
        if (std::any_of(patch_bounds.begin(), patch_bounds.end(), [&](const Box& b) { return room.overlaps(b); }))
          continue;
        // Counter-clockwise seen from outside: up, +x, -x, +z, -z.
        const std::vector<std::array<Vec3, 4>> faces{{{{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}}},
                                                     {{{x1, y, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y, z1}}},
                                                     {{{x0, y, z0}, {x0, y, z1}, {x0, y1, z1}, {x0, y1, z0}}},
                                                     {{{x0, y, z1}, {x1, y, z1}, {x1, y1, z1}, {x0, y1, z1}}},
                                                     {{{x0, y, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y, z0}}}};
        for (const auto& quad : faces) {
          InputFace face;
          face.vertices.assign(quad.begin(), quad.end());
          face.material = material;
          face.group = static_cast<int>(input.groups.size());
          face.origin = "box on the floor";
          boxes.push_back(std::move(face));
        }
      }
    if (static_cast<int>(boxes.size()) < 5 * count) continue;
    input.groups.push_back("boxes");
    input.faces.insert(input.faces.end(), boxes.begin(), boxes.end());
    return rebuilt(std::move(input));
  }
  throw SceneError("no room on the floor for " + std::to_string(count) + " boxes");
}

}  // namespace hrad
