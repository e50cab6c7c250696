// The MGF reader against hand computations: contexts, transforms and arrays, includes, the
// tessellated primitives, colours, two-sided surfaces, what is counted as not modelled, and
// the errors. Then every MGF scene of ../shared loads.

#include "io/mgf_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "io/cie_color.h"
#include "io/input_error.h"
#include "io/scene_reader.h"
#include "solver/polygon.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::message_of;
using testing::HasSubstr;

// Files in memory, by the path the reader resolves.
MgfOpener files(std::map<std::string, std::string> texts) {
  return [texts](const std::string& path) {
    auto it = texts.find(path);
    return MgfSource{it == texts.end() ? nullptr : std::make_unique<std::istringstream>(it->second), path};
  };
}

SceneInput read(const std::string& text, int divisions = 4) {
  return read_mgf("t.mgf", files({{"t.mgf", text}}), {divisions});
}

Scene build(const std::string& text, int divisions = 4, bool cut_contacts = true) {
  SceneBuildOptions options;
  options.require_emitter = false;
  options.contacts.cut = cut_contacts;
  return build_scene(read(text, divisions), options);
}

double face_area(const InputFace& f) { return length(newell_normal(f.vertices)) / 2; }
Vec3 face_normal(const InputFace& f) { return normalize(newell_normal(f.vertices)); }
Vec3 face_centroid(const InputFace& f) {
  Vec3 c;
  for (const Vec3& v : f.vertices) c += v;
  return c / static_cast<double>(f.vertices.size());
}

const std::string unit_square = "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 1 1 0\nv d =\n\tp 0 1 0\n";

TEST(MgfReader, CountsAreaAndPowerByHand) {
  // A grey two-sided 1 x 2 wall and a one-sided emitting triangle of area 1/2 whose ed is
  // RenderPark's white efficacy: E = 1 W/m^2 in every channel.
  Scene s = build(
      "m wall =\n\trd 0.5\n"
      "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 1 2 0\nv d =\n\tp 0 2 0\n"
      "f a b c d\n"
      "m light =\n\tsides 1\n\ted 183.07\n"
      "v e =\n\tp 0 0 1\nv f =\n\tp 1 0 1\nv g =\n\tp 0 1 1\n"
      "f e g f\n");
  ASSERT_EQ(s.patches.size(), 3u);  // the wall twice, back to back; the light once
  EXPECT_EQ(s.two_sided_faces, 1);
  EXPECT_EQ(s.patches[0].twin, 1);
  EXPECT_EQ(s.patches[1].twin, 0);
  EXPECT_NEAR(dot(s.patches[0].normal, s.patches[1].normal), -1, 1e-12);
  EXPECT_EQ(s.patches[2].twin, -1);
  EXPECT_NEAR(s.total_area, 2 + 2 + 0.5, 1e-12);
  EXPECT_EQ(s.emitter_count, 1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.emitted_power[k], 0.5, 1e-12);
    EXPECT_NEAR(s.materials[0].reflectance[k], 0.5, 1e-12);  // neutral grey is r = g = b
  }
  EXPECT_NEAR(s.patches[2].normal.z, -1, 1e-12);  // e g f: the right-hand rule
  EXPECT_EQ(s.groups[s.patches[0].group], "t");   // outside any object: the file's name
}

TEST(MgfReader, PolygonWithAHoleByASeam) {
  // The office's wall with its window (RenderPark's office.mgf, lines 21-40): outer 60 x 35.5,
  // window 47 x 17, the seam along the window's lower edge.
  Scene s = build(
      "v v0 =\n\tp 30 15.5 30\nv v1 =\n\tp -30 15.5 30\nv v2 =\n\tp -30 51 30\nv v3 =\n\tp 30 51 30\n"
      "v v4 =\n\tp 30 26 30\nv v5 =\n\tp 23.5 26 30\nv v6 =\n\tp 23.5 43 30\nv v7 =\n\tp -23.5 43 30\n"
      "v v8 =\n\tp -23.5 26 30\n"
      "m wall =\n\tsides 1\n\trd 0.5\n"
      "f v0 v1 v2 v3 v4 v5 v6 v7 v8 v4\n");
  EXPECT_NEAR(s.total_area, 60 * 35.5 - 47 * 17, 1e-9);
  const Vec3 window_centre{0, 34.5, 30};
  for (const Patch& p : s.patches) {
    const auto& v = p.shape.vertex;
    auto side = [&](const Vec3& a, const Vec3& b) { return dot(cross(b - a, window_centre - a), p.normal); };
    const bool inside = side(v[0], v[1]) > 0 && side(v[1], v[2]) > 0 && side(v[2], v[0]) > 0;
    EXPECT_FALSE(inside) << "a triangle covers the window";
  }
}

