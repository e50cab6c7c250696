#include "solver/link.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <type_traits>

#include "solver/information.h"
#include "solver/lanes.h"
#include "solver/random.h"
#include "solver/ray_caster.h"
#include "solver/sampling.h"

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

namespace {
std::vector<Vec3> stratified_points(const Surface& surface, int count, std::uint64_t key) {
  RandomStream rng(key);
  std::vector<Vec3> x;
  x.reserve(count);
  const AreaMap map = make_area_map(surface.shape);
  for (auto [u, v] : latin_hypercube(count, rng)) x.push_back(sample_point(map, u, v));
  return x;
}
// Near each other, relative to their sizes (as along a shared edge), the kernel F(x, y) is
// concentrated where the two come closest, and lines to area-uniform source points miss that
// concentration: their kernel-weighted visible fraction is then the far part's. A wall leaf at
// the floor, with blocks hiding part of the floor, gathered 3-7% too little of it, and a closed
// Cornell box lost 3.5% of its power.
bool near(const Surface& receiver, const Surface& source) {
  return length(source.centroid - receiver.centroid) < 2 * (receiver.radius + source.radius);
}

// Whether the source subtends so little at x that its area's points sample its solid angle
// nearly uniformly: beyond 4 radii, 1 / r^2 and the cosines vary by less than about 15%.
bool far_from_source(const Vec3& x, const Surface& source) {
  const Vec3 d = source.centroid - x;
  return dot(d, d) > 16 * source.radius * source.radius;
}

// The source's corners seen from x (a Vec3, or a LaneVec3 for two points at once): their
// directions, and the solid angles of its triangles (0, 1, 2) and (0, 2, 3).
template <typename V>
struct SeenCorners {
  std::array<V, 4> towards{};
  std::array<decltype(V{}.x), 2> omega{};
};
template <typename V>
SeenCorners<V> seen_corners(std::span<const Vec3> corners, const V& x) {
  SeenCorners<V> seen;
  for (size_t k = 0; k < corners.size(); ++k) {
    if constexpr (std::is_same_v<V, Vec3>)
      seen.towards[k] = normalize(corners[k] - x);
    else
      seen.towards[k] = normalize(lanes_of(corners[k], corners[k]) - x);
  }
  for (size_t t = 0; t + 2 < corners.size(); ++t)
    seen.omega[t] = solid_angle(seen.towards[0], seen.towards[t + 1], seen.towards[t + 2]);
  return seen;
}

// A direction uniform in the solid angle the corners subtend, from (u, v): u picks the triangle
// by its solid angle, then places within it.
template <typename V, typename Real>
V direction_within(const SeenCorners<V>& seen, bool triangle, Real u, Real v) {
  const Real total = seen.omega[0] + seen.omega[1];
  const auto first = either(u * total < seen.omega[0], triangle);  // rounding may reach omega[0]
  const Real w = choose(first, u * total / seen.omega[0], (u * total - seen.omega[0]) / seen.omega[1]);
  return spherical_triangle_direction(seen.towards[0], choose(first, seen.towards[1], seen.towards[2]),
                                      choose(first, seen.towards[2], seen.towards[3]),
                                      choose(first, seen.omega[0], seen.omega[1]), clamp_between(w, 0.0, 1.0), v);
}

// Lines from the receiver's points x in directions uniform in the solid angle Omega the source
// subtends at each (Arvo's sampling of its triangles), `directions_per_point` from each: a
// direction estimates the visible form factor from its point as Omega cos / pi, the 1/r^2 of
// the kernel being in the sampling, so the lines fall where the form factor is and their
// weights (Omega cos) are bounded. Appended to segments and weight; draws is scratch.
void add_solid_angle_lines(const Surface& receiver, const Surface& source, std::span<const Vec3> x,
                           int directions_per_point, RandomStream& rng, std::vector<Segment>& segments,
                           std::vector<double>& weight, std::vector<std::pair<double, double>>& draws) {
  const auto corners = source.shape.vertices();
  const bool triangle = corners.size() == 3;
  const AreaMap on_source = make_area_map(source.shape);
  auto behind = [&](const Vec3& xp) { return dot(xp - source.centroid, source.normal) <= 0; };
  auto near = [&](const Vec3& xp) { return !behind(xp) && !far_from_source(xp, source); };
  auto add_line = [&](const Vec3& xp, const Vec3& d, double total) {
    const double c = dot(d, receiver.normal), along = dot(d, source.normal);
    if (c <= 0 || along >= 0) return;
    segments.push_back({xp, xp + d * (dot(source.centroid - xp, source.normal) / along), receiver.patch, source.patch});
    weight.push_back(total * c);
  };
  // One direction per point: the directions are stratified across the points, as the points
  // are across the receiver.
  const bool across_points = directions_per_point == 1;
  if (across_points) latin_hypercube(static_cast<int>(x.size()), rng, draws);
  for (size_t p = 0; p < x.size(); ++p) {
    const Vec3& xp = x[p];
    if (across_points && p + 1 < x.size() && near(xp) && near(x[p + 1])) {
      // Two points in lanes (lanes.h), in order: a corrected leaf's lines to a near source take
      // most of their time in these square roots and divisions.
      const SeenCorners<LaneVec3> seen = seen_corners(corners, lanes_of(xp, x[p + 1]));
      const Lanes total = seen.omega[0] + seen.omega[1];
      const LaneVec3 d = direction_within(seen, triangle, Lanes{draws[p].first, draws[p + 1].first},
                                          Lanes{draws[p].second, draws[p + 1].second});
      for (int k = 0; k < 2; ++k)
        if (total[k] > 0) add_line(x[p + k], lane(d, k), total[k]);
      ++p;
      continue;
    }
    if (behind(xp)) continue;  // xp sees the source's back
    if (!across_points) latin_hypercube(directions_per_point, rng, draws);
    const auto point_draws = across_points ? std::span(&draws[p], 1) : std::span(draws);
    if (far_from_source(xp, source)) {
      // Far from the source, relative to its size, the solid angle's directions and the area's
      // points are alike, and a point costs a fifth of a direction: the weight pi A F(x, y)
      // varies across the source by a few per cent of itself, no noise next to the lines'.
      for (auto [u, v] : point_draws) {
        const Vec3 y = sample_point(on_source, u, v);
        const double f = point_kernel(xp, receiver.normal, y, source.normal);
        if (f <= 0) continue;
        segments.push_back({xp, y, receiver.patch, source.patch});
        weight.push_back(std::numbers::pi * source.area * f);
      }
      continue;
    }
    const SeenCorners<Vec3> seen = seen_corners(corners, xp);
    const double total = seen.omega[0] + seen.omega[1];
    if (!(total > 0)) continue;
    for (auto [u, v] : point_draws) add_line(xp, direction_within(seen, triangle, u, v), total);
  }
}

// The kernel-weighted visible fraction of the source seen from the receiver's points: the
// ratio of the visible lines' weights to all.
double solid_angle_visibility(const Surface& receiver, const Surface& source, const std::vector<Vec3>& x,
                              int directions_per_point, RandomStream& rng, const RayCaster& caster, int& rays) {
  std::vector<Segment> segments;
  std::vector<double> weight;
  std::vector<std::pair<double, double>> draws;
  add_solid_angle_lines(receiver, source, x, directions_per_point, rng, segments, weight, draws);
  std::vector<std::uint8_t> blocked(segments.size(), 0);
  caster.occluded(segments, blocked);
  rays += static_cast<int>(segments.size());
  double all = 0, visible = 0;
  for (size_t k = 0; k < weight.size(); ++k) all += weight[k], visible += blocked[k] ? 0 : weight[k];
  return all > 0 ? visible / all : 1;
}
}  // namespace

