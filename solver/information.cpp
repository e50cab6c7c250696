#include "solver/information.h"

#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/random.h"
#include "solver/ray_caster.h"

namespace hrad {

double x_log_x(double x) { return x > 0 ? x * std::log2(x) : 0; }

LinkInformation link_information(double form_factor, std::span<const double> kernel, double receiver_area,
                                 double source_area, double total_area) {
  LinkInformation info;
  const double f = std::clamp(form_factor, 0.0, 1.0);
  const double area_fraction = receiver_area / total_area;
  info.entropy = -area_fraction * x_log_x(f);
  info.mutual_information = f > 0 ? area_fraction * f * std::log2(f * total_area / source_area) : 0;
  if (!kernel.empty()) {
    double mean = 0, mean_x_log_x = 0;
    for (double fk : kernel) mean += fk, mean_x_log_x += x_log_x(fk);
    mean /= static_cast<double>(kernel.size());
    mean_x_log_x /= static_cast<double>(kernel.size());
    // >= 0 by the log-sum inequality (16); the max only absorbs rounding.
    info.delta = std::max(0.0, receiver_area * source_area / total_area * (mean_x_log_x - x_log_x(mean)));
  }
  return info;
}

McEstimate estimate_continuous_mi(const Scene& scene, const RayCaster& caster, int samples, std::uint64_t seed) {
  std::vector<double> cumulative_area;
  double area = 0;
  for (const Patch& p : scene.patches) cumulative_area.push_back(area += p.area);
  constexpr int block = 1024;  // samples per random stream, so results do not depend on threads
  const int blocks = (samples + block - 1) / block;
  struct Sums {
    double sum = 0, sum2 = 0;
  };
  const Sums total = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, blocks), Sums{},
      [&](const tbb::blocked_range<int>& r, Sums acc) {
        for (int b = r.begin(); b != r.end(); ++b) {
          RandomStream rng(stream_key(seed, 0x1f0, b));
          for (int k = b * block; k < std::min(samples, (b + 1) * block); ++k) {
            const double pick = rng.next() * area;
            const int p = static_cast<int>(std::min<size_t>(
                std::upper_bound(cumulative_area.begin(), cumulative_area.end(), pick) - cumulative_area.begin(),
                scene.patches.size() - 1));
            const Patch& from = scene.patches[p];
            const double u = rng.next(), v = rng.next();
            const Vec3 x = sample_point(from.shape, u, v);
            // Cosine-distributed direction about the normal (Malley: a uniform disc, lifted).
            const double radius = std::sqrt(rng.next()), angle = 2 * std::numbers::pi * rng.next();
            const Vec3& n = from.normal;
            const Vec3 t = normalize(std::fabs(n.x) > 0.5 ? cross(n, Vec3{0, 1, 0}) : cross(n, Vec3{1, 0, 0}));
            const Vec3 s = cross(n, t);
            const Vec3 d = t * (radius * std::cos(angle)) + s * (radius * std::sin(angle)) +
                           n * std::sqrt(std::max(0.0, 1 - radius * radius));
            double g = 0;
            if (auto hit = caster.closest_hit(x, d)) {
              const double cos_y = -dot(scene.patches[hit->patch].normal, d);
              const double cos_x = dot(n, d);
              if (cos_y > 0 && cos_x > 0 && hit->distance > 0)
                g = std::log2(area * cos_x * cos_y / (std::numbers::pi * hit->distance * hit->distance));
            }
            acc.sum += g, acc.sum2 += g * g;
          }
        }
        return acc;
      },
      [](Sums a, Sums b) {
        return Sums{a.sum + b.sum, a.sum2 + b.sum2};
      });
  McEstimate e;
  e.samples = samples;
  if (samples == 0) return e;
  e.value = total.sum / samples;
  const double variance = std::max(0.0, total.sum2 / samples - e.value * e.value);
  e.standard_error = std::sqrt(variance / samples);
  return e;
}

}  // namespace hrad