TEST(MgfReader, NonConvexPolygon) {
  // An L of three unit squares.
  Scene s = build(
      "v a =\n\tp 0 0 0\nv b =\n\tp 2 0 0\nv c =\n\tp 2 1 0\nv d =\n\tp 1 1 0\nv e =\n\tp 1 2 0\n"
      "v f =\n\tp 0 2 0\nm\n\tsides 1\n\trd 0.1\nf a b c d e f\n");
  EXPECT_NEAR(s.total_area, 3, 1e-12);
  EXPECT_EQ(s.patches.size(), 4u);
}

TEST(MgfReader, TransformsComposeInMgfOrder) {
  // Each argument acts on the result of the ones before it; an enclosed xf acts first.
  SceneInput in = read("m\n\trd 0.5\n" + unit_square +
                       "xf -t 1 0 0\n"
                       "xf -s 2 -rz 90\n"
                       "f a b c d\n"  // b = (1,0,0) -> scaled (2,0,0) -> turned (0,2,0) -> moved (1,2,0)
                       "xf\nxf\n"
                       "f a b c d\n");
  ASSERT_EQ(in.faces.size(), 2u);
  const Vec3 b = in.faces[0].vertices[1];
  EXPECT_NEAR(b.x, 1, 1e-12);
  EXPECT_NEAR(b.y, 2, 1e-12);
  EXPECT_NEAR(face_area(in.faces[0]), 4, 1e-12);
  EXPECT_NEAR(in.faces[1].vertices[1].x, 1, 1e-12);  // after both ends, untransformed
  // The transform in effect when a vertex is used counts, not when it was defined (MGF 2.2.2).
  SceneInput ring = read("xf -t 5 0 0\nv v1 =\n\tp 0 10 0\n\tn 0 0 1\nxf -rx 180\nm\n\tsides 1\nring v1 0 2\nxf\nxf\n");
  Vec3 centre;
  for (const InputFace& f : ring.faces) centre += f.vertices[0];  // every triangle starts at the centre
  centre = centre / static_cast<double>(ring.faces.size());
  EXPECT_NEAR(centre.x, 5, 1e-9);
  EXPECT_NEAR(centre.y, -10, 1e-9);
  EXPECT_NEAR(face_normal(ring.faces[0]).z, -1, 1e-9);
}

TEST(MgfReader, MirrorKeepsSurfacesFacingOut) {
  // A face looking +x, mirrored about the y-z plane, looks -x: its vertex order is reversed.
  SceneInput in =
      read("v a =\n\tp 1 0 0\nv b =\n\tp 1 1 0\nv c =\n\tp 1 0 1\nm\n\tsides 1\nf a b c\nxf -mx\nf a b c\nxf\n");
  EXPECT_NEAR(face_normal(in.faces[0]).x, 1, 1e-12);
  EXPECT_NEAR(face_normal(in.faces[1]).x, -1, 1e-12);
  EXPECT_NEAR(in.faces[1].vertices[0].x, -1, 1e-12);
}