namespace {
// sample_link's lines, once; `visible_lines` counts the lines that no surface blocks.
LinkSamples sample_lines(const Surface& receiver, int receiver_id, const Surface& source, int source_id, int points,
                         int lines_per_point, std::uint64_t seed, const RayCaster& caster, int& visible_lines) {
  LinkSamples s;
  s.points = points;
  s.lines_per_point = lines_per_point;
  const int n = points * lines_per_point;
  s.kernel.assign(n, 0);
  s.point_to_source.assign(points, 0);

  RandomStream source_rng(stream_key(seed, receiver_id, source_id + 1));
  // One line per point: the source points are stratified across the lines; several: per point.
  const auto paired = latin_hypercube(lines_per_point == 1 ? points : 0, source_rng);
  const std::vector<Vec3> x = stratified_points(receiver, points, stream_key(seed, receiver_id));
  const AreaMap on_source = make_area_map(source.shape);
  std::vector<Segment> segments;
  std::vector<int> line_of_segment, point_of_segment;
  segments.reserve(n);
  // The inner integral F(x_p, S_j) weighs the lines only where no line has a positive kernel
  // (see below), and then every point's is needed: it is evaluated for points with such a line.
  constexpr double not_evaluated = -1;
  std::vector<double> pp(points, not_evaluated);
  for (int p = 0; p < points; ++p) {
    const auto own = latin_hypercube(lines_per_point == 1 ? 0 : lines_per_point, source_rng);
    for (int l = 0; l < lines_per_point; ++l) {
      const auto [u, v] = lines_per_point == 1 ? paired[p] : own[l];
      const Vec3 y = sample_point(on_source, u, v);
      const double f = point_kernel(x[p], receiver.normal, y, source.normal);
      if (f == 0 && pp[p] == not_evaluated) pp[p] = point_to_polygon(x[p], receiver.normal, source);
      if (f == 0 && pp[p] == 0) continue;  // facing away: no ray
      const int line = p * lines_per_point + l;
      s.kernel[line] = f;
      segments.push_back({x[p], y, receiver.patch, source.patch});
      line_of_segment.push_back(line);
      point_of_segment.push_back(p);
    }
  }
  std::vector<std::uint8_t> blocked(segments.size());
  caster.occluded(segments, blocked);
  s.rays = static_cast<int>(segments.size());
  visible_lines = static_cast<int>(std::count(blocked.begin(), blocked.end(), 0));
  double kernel_sum = 0, visible_kernel = 0;
  for (double f : s.kernel) kernel_sum += f;
  for (size_t k = 0; k < segments.size(); ++k)
    if (blocked[k]) s.kernel[line_of_segment[k]] = 0;
  for (double f : s.kernel) visible_kernel += f;
  // F_ij / F_ij(unoccluded) is the kernel-weighted visible fraction: the ratio of the lines'
  // kernel sums estimates it consistently, within [0, 1] even where the kernel is unbounded.
  // Where no line has a positive kernel, weight by the inner integral instead.
  if (kernel_sum > 0) {
    s.visibility = visible_kernel / kernel_sum;
  } else {
    double unoccluded = 0, visible = 0;
    for (int p = 0; p < points; ++p) unoccluded += pp[p] * lines_per_point;
    for (size_t k = 0; k < segments.size(); ++k)
      if (!blocked[k]) visible += pp[point_of_segment[k]];
    if (unoccluded > 0) s.visibility = visible / unoccluded;
  }
  for (int p = 0; p < points; ++p) {
    double sum = 0;
    for (int l = 0; l < lines_per_point; ++l) sum += s.kernel[p * lines_per_point + l];
    s.point_to_source[p] = source.area * sum / lines_per_point;
  }
  // The kernel samples above stay area-uniform (the oracles and the information measures read
  // them); only the visible fraction that the form factor takes is estimated anew, where the
  // lines could not see the kernel's peak, with as many rays again. Always there: replacing
  // only estimates below 1 would keep the lucky ones that missed every blocker, a bias up.
  if (near(receiver, source))
    s.visibility = solid_angle_visibility(receiver, source, x, lines_per_point, source_rng, caster, s.rays);
  return s;
}
}  // namespace

