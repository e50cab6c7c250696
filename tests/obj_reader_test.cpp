// The OBJ/MTL reader in-process: what it accepts. What it rejects is tested through the hrad
// executable in cli_test.cpp, message and exit code.

#include "io/obj_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <sstream>

#include "io/scene_reader.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::message_of;
MtlOpener mtl_from(const std::string& text) {
  return [text](const std::string& name) { return MtlSource{std::make_unique<std::istringstream>(text), name}; };
}

TEST(ObjReader, GroupsMaterialsRelativeAndForwardIndices) {
  std::istringstream obj(
      "mtllib lib.mtl\n"
      "o lamp\nusemtl glow\n"
      "f 1/1/1 2//2 3\n"  // refers to vertices defined below
      "v 0 0 0\nv 1 0 0\nv 1 1 0\n"
      "g floor part\nusemtl grey\n"
      "v 0 0 -1\nv 1 0 -1\nv 1 1 -1\n"
      "f -3 -2 -1\n"  // relative: the last three vertices
      "vn 0 0 1 # ignored\n");
  SceneInput in = read_obj(obj, "t.obj", mtl_from("newmtl glow\nKd 0.1\nKe 1 2 3\nnewmtl grey\nKd 0.2 0.3 0.4\n"));
  ASSERT_EQ(in.faces.size(), 2u);
  EXPECT_EQ(in.faces[0].vertices[1].x, 1);
  EXPECT_EQ(in.faces[1].vertices[0].z, -1);
  EXPECT_EQ(in.groups[in.faces[0].group], "lamp");
  EXPECT_EQ(in.groups[in.faces[1].group], "floor part");
  const Material& glow = in.materials[in.faces[0].material];
  EXPECT_EQ(glow.reflectance.g, 0.1);  // one Kd value means grey
  EXPECT_NEAR(glow.emission.b, 3 * 3.14159265358979, 1e-12);
  EXPECT_EQ(in.materials[in.faces[1].material].reflectance.b, 0.4);
  EXPECT_EQ(in.faces[1].origin, "t.obj:13");
}

TEST(ObjReader, FacesWithoutMaterialGetAGreyDefault) {
  std::istringstream obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  SceneInput in = read_obj(obj, "t.obj", mtl_from(""));
  ASSERT_EQ(in.materials.size(), 1u);
  EXPECT_EQ(in.materials[0].reflectance.r, 0.5);
}

TEST(MeshReader, ReadsPlyGeometryThroughOpenMesh) {
  test::TempDir dir;
  auto ply = dir.write("quad.ply",
                       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 0\n2 0 0\n2 1 0\n0 1 0\n4 0 1 2 3\n");
  SceneBuildOptions geometry_only;
  geometry_only.require_emitter = false;
  Scene scene = read_scene(ply.string(), geometry_only);
  ASSERT_EQ(scene.patches.size(), 1u);
  EXPECT_DOUBLE_EQ(scene.patches[0].area, 2);
  EXPECT_DOUBLE_EQ(scene.patches[0].normal.z, 1);
  // PLY carries no emission, so as a scene on its own it has no light.
  EXPECT_THROW(read_scene(ply.string()), SceneError);
}

TEST(CameraReader, ParsesAndRejects) {
  std::istringstream good("eye 1 2 3\n# comment\nfov 30\n");
  Camera c = read_camera(good, "c");
  EXPECT_EQ(c.eye.y, 2);
  EXPECT_EQ(c.vertical_fov_degrees, 30);
  std::istringstream bad("eye 1 2\n");
  EXPECT_THROW(read_camera(bad, "c"), std::runtime_error);
  std::istringstream unknown("eye 1 2 3\nzoom 2\n");
  EXPECT_THROW(read_camera(unknown, "c"), std::runtime_error);
}

TEST(CameraReader, NamedViewsForASceneKeptElsewhere) {
  std::istringstream in("scene-sha256 abc123\nview wide\neye 0 0 0\nfov 60\nview close\neye 1 1 1\n");
  const ViewsFile f = read_views(in, "v.camera");
  EXPECT_EQ(f.scene_sha256, "abc123");
  ASSERT_EQ(f.views.size(), 2u);
  EXPECT_EQ(f.views[0].name, "wide");
  EXPECT_EQ(f.views[0].vertical_fov_degrees, 60);
  EXPECT_EQ(f.views[1].name, "close");
  EXPECT_EQ(f.views[1].eye.z, 1);
  EXPECT_EQ(f.views[1].vertical_fov_degrees, 40);  // the default, not the previous view's
  std::istringstream twice("view a\neye 0 0 0\nview a\neye 1 1 1\n");
  EXPECT_THAT(message_of([&] { read_views(twice, "v.camera"); }), testing::HasSubstr("v.camera:3: view 'a' twice"));
  std::istringstream no_eye("view a\nfov 30\n");
  EXPECT_THAT(message_of([&] { read_views(no_eye, "v.camera"); }),
              testing::HasSubstr("v.camera:1: view 'a' has no eye"));
}

}  // namespace
}  // namespace hrad
