#include "ray_caster.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "random.h"

namespace hrad {

namespace {

void record_error(void* user, RTCError code, const char* message) {
  auto* text = static_cast<std::string*>(user);
  if (text->empty()) *text = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
}

void throw_on_error(RTCDevice device, const std::string& recorded) {
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE || !recorded.empty())
    throw std::runtime_error(recorded.empty() ? "Embree error" : recorded);
}

// Embree hands filters the context it was given: ours carries the segments, indexed by ray id.
struct OcclusionContext {
  RTCIntersectContext base;
  const Segment* segments;
};

void skip_endpoint_patches(const RTCFilterFunctionNArguments* args) {
  const auto* context = reinterpret_cast<const OcclusionContext*>(args->context);
  const auto* geometry = static_cast<const RayCaster::Geometry*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const int patch = geometry->triangle_patch[RTCHitN_primID(args->hit, args->N, i)];
    const Segment& s = context->segments[RTCRayN_id(args->ray, args->N, i)];
    if (patch == s.from_patch || patch == s.to_patch) args->valid[i] = 0;
    // The twin of an end's patch lies in its plane, at the end itself.
    const int twin = geometry->twin[static_cast<size_t>(patch)];
    if (twin >= 0 && (twin == s.from_patch || twin == s.to_patch)) args->valid[i] = 0;
  }
}

// Of a two-sided surface's two coincident patches, a ray meets the one that faces it.
void skip_backs_of_twins(const RTCFilterFunctionNArguments* args) {
  const auto* geometry = static_cast<const RayCaster::Geometry*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const auto patch = static_cast<size_t>(geometry->triangle_patch[RTCHitN_primID(args->hit, args->N, i)]);
    if (geometry->twin[patch] < 0) continue;
    const Vec3 direction{RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                         RTCRayN_dir_z(args->ray, args->N, i)};
    if (dot(direction, geometry->normal[patch]) > 0) args->valid[i] = 0;
  }
}

}  // namespace

RayCaster::RayCaster(const Scene& scene) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("cannot create an Embree device");
  rtcSetDeviceErrorFunction(device_, record_error, &build_error_);
  try {
    build(scene);
  } catch (...) {
    release();
    throw;
  }
  offset_ = 1e-6 * scene.bounds.diagonal();
}

void RayCaster::build(const Scene& scene) {
  int triangles = 0;
  for (const Patch& p : scene.patches) triangles += p.shape.count - 2;
  RTCGeometry mesh = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(mesh, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * triangles));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(mesh, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
  throw_on_error(device_, build_error_);
  auto& triangle_patch = geometry_.triangle_patch;
  triangle_patch.reserve(triangles);
  bool twins = false;
  for (const Patch& p : scene.patches) {
    geometry_.twin.push_back(p.twin);
    geometry_.normal.push_back(p.normal);
    twins = twins || p.twin >= 0;
  }
  unsigned next = 0;
  for (size_t i = 0; i < scene.patches.size(); ++i) {
    const Polygon& shape = scene.patches[i].shape;
    for (int t = 0; t + 2 < shape.count; ++t) {
      for (const Vec3* v : {&shape.vertex[0], &shape.vertex[t + 1], &shape.vertex[t + 2]}) {
        vertices[3 * next + 0] = static_cast<float>(v->x);
        vertices[3 * next + 1] = static_cast<float>(v->y);
        vertices[3 * next + 2] = static_cast<float>(v->z);
        indices[next] = next;
        ++next;
      }
      triangle_patch.push_back(static_cast<int>(i));
    }
  }
  rtcSetGeometryUserData(mesh, &geometry_);
  rtcSetGeometryOccludedFilterFunction(mesh, skip_endpoint_patches);
  if (twins) rtcSetGeometryIntersectFilterFunction(mesh, skip_backs_of_twins);  // costs only where needed
  rtcCommitGeometry(mesh);
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  rtcAttachGeometry(scene_, mesh);
  rtcReleaseGeometry(mesh);
  rtcCommitScene(scene_);
  throw_on_error(device_, build_error_);
}

void RayCaster::release() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
  scene_ = nullptr;
  device_ = nullptr;
}

RayCaster::~RayCaster() { release(); }

std::uint64_t RayCaster::rays_cast() const {
  return rays_.combine([](std::uint64_t a, std::uint64_t b) { return a + b; });
}

std::optional<Hit> RayCaster::closest_hit(const Vec3& origin, const Vec3& direction, double max_distance) const {
  Vec3 d = normalize(direction);
  RTCRayHit query{};
  query.ray.org_x = static_cast<float>(origin.x);
  query.ray.org_y = static_cast<float>(origin.y);
  query.ray.org_z = static_cast<float>(origin.z);
  query.ray.dir_x = static_cast<float>(d.x);
  query.ray.dir_y = static_cast<float>(d.y);
  query.ray.dir_z = static_cast<float>(d.z);
  query.ray.tnear = static_cast<float>(offset_);
  query.ray.tfar = static_cast<float>(std::min(max_distance, 3.4e38));
  query.ray.mask = ~0u;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene_, &context, &query);
  ++rays_.local();
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  double t = query.ray.tfar;
  return Hit{geometry_.triangle_patch[query.hit.primID], origin + d * t, t};
}