LinkSamples sample_link(const Surface& receiver, int receiver_id, const Surface& source, int source_id, int points,
                        int lines_per_point, std::uint64_t seed, const RayCaster& caster) {
  int visible = 0;
  return sample_lines(receiver, receiver_id, source, source_id, points, lines_per_point, seed, caster, visible);
}

LinkSamples sample_link_looking_again(const Surface& receiver, int receiver_id, const Surface& source, int source_id,
                                      int points, int lines_per_point, std::uint64_t seed, const RayCaster& caster) {
  int visible = 0;
  LinkSamples s =
      sample_lines(receiver, receiver_id, source, source_id, points, lines_per_point, seed, caster, visible);
  // Every line of either kind blocked (the area-uniform lines that the oracles read, or the
  // solid-angle lines of a near pair's visibility): a link that its few lines call hidden gets
  // F = 0 or no oracle value (the blocked lines read as a smooth zero), so it is never refined
  // and carries nothing, though a gap may show much of the source (a floor element beside a
  // block, under the light, read a third of its radiosity). More lines, keyed apart, decide.
  if (s.rays == 0 || (visible > 0 && s.visibility > 0) || points * lines_per_point >= look_again_lines) return s;
  const int more_points = (look_again_lines + lines_per_point - 1) / lines_per_point;
  LinkSamples again = sample_lines(receiver, receiver_id, source, source_id, more_points, lines_per_point,
                                   seed ^ 0x9e3779b97f4a7c15ULL, caster, visible);
  again.rays += s.rays;
  if (visible == 0 && again.visibility == 0) {
    s.rays = again.rays;
    return s;
  }
  return again;
}

