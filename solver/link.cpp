#include "solver/link.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/information.h"
#include "solver/random.h"
#include "solver/ray_caster.h"

namespace hrad {

namespace {
// How far in front of a plane a vertex must be to count, relative to the element's size.
double plane_tolerance(const Surface& s) { return 1e-9 * std::sqrt(s.area); }

bool partly_in_front(const Surface& of, const Surface& plane) {
  for (const Vec3& v : of.shape.vertices())
    if (dot(plane.normal, v - plane.centroid) > plane_tolerance(plane)) return true;
  return false;
}
}  // namespace

SampleRange sample_range(const std::vector<double>& values) {
  if (values.empty()) return {};
  SampleRange r{values[0], values[0], 0};
  for (double v : values) r.min = std::min(r.min, v), r.max = std::max(r.max, v), r.mean += v;
  r.mean /= static_cast<double>(values.size());
  return r;
}

bool can_interact(const Surface& receiver, const Surface& source) {
  if (receiver.patch >= 0 && receiver.patch == source.patch) return false;
  return partly_in_front(source, receiver) && partly_in_front(receiver, source);
}

LinkSamples sample_link(const Surface& receiver, int receiver_id, const Surface& source, int source_id,
                        int points, int lines_per_point, std::uint64_t seed, const RayCaster& caster) {
  LinkSamples s;
  s.points = points;
  s.lines_per_point = lines_per_point;
  const int n = points * lines_per_point;
  s.kernel.assign(n, 0);
  s.point_to_polygon.assign(n, 0);
  s.point_to_source.assign(points, 0);

  RandomStream receiver_rng(stream_key(seed, receiver_id));
  RandomStream source_rng(stream_key(seed, receiver_id, source_id + 1));
  const auto receiver_uv = latin_hypercube(points, receiver_rng);
  std::vector<Segment> segments;
  std::vector<int> line_of_segment;
  segments.reserve(n);
  std::vector<Vec3> x(points);
  std::vector<double> pp(points);
  for (int p = 0; p < points; ++p) {
    x[p] = sample_point(receiver.shape, receiver_uv[p].first, receiver_uv[p].second);
    pp[p] = point_to_polygon(x[p], receiver.normal, source);
    const auto source_uv = latin_hypercube(lines_per_point, source_rng);
    for (int l = 0; l < lines_per_point; ++l) {
      Vec3 y = sample_point(source.shape, source_uv[l].first, source_uv[l].second);
      const double f = point_kernel(x[p], receiver.normal, y, source.normal);
      if (f == 0 && pp[p] == 0) continue;  // facing away: no ray
      const int line = p * lines_per_point + l;
      s.kernel[line] = f;
      s.point_to_polygon[line] = pp[p];
      segments.push_back({x[p], y, receiver.patch, source.patch});
      line_of_segment.push_back(line);
    }
  }
  std::vector<std::uint8_t> blocked(segments.size());
  caster.occluded(segments, blocked);
  s.rays = static_cast<int>(segments.size());
  for (size_t k = 0; k < segments.size(); ++k)
    if (blocked[k]) s.kernel[line_of_segment[k]] = s.point_to_polygon[line_of_segment[k]] = 0;
  for (int p = 0; p < points; ++p) {
    double sum = 0;
    for (int l = 0; l < lines_per_point; ++l) sum += s.kernel[p * lines_per_point + l];
    s.point_to_source[p] = source.area * sum / lines_per_point;
  }
  return s;
}

double cheap_form_factor(const Surface& receiver, const Surface& source) {
  const Vec3 d = source.centroid - receiver.centroid;
  const double r2 = dot(d, d);
  const double r = std::sqrt(r2);
  const double cos_r = dot(receiver.normal, d) / r, cos_s = -dot(source.normal, d) / r;
  if (!(cos_r > 0 && cos_s > 0)) return 0;
  return source.area * cos_r * cos_s / (std::numbers::pi * r2 + source.area);
}

void set_transport(Link& link, const LinkSamples& samples, const Surface& receiver, const Surface& source,
                   double total_area, FormFactorMethod method) {
  double sum = 0;
  const auto& values = method == FormFactorMethod::point_pairs ? samples.kernel : samples.point_to_polygon;
  for (double v : values) sum += v;
  double f = sum / static_cast<double>(values.size());
  if (method == FormFactorMethod::point_pairs) f *= source.area;
  link.form_factor = f;
  const LinkInformation info = link_information(f, samples.kernel, receiver.area, source.area, total_area);
  link.entropy = info.entropy;
  link.mutual_information = info.mutual_information;
  link.continuous_mi = info.continuous_mi;
  link.delta = info.delta;
  link.has_transport = true;
}

}  // namespace hrad
