#include <gtest/gtest.h>

#include "io/scene_reader.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::rectangle;

const ContactOptions no_contacts{.cut = false};

double power_lost(const Scene& scene, int leaves) {
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "tp";
  o.target_elements = leaves;
  const Solution s = solve(scene, caster, o);
  return 1 - s.stats.absorbed.g / s.stats.emitted.g;
}

// Whether p lies inside the convex polygon (its corners counter-clockwise about normal).
bool inside(const Vec3& p, const Polygon& polygon, const Vec3& normal) {
  const auto v = polygon.vertices();
  for (size_t k = 0; k < v.size(); ++k)
    if (dot(cross(v[(k + 1) % v.size()] - v[k], p - v[k]), normal) <= 0) return false;
  return true;
}

TEST(Contacts, TheCornellBoxLosesTheBlocksFootprintsAndTheCeilingAboveTheLight) {
  SceneBuildOptions whole_options;
  whole_options.contacts = no_contacts;
  const Scene whole = read_scene("cornell_box", whole_options);
  const Scene cut = read_scene("cornell_box");
  // The blocks are upright prisms: their footprints are their tops, dropped to the floor.
  std::vector<Polygon> footprints;
  double hidden = 130 * 105;  // the light
  for (const Patch& p : whole.patches)
    if (whole.groups[p.group].find("block") != std::string::npos && p.normal.y > 0.999) {
      Polygon f = p.shape;
      for (Vec3& v : f.vertex) v.y = 0;
      footprints.push_back(f);
      hidden += p.area;
    }
  ASSERT_EQ(footprints.size(), 2u);
  EXPECT_EQ(cut.contacts.cut_patches, 2);  // the floor and the ceiling
  EXPECT_NEAR(cut.contacts.hidden_area, hidden, 1e-6 * hidden);
  EXPECT_NEAR(cut.total_area, whole.total_area - hidden, 1e-6 * hidden);
  // No floor piece reaches under a block: none of its points (pulled 1% in) is in a footprint.
  int floor_pieces = 0;
  for (const Patch& p : cut.patches) {
    if (cut.groups[p.group] != "floor") continue;
    ++floor_pieces;
    for (const Vec3& v : p.shape.vertices())
      for (const Polygon& f : footprints) EXPECT_FALSE(inside(v + (p.centroid - v) * 0.01, f, {0, 1, 0}));
  }
  EXPECT_GT(floor_pieces, 4);
  // What nothing touches is kept exactly as it was.
  int kept = 0;
  for (const Patch& p : whole.patches) {
    const std::string& group = whole.groups[p.group];
    if (group == "floor" || group == "ceiling") continue;
    for (const Patch& q : cut.patches) {
      bool same = q.face == p.face && q.shape.count == p.shape.count;
      for (int k = 0; k < p.shape.count && same; ++k) same = length(q.shape.vertex[k] - p.shape.vertex[k]) == 0;
      kept += same;
    }
  }
  EXPECT_EQ(kept, static_cast<int>(whole.patches.size()) - 2);
}

// A closed room 1 wide whose light hangs 1 mm under the ceiling.
std::vector<test::TestFace> room_with_hanging_light() {
  std::vector<test::TestFace> faces;
  for (const Polygon& wall : test::cube_faces(1)) faces.push_back({wall, {0.5, 0.5, 0.5}, {}});
  faces.push_back({rectangle(1, 0.999, 0.4, 0.6, 0.4, 0.6, true), {}, {10, 10, 10}});
  return faces;
}

TEST(Contacts, TheCeilingAboveAHangingLightIsNotModelledAndNoPowerLeaksThere) {
  const Scene cut = test::make_scene(room_with_hanging_light(), true);
  EXPECT_EQ(cut.contacts.cut_patches, 1);
  EXPECT_EQ(cut.contacts.hidden, 1);
  EXPECT_NEAR(cut.contacts.hidden_area, 0.04, 1e-12);
  // An element straddling the light's outline pushed the light it gathered on its visible part
  // out of its hidden part, into the light's back: measured 1.1% lost at 1,000 leaves (0.27%
  // since the row corrections take each leaf's own visibility and conserve per link), 0.015% cut.
  const Scene whole = test::make_scene(room_with_hanging_light(), true, no_contacts);
  const double lost_whole = power_lost(whole, 1000), lost_cut = power_lost(cut, 1000);
  EXPECT_GT(lost_whole, 0.002);
  EXPECT_LT(std::fabs(lost_cut), 0.001);
  EXPECT_LT(std::fabs(lost_cut), lost_whole / 5);
}