namespace {

struct NearQuery {
  const std::vector<int>* triangle_patch;
  std::vector<int> patches;
};

bool collect_patch(RTCPointQueryFunctionArguments* args) {
  auto* query = static_cast<NearQuery*>(args->userPtr);
  query->patches.push_back((*query->triangle_patch)[args->primID]);
  return false;  // the query's radius is unchanged
}

}  // namespace

std::vector<int> RayCaster::patches_near(const Vec3& center, double radius) const {
  RTCPointQuery query{};
  query.x = static_cast<float>(center.x);
  query.y = static_cast<float>(center.y);
  query.z = static_cast<float>(center.z);
  query.radius = static_cast<float>(radius * (1 + 1e-6)) + static_cast<float>(offset_);  // float rounding
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  NearQuery near{&geometry_.triangle_patch, {}};
  rtcPointQuery(scene_, &query, &context, collect_patch, &near);
  std::sort(near.patches.begin(), near.patches.end());
  near.patches.erase(std::unique(near.patches.begin(), near.patches.end()), near.patches.end());
  return near.patches;
}

void RayCaster::init_segment(RTCRay& ray, const Vec3& from, const Vec3& to) const {
  Vec3 d = to - from;
  double pull = offset_ / std::max(length(d), offset_ * 4);  // parametric, d is not unit
  ray.org_x = static_cast<float>(from.x);
  ray.org_y = static_cast<float>(from.y);
  ray.org_z = static_cast<float>(from.z);
  ray.dir_x = static_cast<float>(d.x);
  ray.dir_y = static_cast<float>(d.y);
  ray.dir_z = static_cast<float>(d.z);
  ray.tnear = static_cast<float>(pull);
  ray.tfar = static_cast<float>(1 - pull);
  ray.mask = ~0u;
  ray.flags = 0;
  ray.time = 0;
}

bool RayCaster::occluded(const Segment& segment) const {
  RTCRay ray;
  init_segment(ray, segment.from, segment.to);
  ray.id = 0;
  OcclusionContext context{{}, &segment};
  rtcInitIntersectContext(&context.base);
  rtcOccluded1(scene_, &context.base, &ray);
  ++rays_.local();
  return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
}

void RayCaster::occluded(std::span<const Segment> segments, std::span<std::uint8_t> blocked) const {
  if (blocked.size() < segments.size()) throw std::invalid_argument("RayCaster::occluded: result span too small");
  constexpr size_t chunk = 64;
  std::array<RTCRay, chunk> rays;
  for (size_t start = 0; start < segments.size(); start += chunk) {
    const size_t n = std::min(chunk, segments.size() - start);
    for (size_t k = 0; k < n; ++k) {
      init_segment(rays[k], segments[start + k].from, segments[start + k].to);
      rays[k].id = static_cast<unsigned>(k);
    }
    OcclusionContext context{{}, segments.data() + start};
    rtcInitIntersectContext(&context.base);
    rtcOccluded1M(scene_, &context.base, rays.data(), static_cast<unsigned>(n), sizeof(RTCRay));
    for (size_t k = 0; k < n; ++k) blocked[start + k] = rays[k].tfar < 0;
  }
  rays_.local() += segments.size();
}

std::vector<Segment> random_surface_segments(const Scene& scene, int count, std::uint64_t seed) {
  RandomStream rng(seed);
  std::vector<Segment> segments;
  segments.reserve(count);
  const auto patches = static_cast<std::uint32_t>(scene.patches.size());
  while (patches > 1 && static_cast<int>(segments.size()) < count) {
    const int a = static_cast<int>(rng.below(patches)), b = static_cast<int>(rng.below(patches));
    if (a == b) continue;
    segments.push_back({sample_point(scene.patches[a].shape, rng.next(), rng.next()),
                        sample_point(scene.patches[b].shape, rng.next(), rng.next()), a, b});
  }
  return segments;
}

void occluded_in_parallel(const RayCaster& caster, std::span<const Segment> segments, std::span<std::uint8_t> blocked) {
  if (blocked.size() < segments.size()) throw std::invalid_argument("occluded_in_parallel: result span too small");
  constexpr size_t chunk = 1024;
  tbb::parallel_for(size_t{0}, (segments.size() + chunk - 1) / chunk, [&](size_t c) {
    const size_t start = c * chunk, n = std::min(chunk, segments.size() - start);
    caster.occluded(segments.subspan(start, n), blocked.subspan(start, n));
  });
}

}  // namespace hrad