// Keys of their own, apart from sample_link's, which may join the same two elements.
std::vector<Vec3> blocked_points(const Surface& receiver, int receiver_id, int points, std::uint64_t seed) {
  return stratified_points(receiver, points, stream_key(seed, receiver_id, 0, 1));
}

void BlockedLines::add(const Surface& receiver, int receiver_id, std::span<const Vec3> points, const Surface& source,
                       int source_id, std::uint64_t seed, int pair) {
  RandomStream rng(stream_key(seed, receiver_id, source_id + 1, 1));
  const std::size_t first = segments_.size();
  add_solid_angle_lines(receiver, source, points, 1, rng, segments_, weight_, draws_);
  const double per_line = 1 / (std::numbers::pi * static_cast<double>(points.size()));
  for (std::size_t k = first; k < weight_.size(); ++k) weight_[k] *= per_line;
  pair_.resize(segments_.size(), pair);
}

std::uint64_t BlockedLines::cast(const RayCaster& caster, std::span<double> blocked, std::span<double> all) {
  blocked_.assign(segments_.size(), 0);
  caster.occluded(segments_, blocked_);
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    if (blocked_[k]) blocked[pair_[k]] += weight_[k];
    if (!all.empty()) all[pair_[k]] += weight_[k];
  }
  const std::uint64_t rays = segments_.size();
  segments_.clear(), weight_.clear(), pair_.clear();
  return rays;
}

double cheap_form_factor(const Surface& receiver, const Surface& source) {
  const double at_receiver = point_to_polygon(receiver.centroid, receiver.normal, source);
  if (at_receiver > 0) return at_receiver;
  return std::min(1.0, source.area / receiver.area * point_to_polygon(source.centroid, source.normal, receiver));
}

void set_transport(Link& link, const LinkSamples& samples, const Surface& receiver, const Surface& source,
                   double total_area, FormFactorMethod method, double quadrature_tolerance) {
  double f = 0;
  if (method == FormFactorMethod::point_pairs) {
    for (double v : samples.kernel) f += v;
    f *= source.area / static_cast<double>(samples.kernel.size());
  } else if (samples.visibility > 0) {  // most links in a furnished room are wholly hidden
    f = unoccluded_form_factor(receiver, source, quadrature_tolerance, 6, solver_evaluations).value *
        samples.visibility;
  }
  link.form_factor = f;
  link.visibility = samples.visibility;
  const LinkInformation info = link_information(f, samples.kernel, receiver.area, source.area, total_area);
  link.entropy = static_cast<float>(info.entropy);
  link.mutual_information = static_cast<float>(info.mutual_information);
  link.delta = static_cast<float>(info.delta);
  link.has_transport = true;
}

namespace {
LinksByElement group_by(const Hierarchy& h, const std::vector<Link>& links, int Link::*end, bool carrying) {
  auto taken = [&](const Link& l) { return !carrying || carries_light(l); };
  LinksByElement g;
  g.offset.assign(h.elements.size() + 1, 0);
  for (const Link& l : links) g.offset[l.*end + 1] += taken(l);
  for (size_t e = 0; e < h.elements.size(); ++e) g.offset[e + 1] += g.offset[e];
  g.order.resize(g.offset.back());
  std::vector<int> next(g.offset.begin(), g.offset.end() - 1);
  for (size_t k = 0; k < links.size(); ++k)
    if (taken(links[k])) g.order[next[links[k].*end]++] = static_cast<int>(k);
  return g;
}
}  // namespace

LinksByElement group_by_receiver(const Hierarchy& h, const std::vector<Link>& links) {
  return group_by(h, links, &Link::receiver, false);
}
LinksByElement group_by_source(const Hierarchy& h, const std::vector<Link>& links) {
  return group_by(h, links, &Link::source, false);
}
LinksByElement group_carrying_by_receiver(const Hierarchy& h, const std::vector<Link>& links) {
  return group_by(h, links, &Link::receiver, true);
}
LinksByElement group_carrying_by_source(const Hierarchy& h, const std::vector<Link>& links) {
  return group_by(h, links, &Link::source, true);
}

}  // namespace hrad
