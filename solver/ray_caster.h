#pragma once
// The one owner of the Embree device and scene. Thread-safe: queries may come from any number
// of TBB tasks at once.

#include <embree3/rtcore.h>
#include <tbb/enumerable_thread_specific.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scene.h"

namespace hrad {

struct Hit {
  int patch = -1;
  Vec3 point;
  double distance = 0;
};

// A segment between surface points; hits on the patches its ends lie on are ignored, since a
// segment leaving a planar convex patch cannot meet it again.
struct Segment {
  Vec3 from, to;
  int from_patch = -1, to_patch = -1;
};

// Random segments between surface points of two different patches (uniform over each patch's
// area, patches uniformly): the pattern of the solver's visibility rays, for throughput tests.
std::vector<Segment> random_surface_segments(const Scene& scene, int count, std::uint64_t seed);

class RayCaster;

// The stream query on every worker thread, a chunk of segments per task: the raw rate the
// solver's visibility is compared with.
void occluded_in_parallel(const RayCaster& caster, std::span<const Segment> segments, std::span<std::uint8_t> blocked);

class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Closest surface along origin + t * unit(direction), t in (offset, max_distance).
  std::optional<Hit> closest_hit(const Vec3& origin, const Vec3& direction, double max_distance = INFINITY) const;
  // Whether anything blocks the segment. Its ends are also pulled in by offset(), against
  // other patches that meet at an end.
  bool occluded(const Segment& segment) const;
  // The same for many segments, through Embree's stream interface; blocked[k] is 0 or 1.
  void occluded(std::span<const Segment> segments, std::span<std::uint8_t> blocked) const;
  // The patches with a triangle whose bounding box meets the ball (a superset of those that
  // meet it), each once, in increasing order: Embree's BVH as a range query.
  std::vector<int> patches_near(const Vec3& center, double radius) const;

  // End offset in scene units: 1e-6 of the scene's diagonal, about 30 float ulps there.
  double offset() const { return offset_; }
  std::uint64_t rays_cast() const;

  // What Embree's filters read, per primitive and per patch.
  struct Geometry {
    std::vector<int> triangle_patch;  // Embree primitive id -> patch index
    std::vector<int> twin;            // per patch
    std::vector<Vec3> normal;         // per patch
  };

 private:
  void build(const Scene& scene);
  void release();
  void init_segment(RTCRay& ray, const Vec3& from, const Vec3& to) const;

  std::string build_error_;  // filled by Embree's error callback
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  Geometry geometry_;
  double offset_ = 0;
  mutable tbb::enumerable_thread_specific<std::uint64_t> rays_{0};
};

}  // namespace hrad