TEST(MgfReader, ArraysAndRepeats) {
  // The specification's example: 3 x 4 x 5 instances at unit spacing, then moved as a whole.
  SceneInput in = read(
      "m\n\tsides 1\n\trd 0.5\nv a =\n\tp 0 0 0\nv b =\n\tp 0.1 0 0\nv c =\n\tp 0 0.1 0\n"
      "xf -a 3 -t 1 0 0 -a 4 -t 0 1 0 -a 5 -t 0 0 1 -i 1 -t 15 30 45\nf a b c\nxf\n"
      "xf -i 3 -t 1 0 0\nf a b c\nxf\n");
  ASSERT_EQ(in.faces.size(), 61u);
  Box instances;
  for (size_t k = 0; k < 60; ++k) instances.extend(in.faces[k].vertices[0]);
  EXPECT_NEAR(instances.lower.x, 15, 1e-12);
  EXPECT_NEAR(instances.upper.x, 17, 1e-12);
  EXPECT_NEAR(instances.upper.y, 33, 1e-12);
  EXPECT_NEAR(instances.upper.z, 49, 1e-12);
  EXPECT_NEAR(in.faces[60].vertices[0].x, 3, 1e-12);  // -i 3: the step three times, once
}

TEST(MgfReader, ArraysAndIncludesThatMultiplyPastTheBudgetsStopAtTheirLine) {
  // Four nested arrays of 1,000 hold 10^12 faces; the budget stops them at 10,000, with the
  // line of the face that passed it.
  const std::string nested =
      "m\n\trd 0.5\nv a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\n"
      "xf -a 1000 -t 1 0 0\nxf -a 1000 -t 0 1 0\nxf -a 1000 -t 0 0 1\nxf -a 1000 -t 1 1 1\n"
      "f a b c\nxf\nxf\nxf\nxf\n";
  MgfOptions budget;
  budget.max_faces = 10000;
  EXPECT_THAT(message_of([&] {
                read_mgf("t.mgf", files({{"t.mgf", nested}}), budget);
              }),
              HasSubstr("t.mgf:13: the scene passes 10000 faces (arrays and includes multiply what they hold)"));
  // Arrays of nothing run their statements all the same.
  const std::string empty = "xf -a 1000 -t 1 0 0\nxf -a 1000 -t 0 1 0\nxf -a 1000 -t 0 0 1\no x\no\nxf\nxf\nxf\n";
  budget.max_statements = 100000;
  EXPECT_THAT(message_of([&] {
                read_mgf("t.mgf", files({{"t.mgf", empty}}), budget);
              }),
              HasSubstr("the arrays and includes run more than 100000 statements"));
}

TEST(MgfReader, IncludesRelativeToTheIncludingFileWithTransformsAndArrays) {
  SceneInput in =
      read_mgf("scenes/main.mgf",
               files({{"scenes/main.mgf", "m\n\tsides 1\n\trd 0.5\ni parts/shelf.mgf -t 0 0 10 -a 2 -t 0 0 1\n"},
                      {"scenes/parts/shelf.mgf", "o shelf\ni ../common/board.mgf\no\n"},
                      {"scenes/common/board.mgf", unit_square + "f a b c d\n"}}));
  ASSERT_EQ(in.faces.size(), 2u);
  EXPECT_NEAR(in.faces[0].vertices[0].z, 10, 1e-12);
  EXPECT_NEAR(in.faces[1].vertices[0].z, 11, 1e-12);
  EXPECT_EQ(in.groups[in.faces[0].group], "main/shelf");
  EXPECT_THAT(in.faces[0].origin, HasSubstr("scenes/common/board.mgf:9 (included from scenes/parts/shelf.mgf:2"));
}

TEST(MgfReader, ContextsCopyAndKeepWhatWasUsed) {
  SceneInput in = read(
      "c blue =\n\tcxy 0.25 0.25\n"
      "c\n"  // back to neutral grey: defining blue made it the current colour
      "m a =\n\tsides 1\n\trd 0.4\n"
      "m b = a\n\tc blue\n\trd 0.2\n"  // a copy, then changed: a stays grey 0.4
      "m a\n" +
      unit_square +
      "f a b c d\n"
      "m b\nf a b c d\n"
      "rd 0.1\nf a b c d\n");  // b changed after use: the earlier face keeps 0.2
  ASSERT_EQ(in.materials.size(), 3u);
  EXPECT_NEAR(photometric(in.materials[in.faces[0].material].reflectance), 0.4, 1e-9);
  EXPECT_NEAR(in.materials[in.faces[0].material].reflectance.r, 0.4, 1e-9);
  const Rgb b = in.materials[in.faces[1].material].reflectance;
  EXPECT_NEAR(photometric(b), 0.2, 1e-9);
  EXPECT_GT(b.b, b.r);  // blue
  EXPECT_NEAR(photometric(in.materials[in.faces[2].material].reflectance), 0.1, 1e-9);
  EXPECT_EQ(in.materials[in.faces[1].material].name, "b");
}

