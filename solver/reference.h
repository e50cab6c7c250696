#pragma once
// An independent reference: radiosity at surface points by path tracing, with no mesh at all,
// to measure a solution's error against.

#include <cstdint>
#include <vector>

#include "solver/limits.h"
#include "solver/scene.h"

namespace hrad {

class RayCaster;

struct ReferenceOptions {
  int points = 1000;  // stratified, area-uniform over all surfaces
  int paths = 256;    // per point
  std::uint64_t seed = 1;
  StopToken stop{};
};

struct ReferencePoint {
  Vec3 position, normal;
  int patch = -1;
  int face = -1;       // the input face of the patch: the same whether or not contacts cut it
  Rgb radiosity;       // B = E + rho H, W/unit^2
  Rgb standard_error;  // of radiosity, from the paths' sample variance
};

// Unbiased: next-event estimation on the emitters (area sampling) and the emission met by
// cosine-weighted bounces, combined by multiple importance sampling (balance heuristic);
// Russian roulette on the path's reflectance after two bounces; a ray that escapes or meets a
// surface's back carries nothing. Parallel, and reproducible for a seed: each point has its own
// counter-based random stream.
std::vector<ReferencePoint> reference_radiosity(const Scene& scene, const RayCaster& caster,
                                                const ReferenceOptions& options);

}  // namespace hrad
