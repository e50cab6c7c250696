#include "solver/ray_caster.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "io/scene_reader.h"
#include "solver/random.h"
#include "tests/support.h"

namespace hrad {
namespace {

Scene unit_cube() {
  std::vector<test::TestFace> faces;
  for (const Polygon& p : test::cube_faces(1)) faces.push_back({p, {0.5, 0.5, 0.5}, {}});
  return test::make_scene(faces);
}

TEST(RayCaster, ClosestHitInACube) {
  Scene scene = unit_cube();
  RayCaster caster(scene);
  auto hit = caster.closest_hit({0.5, 0.5, 0.5}, {2, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->patch, 1);  // the face at x = 1
  EXPECT_NEAR(hit->distance, 0.5, 1e-6);
  EXPECT_NEAR(hit->point.x, 1, 1e-6);
  EXPECT_FALSE(caster.closest_hit({0.5, 0.5, 0.5}, {1, 0, 0}, 0.4));  // beyond max_distance
  EXPECT_FALSE(caster.closest_hit({5, 5, 5}, {1, 0, 0}));             // outside, pointing away
}

TEST(RayCaster, SegmentsBetweenSurfacePointsDoNotHitTheirOwnSurfaces) {
  Scene scene = unit_cube();
  RayCaster caster(scene);
  // Floor to wall, close to their shared edge, and floor to ceiling.
  // Floor (patch 4) to wall (patch 0), close to their shared edge, at a grazing angle, and
  // floor to ceiling (patch 5).
  EXPECT_FALSE(caster.occluded({{0.001, 0.5, 0}, {0, 0.5, 0.001}, 4, 0}));
  EXPECT_FALSE(caster.occluded({{0.999, 0.5, 0}, {0, 0.5, 1e-4}, 4, 0}));
  EXPECT_FALSE(caster.occluded({{0.3, 0.3, 0}, {0.7, 0.2, 1}, 4, 5}));
  EXPECT_EQ(caster.rays_cast(), 3u);
}

TEST(RayCaster, BlockersInTheCornellBox) {
  Scene scene = read_scene("cornell_box");
  RayCaster caster(scene);
  // Floor under the short block to the light: the block is in the way.
  EXPECT_TRUE(caster.occluded({{186, 0, 168}, {278, 548.3, 279}}));
  // Floor in the open to the light.
  EXPECT_FALSE(caster.occluded({{450, 0, 100}, {278, 548.3, 279}}));
  // Ceiling above the light: the light, 0.5 mm below, hides the floor.
  EXPECT_TRUE(caster.occluded({{278, 548.8, 279}, {278, 0, 279}}));
}

TEST(RayCaster, StreamQueriesAgreeWithSingleOnesOnAnyThreadCount) {
  Scene scene = read_scene("cornell_box");
  RayCaster caster(scene);
  RandomStream rng(17);
  std::vector<Segment> segments(3000);
  for (auto& s : segments) {
    const Patch& a = scene.patches[rng.below(scene.patches.size())];
    const Patch& b = scene.patches[rng.below(scene.patches.size())];
    s = {sample_point(a.shape, rng.next(), rng.next()), sample_point(b.shape, rng.next(), rng.next()), a.patch,
         b.patch};
  }
  std::vector<std::uint8_t> single(segments.size()), stream(segments.size()), parallel(segments.size()),
      chunked(segments.size());
  for (size_t k = 0; k < segments.size(); ++k) single[k] = caster.occluded(segments[k]);
  caster.occluded(segments, stream);
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    tbb::parallel_for(size_t(0), segments.size(), [&](size_t k) { parallel[k] = caster.occluded(segments[k]); });
    occluded_in_parallel(caster, segments, chunked);
  }
  EXPECT_EQ(single, stream);
  EXPECT_EQ(single, parallel);
  EXPECT_EQ(single, chunked);
  EXPECT_EQ(caster.rays_cast(), 4 * segments.size());
  auto blocked = std::count(single.begin(), single.end(), 1);
  EXPECT_GT(blocked, 0);  // the sample means something: both outcomes occur
  EXPECT_LT(blocked, static_cast<long>(segments.size()));
}

}  // namespace
}  // namespace hrad