TEST(MgfReader, CylinderConeAndRingByHand) {
  const int n = 4, segments = 4 * n;
  SceneInput in = read(
      "m\n\tsides 1\n\trd 0.5\n"
      "v a =\n\tp 0 0 0\n\tn 0 0 -1\nv b =\n\tp 0 0 2\n"
      "cyl a 1 b\n"      // outward
      "cyl a -1 b\n"     // inward
      "cone a 1 b 0\n"   // to a point: triangles
      "ring a 0.5 1\n",  // facing a's normal, -z
      n);
  ASSERT_EQ(in.faces.size(), 4u * segments);
  const double chord = 2 * std::sin(std::numbers::pi / segments);
  for (int k = 0; k < segments; ++k) {
    const InputFace& out = in.faces[k];
    const InputFace& inward = in.faces[segments + k];
    EXPECT_NEAR(face_area(out), chord * 2, 1e-12);
    Vec3 radial = face_centroid(out);
    radial.z = 0;
    EXPECT_GT(dot(face_normal(out), radial), 0);
    EXPECT_LT(dot(face_normal(inward), radial), 0);
    EXPECT_EQ(in.faces[2 * segments + k].vertices.size(), 3u);
    const InputFace& ring = in.faces[3 * segments + k];
    EXPECT_NEAR(face_area(ring), 0.5 * std::sin(2 * std::numbers::pi / segments) * (1 - 0.25), 1e-12);
    EXPECT_NEAR(face_normal(ring).z, -1, 1e-12);
  }
}

TEST(MgfReader, ClosedSolidsFaceOutAndAreOneSided) {
  // sph, torus and prism with the default two-sided material: their insides are not made.
  Scene s = build(
      "m\n\trd 0.5\nv c =\n\tp 0 0 0\n\tn 0 1 0\n"
      "sph c 1\n"
      "torus c 2 3\n" +
          unit_square + "prism a b c d 1\n",  // the specification's unit cube: it extends to -z
      4, false);                              // the three solids cross each other: count them whole
  EXPECT_EQ(s.two_sided_faces, 0);
  EXPECT_EQ(s.unmodelled.front().count, 3);
  EXPECT_THAT(s.unmodelled.front().what, HasSubstr("closed solids"));
  const int sphere = 2 * 4 * 16, torus = 16 * 16;
  ASSERT_EQ(s.patches.size(), static_cast<size_t>(sphere + torus + 6));
  double sphere_area = 0, cube_area = 0;
  for (size_t i = 0; i < s.patches.size(); ++i) {
    const Patch& p = s.patches[i];
    if (i < static_cast<size_t>(sphere)) {
      sphere_area += p.area;
      EXPECT_GT(dot(p.normal, p.centroid), 0);
    } else if (i < static_cast<size_t>(sphere + torus)) {
      Vec3 to_tube = p.centroid;  // from the nearest point of the torus's centre circle
      to_tube.y = 0;
      to_tube = p.centroid - normalize(to_tube) * 2.5;
      EXPECT_GT(dot(p.normal, to_tube), 0);
    } else {
      cube_area += p.area;
      EXPECT_GT(dot(p.normal, p.centroid - Vec3{0.5, 0.5, -0.5}), 0);
    }
  }
  EXPECT_NEAR(cube_area, 6, 1e-12);
  EXPECT_NEAR(sphere_area, 4 * std::numbers::pi, 0.1 * 4 * std::numbers::pi);  // inscribed, so below
  EXPECT_LT(sphere_area, 4 * std::numbers::pi);
}

