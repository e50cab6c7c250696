#include <gtest/gtest.h>

#include <numbers>

#include "io/scene_reader.h"
#include "tests/support.h"

namespace hrad {
namespace {

TEST(CornellBox, FacesPatchesAndEmittedPower) {
  SceneBuildOptions whole;
  whole.contacts.cut = false;
  Scene scene = read_scene("cornell_box", whole);
  EXPECT_EQ(scene.input_faces, 16);
  // The left wall is 3 mm out of plane over 559 mm (0.4% of its diagonal, above the 0.1%
  // tolerance), so it becomes two triangles: 17 patches.
  EXPECT_EQ(scene.split_quads, 1);
  EXPECT_EQ(scene.patches.size(), 17u);
  EXPECT_EQ(scene.emitter_count, 1);
  const double light_area = 130 * 105;
  const double pi = std::numbers::pi;
  EXPECT_NEAR(scene.emitted_power.r, pi * 17 * light_area, 1e-6);
  EXPECT_NEAR(scene.emitted_power.g, pi * 12 * light_area, 1e-6);
  EXPECT_NEAR(scene.emitted_power.b, pi * 4 * light_area, 1e-6);
  EXPECT_EQ(scene.dropped_faces, 0);
  ASSERT_TRUE(scene.camera().has_value());
  EXPECT_DOUBLE_EQ(scene.camera()->eye.z, -800);
  EXPECT_DOUBLE_EQ(scene.camera()->vertical_fov_degrees, 39.3);
  EXPECT_DOUBLE_EQ(scene.bounds.upper.y, 548.8);
}

TEST(CornellBox, NormalsFaceIntoTheRoomOrOutOfTheBlocks) {
  Scene scene = read_scene("cornell_box");
  const Vec3 room_centre{278, 274.4, 279.6};
  for (const Patch& p : scene.patches) {
    const std::string& group = scene.groups[p.group];
    Vec3 centre = room_centre;
    double sign = 1;  // room faces point towards the room's centre
    if (group == "short_block") centre = {186, 82.5, 168.5}, sign = -1;
    if (group == "tall_block") centre = {368.5, 165, 351.5}, sign = -1;
    EXPECT_GT(sign * dot(p.normal, centre - p.centroid), 0) << group;
    if (group == "light") {
      EXPECT_DOUBLE_EQ(p.normal.y, -1);
    }
  }
}

TEST(CornellBox, FurnishedWithBoxesOnItsFloor) {
  // Issue 14's furnished box: 300 small boxes of the floor's material, each standing on the
  // floor, its faces turned out of it, clear of the blocks and the walls.
  const Scene box = test::cornell_box();
  const Scene furnished = with_boxes_on_floor(box, 300);
  const int before = static_cast<int>(box.patches.size());
  EXPECT_EQ(furnished.input_faces, before + 5 * 300);
  EXPECT_EQ(furnished.emitted_power.g, box.emitted_power.g);
  std::vector<Vec3> top(300);
  std::vector<Box> bounds(300);  // each box's
  int faces = 0;
  for (const Patch& p : furnished.patches)
    if (p.face >= before && (p.face - before) % 5 == 0) top[(p.face - before) / 5] = p.centroid;
  for (const Patch& p : furnished.patches) {
    if (p.face < before) continue;
    ++faces;
    EXPECT_EQ(p.material, box.patches[0].material);
    const Vec3& t = top[(p.face - before) / 5];
    const Vec3 centre{t.x, t.y / 2, t.z};
    EXPECT_GT(dot(p.normal, p.centroid - centre), 0) << "face " << p.face;
    for (const Vec3& v : p.shape.vertices()) bounds[(p.face - before) / 5].extend(v);
  }
  EXPECT_GE(faces, 5 * 300);
  // Each box, as high as it is wide, clear of every other patch but the floor by its width.
  for (size_t k = 0; k < bounds.size(); ++k) {
    const Box& b = bounds[k];
    const double w = b.upper.y - b.lower.y;
    EXPECT_GE(b.lower.y, 0);
    EXPECT_NEAR(b.upper.x - b.lower.x, w, 1e-9 * w);
    EXPECT_NEAR(b.upper.z - b.lower.z, w, 1e-9 * w);
    const Box room{{b.lower.x - w, b.lower.y + 1e-3 * w, b.lower.z - w}, {b.upper.x + w, b.upper.y + w, b.upper.z + w}};
    for (const Patch& q : box.patches) {
      if (q.normal.y > 0.999 && q.centroid.y < 1) continue;  // the floor
      Box other;
      for (const Vec3& v : q.shape.vertices()) other.extend(v);
      EXPECT_FALSE(room.overlaps(other)) << "box " << k << " against patch " << q.patch;
    }
  }
  // A light facing down has no floor to stand boxes on.
  const Scene light = test::make_scene({{test::rectangle(1, 1, 0, 1, 0, 1, true), {}, {1, 1, 1}}}, true);
  EXPECT_THROW(with_boxes_on_floor(light, 1), SceneError);
}

TEST(SceneBuild, KeepsPlanarConvexQuadsAndSplitsTheRest) {
  SceneInput input;
  input.materials.push_back({"lamp", {0.5, 0.5, 0.5}, {1, 1, 1}, ""});
  auto face = [&](std::vector<Vec3> v) { input.faces.push_back({std::move(v), 0, 0, "f"}); };
  face({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});              // planar convex quad
  face({{0, 0, 0}, {1, 0, 0}, {1, 1, 0.2}, {0, 1, 0}});            // bent: two triangles
  face({{0, 0, 0}, {2, 0, 0}, {0.5, 0.5, 0}, {0, 2, 0}});          // dart: two triangles
  face({{0, 0, 0}, {2, 0, 0}, {3, 1, 0}, {1, 2, 0}, {-1, 1, 0}});  // pentagon: three
  face({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});                         // zero area: dropped
  SceneBuildOptions options;
  options.contacts.cut = false;  // they overlap in one plane
  Scene scene = build_scene(input, options);
  EXPECT_EQ(scene.patches.size(), 1u + 2 + 2 + 3);
  EXPECT_EQ(scene.patches[0].shape.count, 4);
  EXPECT_EQ(scene.split_quads, 2);
  EXPECT_EQ(scene.triangulated_polygons, 1);
  EXPECT_EQ(scene.dropped_faces, 1);
  EXPECT_EQ(scene.input_faces, 5);
}

TEST(SceneBuild, RejectsWhatCannotBeModelled) {
  auto build = [](Rgb rho, Rgb emission, Vec3 corner = {1, 1, 0}) {
    SceneInput input;
    input.name = "s.obj";
    input.materials.push_back({"m", rho, emission, "s.mtl:3"});
    input.faces.push_back({{{0, 0, 0}, {1, 0, 0}, corner}, 0, 0, "s.obj:7"});
    return build_scene(input);
  };
  EXPECT_NO_THROW(build({0.5, 0.5, 0.5}, {1, 0, 0}));
  EXPECT_THROW(build({1.0, 0.5, 0.5}, {1, 0, 0}), SceneError);
  EXPECT_THROW(build({0.5, -0.1, 0.5}, {1, 0, 0}), SceneError);
  EXPECT_THROW(build({0.5, 0.5, NAN}, {1, 0, 0}), SceneError);
  EXPECT_THROW(build({0.5, 0.5, 0.5}, {-1, 0, 0}), SceneError);
  EXPECT_THROW(build({0.5, 0.5, 0.5}, {1, 0, 0}, {NAN, 1, 0}), SceneError);
  try {
    build({0.5, 0.5, 0.5}, {0, 0, 0});
    FAIL() << "a scene without emitter was accepted";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "s.obj: scene has no emitter (no face has a material with Ke > 0)");
  }
}

}  // namespace
}  // namespace hrad