TEST(Contacts, AGapLitFromWithinIsKept) {
  // The light's top faces the ceiling 1 mm above it and emits into the gap: light reaches the
  // ceiling there, so nothing is left out, though the ceiling is still cut along the outline.
  SceneInput input;
  input.name = "two-sided light";
  input.materials = {{"grey", {0.5, 0.5, 0.5}, {}, ""}, {"light", {}, {10, 10, 10}, ""}};
  for (const test::TestFace& f : room_with_hanging_light()) {
    const auto v = f.shape.vertices();
    const bool light = !is_black(f.emission);
    input.faces.push_back({{v.begin(), v.end()}, light ? 1 : 0, 0, "f", light});
  }
  const Scene s = build_scene(input);
  EXPECT_EQ(s.contacts.hidden, 0);
  EXPECT_EQ(s.contacts.cut_patches, 1);
  EXPECT_EQ(s.emitter_count, 2);
  // The ceiling's piece over the light is covered by the light's face, and only that piece; the
  // light's two sides lie in the ceiling's slab, under the ceiling's face.
  const int light_face = 6;
  int over_light = 0, ceiling_pieces = 0;
  for (const Patch& p : s.patches) {
    if (p.face == light_face) {
      EXPECT_NE(p.covered_by, -1);
      EXPECT_EQ(s.patches[static_cast<size_t>(p.twin)].covered_by, p.covered_by);
      continue;
    }
    const bool ceiling = p.normal.y < -0.5;
    ceiling_pieces += ceiling;
    const bool above = std::fabs(p.centroid.x - 0.5) < 0.1 && std::fabs(p.centroid.z - 0.5) < 0.1;
    EXPECT_EQ(p.covered_by, ceiling && above ? light_face : -1) << "patch " << p.patch;
    over_light += p.covered_by == light_face;
  }
  EXPECT_EQ(over_light, 1);
  EXPECT_GT(ceiling_pieces, 4);
}

TEST(Contacts, ACarpetHidesTheFloorUnderItAndItsOwnUnderside) {
  SceneInput input;
  input.name = "carpet";
  input.materials = {{"grey", {0.5, 0.5, 0.5}, {}, ""}, {"light", {}, {5, 5, 5}, ""}};
  auto face = [&](const Polygon& p, int material, bool two_sided) {
    const auto v = p.vertices();
    input.faces.push_back({{v.begin(), v.end()}, material, 0, "f", two_sided});
  };
  face(rectangle(1, 0, 0, 2, 0, 2), 0, false);            // floor
  face(rectangle(1, 0.0005, 0.5, 1.5, 0.5, 1), 0, true);  // carpet, both sides, 0.5 mm up
  face(rectangle(1, 2, 0.5, 1.5, 0.5, 1.5, true), 1, false);
  const Scene s = build_scene(input);
  EXPECT_EQ(s.contacts.hidden, 2);                      // the floor under it, its underside
  EXPECT_NEAR(s.contacts.hidden_area, 2 * 0.5, 1e-12);  // 1 x 0.5 each
  int carpet_sides = 0;
  for (const Patch& p : s.patches) carpet_sides += p.face == 1;
  EXPECT_EQ(carpet_sides, 1);
  EXPECT_EQ(s.patches.back().twin, -1);
}

TEST(Contacts, ABoxThroughTheFloorIsCutWhereItCrossesIt) {
  // A closed box from y = -0.2 to 0.3 pushed through a floor: the floor inside it is hidden,
  // and each of its sides is cut at the floor.
  std::vector<test::TestFace> faces = {{rectangle(1, 0, -1, 2, -1, 2), {0.5, 0.5, 0.5}, {}},
                                       {rectangle(1, 3, -1, 2, -1, 2, true), {}, {1, 1, 1}}};
  const double lo = 0.25, hi = 0.75;
  faces.push_back({rectangle(1, 0.3, lo, hi, lo, hi), {0.5, 0.5, 0.5}, {}});         // top
  faces.push_back({rectangle(1, -0.2, lo, hi, lo, hi, true), {0.5, 0.5, 0.5}, {}});  // bottom
  faces.push_back({rectangle(0, hi, -0.2, 0.3, lo, hi), {0.5, 0.5, 0.5}, {}});       // +x side
  faces.push_back({rectangle(0, lo, -0.2, 0.3, lo, hi, true), {0.5, 0.5, 0.5}, {}});
  faces.push_back({rectangle(2, hi, lo, hi, -0.2, 0.3), {0.5, 0.5, 0.5}, {}});
  faces.push_back({rectangle(2, lo, lo, hi, -0.2, 0.3, true), {0.5, 0.5, 0.5}, {}});
  const Scene s = test::make_scene(faces, true);
  EXPECT_EQ(s.contacts.cut_patches, 5);  // the floor and the four sides
  EXPECT_EQ(s.contacts.hidden, 1);       // the floor inside the box
  EXPECT_NEAR(s.contacts.hidden_area, 0.25, 1e-12);
  int side_pieces = 0;
  for (const Patch& p : s.patches) {
    if (p.face < 4) continue;
    ++side_pieces;
    bool above = true, below = true;
    for (const Vec3& v : p.shape.vertices()) above &= v.y >= -1e-12, below &= v.y <= 1e-12;
    EXPECT_TRUE(above != below) << "a side piece straddles the floor";
  }
  EXPECT_EQ(side_pieces, 8);
}

}  // namespace
}  // namespace hrad