TEST(CieColor, ChromaticitiesSpectraBlackBodiesAndMixtures) {
  // An equal-energy spectrum is the equal-energy white.
  const double flat[] = {1, 1, 1, 1, 1};
  const CieColor white = from_spectrum(380, 780, flat);
  EXPECT_NEAR(chromaticity_x(white), 1.0 / 3, 0.002);
  EXPECT_NEAR(chromaticity_y(white), 1.0 / 3, 0.002);
  // The Planckian locus (CIE 15): 3000 K at (0.4369, 0.4041), 6500 K at (0.3135, 0.3237).
  EXPECT_NEAR(chromaticity_x(from_black_body(3000)), 0.4369, 0.003);
  EXPECT_NEAR(chromaticity_y(from_black_body(3000)), 0.4041, 0.003);
  EXPECT_NEAR(chromaticity_x(from_black_body(6500)), 0.3135, 0.003);
  EXPECT_NEAR(chromaticity_y(from_black_body(6500)), 0.3237, 0.003);
  // MGF's own example mixes its RGB primaries into white with these luminance weights: they
  // are the luminances of hrad's primaries, and the mixture is r = g = b.
  const CieColor primaries[] = {from_chromaticity(0.640, 0.330), from_chromaticity(0.290, 0.600),
                                from_chromaticity(0.150, 0.060)};
  EXPECT_NEAR(photometric({1, 0, 0}), 0.265, 0.005);
  EXPECT_NEAR(photometric({0, 1, 0}), 0.670, 0.005);
  EXPECT_NEAR(photometric({0, 0, 1}), 0.065, 0.005);
  const double weights[] = {0.265, 0.670, 0.065};
  const Rgb mixed = to_rgb(mix(weights, primaries), 0.5);
  EXPECT_NEAR(mixed.r, 0.5, 0.01);
  EXPECT_NEAR(mixed.g, 0.5, 0.01);
  EXPECT_NEAR(mixed.b, 0.5, 0.01);
  const Rgb red = to_rgb(primaries[0], 0.2);
  EXPECT_NEAR(red.g, 0, 1e-12);
  EXPECT_NEAR(red.b, 0, 1e-12);
  EXPECT_NEAR(photometric(red), 0.2, 1e-12);
}

TEST(MgfReader, EmittanceAndGamut) {
  SceneInput in = read(unit_square +
                       "m lamp =\n\tc\n\t\tcct 2800\n\ted 1830.7\n\tsides 1\nf a b c d\n"
                       "m blue =\n\tc\n\t\tcxy 0.15 0.06\n\trd 0.5\n\tsides 1\nf a b c d\n");
  const Rgb e = in.materials[in.faces[0].material].emission;
  EXPECT_NEAR(photometric(e), 10, 1e-9);  // 1830.7 lm/m^2 at 183.07 lm/W
  EXPECT_GT(e.r, e.g);
  EXPECT_GT(e.g, e.b);
  // Y = 0.5 of the blue primary needs a blue channel of 7.7: scaled down to rd, and counted.
  const Rgb blue = in.materials[in.faces[1].material].reflectance;
  EXPECT_NEAR(blue.b, 0.5, 1e-12);
  EXPECT_NEAR(blue.r, 0, 1e-12);
  ASSERT_EQ(in.unmodelled.size(), 1u);
  EXPECT_THAT(in.unmodelled[0].what, HasSubstr("gamut"));
  EXPECT_EQ(in.unmodelled[0].first, "t.mgf:18");  // its rd
}

