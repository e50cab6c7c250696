#include "solver/reference.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/random.h"
#include "solver/ray_caster.h"
#include "solver/sampling.h"

namespace hrad {

namespace {

// Patches by cumulative area, to pick one in proportion to its area.
struct AreaTable {
  std::vector<int> patch;
  std::vector<double> cumulative;
  double total = 0;

  int pick(double u) const {
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u * total);
    return patch[std::min<size_t>(it - cumulative.begin(), patch.size() - 1)];
  }
  // The fraction of u's way through its patch, so that stratified u stay stratified inside it.
  double within(double u, int index) const {
    const double low = index > 0 ? cumulative[index - 1] : 0;
    return std::clamp((u * total - low) / (cumulative[index] - low), 0.0, std::nextafter(1.0, 0.0));
  }
};

AreaTable area_table(const Scene& scene, bool emitters_only) {
  AreaTable t;
  for (size_t p = 0; p < scene.patches.size(); ++p) {
    const Rgb& e = scene.material(scene.patches[p]).emission;
    if (emitters_only && !(max_channel(e) > 0)) continue;
    t.patch.push_back(static_cast<int>(p));
    t.cumulative.push_back(t.total += scene.patches[p].area);
  }
  return t;
}

Vec3 cosine_direction(const Vec3& n, RandomStream& rng) {
  const double u = rng.next();
  return cosine_direction(n, u, rng.next());
}

class PathTracer {
 public:
  PathTracer(const Scene& scene, const RayCaster& caster)
      : scene_(scene), caster_(caster), emitters_(area_table(scene, true)) {}

  // One sample of the irradiance H(x) = integral of F(x, y) V B(y) dA_y at x on `patch`.
  Rgb irradiance(Vec3 x, int patch, RandomStream& rng) const {
    Rgb total, throughput{1, 1, 1};
    for (int bounce = 0;; ++bounce) {
      const Vec3& n = scene_.patches[patch].normal;
      total += throughput * direct(x, n, patch, rng);
      const Vec3 d = cosine_direction(n, rng);
      const auto hit = caster_.closest_hit(x, d);
      if (!hit || dot(scene_.patches[hit->patch].normal, d) >= 0) return total;  // escapes, or meets a back
      const Material& m = scene_.material(scene_.patches[hit->patch]);
      if (max_channel(m.emission) > 0) {  // the emission met, weighted against next-event estimation
        const double p_bounce = dot(n, d) / std::numbers::pi;
        const double p_light = light_pdf(hit->distance, -dot(scene_.patches[hit->patch].normal, d));
        total += throughput * m.emission * (p_bounce / (p_bounce + p_light));
      }
      const Rgb& rho = m.reflectance;
      throughput = throughput * rho;
      if (bounce >= 2) {
        const double survive = std::min(0.95, max_channel(throughput));
        if (!(rng.next() < survive)) return total;
        throughput = throughput * (1 / survive);
      }
      x = hit->point, patch = hit->patch;
    }
  }

 private:
  // The solid-angle density with which next-event estimation picks a point at distance r whose
  // normal makes cos_y with the ray.
  double light_pdf(double r, double cos_y) const { return r * r / (cos_y * emitters_.total); }

  // Next-event estimation (a point on an emitter, sampled by area) combined with the bounce's
  // cosine sampling by the balance heuristic: both estimators stay bounded by E next to an
  // emitter's edge, where area sampling alone has infinite variance.
  Rgb direct(const Vec3& x, const Vec3& n, int patch, RandomStream& rng) const {
    if (emitters_.patch.empty()) return {};
    const double u = rng.next();
    const int e = emitters_.pick(u);
    if (e == patch) return {};
    const Patch& light = scene_.patches[e];
    const Vec3 y = sample_point(light.shape, rng.next(), rng.next());
    const Vec3 d = y - x;
    const double r2 = dot(d, d);
    const double cos_x = dot(n, d), cos_y = -dot(light.normal, d);
    if (!(cos_x > 0 && cos_y > 0 && r2 > 0)) return {};
    if (caster_.occluded(Segment{x, y, patch, e})) return {};
    const double r = std::sqrt(r2);
    const double p_bounce = cos_x / r / std::numbers::pi;
    return scene_.material(light).emission * (p_bounce / (p_bounce + light_pdf(r, cos_y / r)));
  }

  const Scene& scene_;
  const RayCaster& caster_;
  AreaTable emitters_;
};

}  // namespace

std::vector<ReferencePoint> reference_radiosity(const Scene& scene, const RayCaster& caster,
                                                const ReferenceOptions& options) {
  const AreaTable surfaces = area_table(scene, false);
  const PathTracer tracer(scene, caster);
  std::vector<ReferencePoint> points(options.points);
  tbb::parallel_for(0, options.points, [&](int k) {
    options.stop.check();
    RandomStream rng(stream_key(options.seed, 0x7ef, k));
    // Stratified over the total area: point k in the k-th slice of the cumulative area.
    const double u = (k + rng.next()) / options.points;
    const int index = static_cast<int>(
        std::min<size_t>(std::upper_bound(surfaces.cumulative.begin(), surfaces.cumulative.end(), u * surfaces.total) -
                             surfaces.cumulative.begin(),
                         surfaces.patch.size() - 1));
    const int patch = surfaces.patch[index];
    const Patch& p = scene.patches[patch];
    ReferencePoint& r = points[k];
    r.patch = patch;
    r.face = scene.patches[static_cast<size_t>(patch)].face;
    r.normal = p.normal;
    r.position = sample_point(p.shape, surfaces.within(u, index), rng.next());
    const Material& m = scene.material(p);
    Rgb sum, sum2;
    for (int path = 0; path < options.paths; ++path) {
      const Rgb h = tracer.irradiance(r.position, patch, rng);
      sum += h;
      sum2 += h * h;
    }
    const double n = options.paths;
    const Rgb mean = sum * (1 / n);
    r.radiosity = m.emission + m.reflectance * mean;
    for (int c = 0; c < 3; ++c) {
      const double variance = n > 1 ? std::max(0.0, (sum2[c] - n * mean[c] * mean[c]) / (n - 1)) : 0;
      const double se = std::sqrt(variance / n) * m.reflectance[c];
      (c == 0 ? r.standard_error.r : c == 1 ? r.standard_error.g : r.standard_error.b) = se;
    }
  });
  return points;
}

}  // namespace hrad