TEST(MgfReader, WhatIsNotModelledIsCountedOnce) {
  SceneInput in = read(
      "m shiny =\n\tsides 1\n\trd 0.3\n\trs 0.1 0.05\n\trs 0 0\n\ttd 0.2\n\tts 0.1 0\n\tir 1.5 0\n\tir 1 0\n"
      "ies lamp.ies\nfrobnicate 3\nfrobnicate 4\n"
      "v a =\n\tp 0 0 0\n\tn 0 0 1\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\nf a b c\n");
  std::map<std::string, std::pair<int, std::string>> seen;
  for (const Unmodelled& u : in.unmodelled) seen[u.what] = {u.count, u.first};
  EXPECT_EQ(seen["rs (specular reflection)"], std::pair(1, std::string("t.mgf:4")));  // rs 0 0 is nothing
  EXPECT_EQ(seen["td (diffuse transmission)"].first, 1);
  EXPECT_EQ(seen["ts (specular transmission)"].first, 1);
  EXPECT_EQ(seen["ir (index of refraction)"].first, 1);  // a vacuum's is nothing
  EXPECT_EQ(seen["ies (IES luminaire include)"].first, 1);
  EXPECT_EQ(seen["unknown entity 'frobnicate' (ignored, as MGF parsers do)"], std::pair(2, std::string("t.mgf:11")));
  EXPECT_EQ(seen["vertex normals on faces (patches are flat)"].first, 1);
  EXPECT_EQ(seen.size(), 7u);
}

TEST(MgfReader, ErrorsNameFileLineAndIncludes) {
  auto error = [](const std::string& text) { return message_of([&] { read(text); }); };
  EXPECT_THAT(error("m\nf a b c\n"), HasSubstr("t.mgf:2: vertex 'a' is not defined"));
  EXPECT_THAT(error("m nothing\n"), HasSubstr("t.mgf:1: material 'nothing' is not defined"));
  EXPECT_THAT(error("m\n\trd 1\n"), HasSubstr("t.mgf:2: rd must be in [0, 1)"));
  EXPECT_THAT(error("v a =\n\tp 0 x 0\n"), HasSubstr("t.mgf:2: p: 'x' is not a finite number"));
  EXPECT_THAT(error("xf -t 1 0 0\n"), HasSubstr("t.mgf:1: this xf is never ended"));
  EXPECT_THAT(error("xf\n"), HasSubstr("t.mgf:1: xf ends a transform that was not begun"));
  EXPECT_THAT(error("xf -q 2\nxf\n"), HasSubstr("t.mgf:1: xf: unknown transform option '-q'"));
  EXPECT_THAT(error("v c =\n\tp 0 0 0\nring c 0 1\n"), HasSubstr("t.mgf:3: ring: vertex 'c' has no normal"));
  EXPECT_THAT(error("v c =\nsph c 0\n"), HasSubstr("t.mgf:2: a sphere's radius must not be zero"));
  EXPECT_THAT(error("v a =\nv b =\n\tp 0 0 1\ncone a 1 b -1\n"), HasSubstr("t.mgf:4: cone: the radii"));
  EXPECT_THAT(error("c\n\tcxy 0.8 0.5\n"), HasSubstr("t.mgf:2: cxy"));
  EXPECT_THAT(error("o\n"), HasSubstr("t.mgf:1: o ends an object"));
  EXPECT_THAT(error("m\n"), HasSubstr("t.mgf: no surfaces"));

  const std::string missing = message_of([] {
    read_mgf("a.mgf", files({{"a.mgf", "\ni b.mgf\n"}, {"b.mgf", "i nowhere.mgf\n"}}));
  });
  EXPECT_THAT(missing,
              HasSubstr("nowhere.mgf: cannot open for reading\n  included from b.mgf:1\n  included from a.mgf:2"));
  const std::string deep = message_of([] {
    read_mgf("a.mgf", files({{"a.mgf", "i b.mgf\n"}, {"b.mgf", "\n\nv x =\nsph x 1\nf x\n"}}));
  });
  EXPECT_THAT(deep, HasSubstr("b.mgf:5: a face needs at least 3 vertices\n  included from a.mgf:1"));
  EXPECT_THAT(message_of([] {
                read_mgf("a.mgf", files({{"a.mgf", "i b.mgf\n"}, {"b.mgf", "i a.mgf\n"}}));
              }),
              HasSubstr("b.mgf:1: 'a.mgf' includes itself"));
}

TEST(MgfReader, TwoSidedSurfaceIsLitOnOneSideOnly) {
  // A two-sided board between a light above and a floor below: each side is its own patch, a
  // ray meets the side that faces it, and the board still shadows the floor.
  Scene s = build(
      "m light =\n\tsides 1\n\ted 1000\n"
      "v l0 =\n\tp 0 0 2\nv l1 =\n\tp 0 1 2\nv l2 =\n\tp 1 1 2\nv l3 =\n\tp 1 0 2\nf l0 l1 l2 l3\n"
      "m board =\n\trd 0.5\n"
      "v b0 =\n\tp -1 -1 1\nv b1 =\n\tp 2 -1 1\nv b2 =\n\tp 2 2 1\nv b3 =\n\tp -1 2 1\nf b0 b1 b2 b3\n");
  ASSERT_EQ(s.patches.size(), 3u);
  const RayCaster caster(s);
  const auto from_above = caster.closest_hit({0.5, 0.5, 1.5}, {0, 0, -1});
  const auto from_below = caster.closest_hit({0.5, 0.5, 0.5}, {0, 0, 1});
  ASSERT_TRUE(from_above && from_below);
  EXPECT_GT(s.patches[from_above->patch].normal.z, 0);
  EXPECT_LT(s.patches[from_below->patch].normal.z, 0);
  EXPECT_TRUE(caster.occluded(Segment{{0.5, 0.5, 0}, {0.5, 0.5, 1.999}, -1, 0}));
  // A segment ending on one side is not blocked by its twin.
  EXPECT_FALSE(caster.occluded(Segment{{0.5, 0.5, 1.999}, {0.5, 0.5, 1}, 0, from_above->patch}));
}

TEST(MgfReader, EverySharedSceneLoads) {
  const std::filesystem::path shared = std::filesystem::path(HRAD_SHARED_DIR) / "scenes" / "mgf";
  if (!std::filesystem::is_directory(shared)) GTEST_SKIP() << shared << " is not here";
  for (const char* name : {"office/office.mgf", "hospital/main.mgf", "cube.mgf"}) {
    SCOPED_TRACE(name);
    const Scene s = read_scene((shared / name).string());
    EXPECT_GT(s.patches.size(), 60u);
    EXPECT_GE(s.emitter_count, 1);
    EXPECT_TRUE(is_finite(s.bounds.lower) && is_finite(s.bounds.upper));
    EXPECT_GT(s.total_area, 0);
    for (int k = 0; k < 3; ++k) EXPECT_GT(s.emitted_power[k], 0);
  }
  // RenderPark's office: its lights and lamp, the views kept in data/ for it.
  const Scene office = read_scene((shared / "office/office.mgf").string());
  int lights = 0, lamp = 0;
  for (const Patch& p : office.patches)
    if (!is_black(office.material(p).emission)) (office.groups[p.group] == "office/lamp" ? lamp : lights) += 1;
  EXPECT_EQ(lights, 4);         // two two-sided panels
  EXPECT_EQ(lamp, 2 * 4 * 16);  // a sphere at 4 divisions
  ASSERT_EQ(office.views.size(), 2u);
  EXPECT_EQ(office.views[0].name, "overview");
  EXPECT_EQ(office.views[1].name, "chair");
}

TEST(MgfReader, TheEmbeddedOffice) {
  const Scene s = read_scene("office");
  std::set<std::string> groups(s.groups.begin(), s.groups.end());
  for (const char* g :
       {"office/room", "office/ceiling_lights", "office/desk", "office/lamp", "office/chairs", "office/bookcase"})
    EXPECT_TRUE(groups.count(g)) << g;
  EXPECT_GE(s.emitter_count, 3);
  ASSERT_EQ(s.views.size(), 2u);
  EXPECT_EQ(s.views[0].name, "overview");
  EXPECT_EQ(s.views[1].name, "chair");
  // Closed: every ray from inside meets a surface.
  const RayCaster caster(s);
  for (const Vec3& d : {Vec3{1, 0.1, 0.2}, Vec3{-1, 0.3, -0.1}, Vec3{0.1, 1, 0}, Vec3{0, -1, 0.1}, Vec3{0.2, 0, -1}})
    EXPECT_TRUE(caster.closest_hit({2.5, 1.5, 1.0}, d).has_value());
}

// The books of a row stand side by side: their rows used to be rotated so that each book's
// depth lay along the row, and 0.22 m deep books 0.04 m apart filled each other, their faces
// in one plane over one another. A face's light then stopped at the face above it, which the
// path-traced reference does not see: those books read a third of their light.
TEST(MgfReader, TheEmbeddedOfficesBooksDoNotOverlap) {
  SceneBuildOptions as_given;
  as_given.contacts.cut = false;
  const Scene s = read_scene("office", as_given);
  std::vector<const Patch*> books;
  for (const Patch& p : s.patches)
    if (s.groups[p.group] == "office/bookcase") books.push_back(&p);
  ASSERT_GT(books.size(), 400u);                     // 70 books of 6 faces, and the case
  auto inside = [](const Patch& p, const Vec3& x) {  // within p's convex outline, in its plane
    const auto v = p.shape.vertices();
    for (size_t k = 0; k < v.size(); ++k)
      if (dot(cross(v[(k + 1) % v.size()] - v[k], x - v[k]), p.normal) <= 1e-12) return false;
    return true;
  };
  int overlapping = 0;
  for (const Patch* p : books)
    for (const Patch* q : books)
      if (p != q && dot(p->normal, q->normal) > 1 - 1e-9 &&
          std::fabs(dot(p->normal, q->centroid - p->centroid)) < 1e-9 && inside(*p, q->centroid))
        ++overlapping;
  EXPECT_EQ(overlapping, 0);
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

// A closed unit box, every wall two-sided, and a 0.2 x 0.2 light 1 mm under the ceiling facing
// down (or up, towards the ceiling).
std::string closed_box(bool light_faces_ceiling) {
  std::string light = light_faces_ceiling ? "f l0 l1 l2 l3\n" : "f l0 l3 l2 l1\n";
  return "m wall =\n\trd 0.5\n"
         "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 1 1 0\nv d =\n\tp 0 1 0\n"
         "v e =\n\tp 0 0 1\nv f =\n\tp 1 0 1\nv g =\n\tp 1 1 1\nv h =\n\tp 0 1 1\n"
         "f a b c d\nf e h g f\nf a e f b\nf b f g c\nf c g h d\nf d h e a\n"
         "m light =\n\tsides 1\n\trd 0.3\n\ted 18307\n"
         "v l0 =\n\tp 0.4 0.4 0.999\nv l1 =\n\tp 0.6 0.4 0.999\nv l2 =\n\tp 0.6 0.6 0.999\nv l3 =\n\tp 0.4 0.6 "
         "0.999\n" +
         light;
}

double balance(const Scene& scene, const std::string& method) {
  const RayCaster caster(scene);
  SolveOptions o;
  o.method = method;
  o.oracle = "tp";
  o.target_elements = 2000;
  o.information_samples = 0;
  const Solution s = solve(scene, caster, o);
  return s.stats.escaped.g / s.stats.emitted.g;
}

TEST(MgfHmcr, TwoSidedWallsConserveEnergy) {
  // Each wall's outer side faces nothing and gets nothing: the box absorbs what it emits.
  const Scene box = build(closed_box(false));
  EXPECT_EQ(box.two_sided_faces, 6);
  EXPECT_NEAR(balance(box, "hmcr"), 0, 0.01);
  EXPECT_NEAR(balance(box, "hr"), 0, 0.01);
}

TEST(MgfHmcr, LightFacingTheCeilingInAClosedBox) {
  // Most of its light bounces in the 1 mm gap. Regular iterations that shot the running average
  // absorbed 3.5% more than emitted; shooting the last iterate gives 2.1%. The rest is how
  // refinement during the iterations treats the contact, for issue 13.
  EXPECT_NEAR(balance(build(closed_box(true)), "hmcr"), 0, 0.03);
}

}  // namespace
}  // namespace hrad
