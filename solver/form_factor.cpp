#include "form_factor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "lanes.h"
#include "random.h"
#include "ray_caster.h"

namespace hrad {

double point_kernel(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny) {
  Vec3 d = y - x;
  double r2 = dot(d, d);
  double cos_x = dot(nx, d), cos_y = -dot(ny, d);  // each times r
  if (cos_x <= 0 || cos_y <= 0 || r2 == 0) return 0;
  return cos_x * cos_y / (std::numbers::pi * r2 * r2);
}

double point_to_polygon(const Vec3& x, const Vec3& nx, const Surface& polygon) {
  if (dot(polygon.normal, x - polygon.shape.vertex[0]) <= 0) return 0;  // x sees its back

  // The vertices relative to x, clipped to x's upper hemisphere (Sutherland-Hodgman against
  // the tangent plane) where some lie below it.
  const int n = polygon.shape.count;
  Vec3 relative[4], clipped[8];
  double height[4];
  bool above = true;
  for (int k = 0; k < n; ++k) {
    relative[k] = polygon.shape.vertex[k] - x, height[k] = dot(nx, relative[k]);
    above &= height[k] >= 0;
  }
  const Vec3* r = relative;
  int count = n;
  if (!above) {
    count = 0;
    for (int k = 0; k < n; ++k) {
      const int next = k + 1 == n ? 0 : k + 1;
      const double ha = height[k], hb = height[next];
      if (ha >= 0) clipped[count++] = relative[k];
      if ((ha < 0) != (hb < 0) && ha != hb)
        clipped[count++] = relative[k] + (relative[next] - relative[k]) * (ha / (ha - hb));
    }
    if (count < 3) return 0;
    r = clipped;
  }

  // Lambert: F = 1/(2 pi) sum_k gamma_k nx . unit(R_k x R_k+1), gamma_k the angle between them.
  // Edges k and k + 1 in two lanes (lanes.h), which took 14-23% off point_to_polygon; an odd
  // count's last pair repeats a vertex, a zero edge.
  double term[8];
  for (int k = 0; k < count; k += 2) {
    const bool pair = k + 1 < count;
    const Vec3 &a0 = r[k], &b0 = r[k + 1 == count ? 0 : k + 1];
    const Vec3 &a1 = pair ? r[k + 1] : a0, &b1 = pair ? r[k + 2 == count ? 0 : k + 2] : a0;
    const Lanes ax{a0.x, a1.x}, ay{a0.y, a1.y}, az{a0.z, a1.z}, bx{b0.x, b1.x}, by{b0.y, b1.y}, bz{b0.z, b1.z};
    const Lanes cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
    const Lanes c_length = square_root(cx * cx + cy * cy + cz * cz);
    const LaneMask on_line = c_length == 0;  // x on the edge's line: the edge subtends no area
    const Lanes divisor = on_line ? Lanes{1, 1} : c_length;
    const Lanes gamma = angle_of(divisor, ax * bx + ay * by + az * bz);
    // The division apart from gamma's, so that the two run side by side.
    const Lanes t = on_line ? Lanes{0, 0} : gamma * ((nx.x * cx + nx.y * cy + nx.z * cz) / divisor);
    term[k] = t[0], term[k + 1] = t[1];
  }
  double sum = 0;
  for (int k = 0; k < count; ++k) sum += term[k];
  return std::fabs(sum) / (2 * std::numbers::pi);
}

namespace {

// The mean of f over a surface by its rule (Surface::mean_node).
template <typename Integrand>
double mean_by_rule(const Surface& s, Integrand f) {
  double mean = 0;
  for (int k = 0; k < s.shape.count; ++k) mean += s.mean_weight[k] * f(s.mean_node[k]);
  return mean;
}

// Whether S_j's centroid, or its 2 x 2 Gauss points, give the inner integral within the
// tolerance from `apart` away (squared, as S_j's radius is), a grazing view adding t to their
// errors (inner_integral).
bool centroid_rule_holds(double apart2, double source_radius2, double grazing, double tolerance) {
  return apart2 * tolerance > 2 * source_radius2 * (2 + grazing);
}
bool gauss_rule_holds(double apart2, double source_radius2, double grazing, double tolerance) {
  return apart2 * apart2 * tolerance > 16 * source_radius2 * source_radius2 * (1 + grazing);
}
// t = |n_x . n_S| cos_S / cos_x.
double grazing_factor(const Vec3& nx, const Surface& source, double cos_x, double cos_s) {
  return std::fabs(dot(nx, source.normal)) * cos_s / cos_x;
}

}  // namespace

double inner_integral(const Vec3& x, const Vec3& nx, double x_radius, const Surface& source, const Vec3& between,
                      double distance, double tolerance) {
  const double per_distance = 1 / distance;
  const Vec3 d = between * per_distance;
  const double cos_x = dot(nx, d), cos_s = -dot(source.normal, d);
  const double reach = std::max(source.radius, x_radius) * per_distance, apart = distance - x_radius;
  const double apart2 = apart * apart, source_radius2 = source.radius * source.radius;
  // Seen at a grazing angle from x, or x near the source's plane, the source may lie across x's
  // horizon, where the kernel has a kink: the exact integral, unless the source lies wholly in
  // front of x and above its horizon. There the kernel is smooth, but its factor of the height
  // above x's plane, small on average, varies across the source with the rest of the kernel:
  // the centroid's relative error gains about (r_S / d)^2 t, t = |nx . n_S| cos_S / cos_x,
  // and the rules' bounds are tightened by it. In the Cornell box, a floor leaf sees the walls'
  // elements at its floor's level so: 52% of the near pairs' points were taken exactly.
  double grazing = 0;  // t
  if (cos_x <= reach || cos_s <= reach) {
    if (!(cos_x > 0 && cos_s > 0)) return point_to_polygon(x, nx, source);
    for (const Vec3& v : source.shape.vertices())
      if (!(dot(nx, v - x) >= 0)) return point_to_polygon(x, nx, source);
    grazing = grazing_factor(nx, source, cos_x, cos_s);
  }
  if (centroid_rule_holds(apart2, source_radius2, grazing, tolerance))
    return source.area * cos_x * cos_s * per_distance * per_distance / std::numbers::pi;
  if (source.shape.count == 4 && gauss_rule_holds(apart2, source_radius2, grazing, tolerance))
    return source.area * mean_by_rule(source, [&](const Vec3& y) { return point_kernel(x, nx, y, source.normal); });
  return point_to_polygon(x, nx, source);
}

double inner_integral(const Vec3& x, const Vec3& nx, const Surface& source, double tolerance) {
  const Vec3 between = source.centroid - x;
  const double distance = length(between);
  return distance > 0 ? inner_integral(x, nx, 0, source, between, distance, tolerance)
                      : point_to_polygon(x, nx, source);
}

PlaneAxes plane_axes(const Surface& s) {
  const Vec3 u = normalize(s.shape.vertex[1] - s.shape.vertex[0]);
  return {u, cross(s.normal, u)};
}

Monomials quadratic_form_factor(const Surface& e, const Surface& source, const PlaneAxes& axes) {
  // With x = c + (X u + Y v) and r = x - y: the kernel's factor n_E . (y - x) does not vary
  // in E's plane, its factor n_S . r is linear, and 1 / |r|^4 = q^-2 (1 + e)^-2 with
  // e = (2 r0 . delta + |delta|^2) / q, expanded to second order in delta.
  Monomials c{};
  const double a1 = dot(source.normal, axes.u), a2 = dot(source.normal, axes.v);
  for (int k = 0; k < source.shape.count; ++k) {
    const Vec3 r0 = e.centroid - source.mean_node[k];
    const double q = dot(r0, r0), per_q = 1 / q;
    const double along = -dot(e.normal, r0), height = dot(source.normal, r0);
    const double b1 = dot(r0, axes.u) * per_q, b2 = dot(r0, axes.v) * per_q;
    const double factor = source.mean_weight[k] * source.area * along * per_q * per_q / std::numbers::pi;
    c[0] += factor * height;
    c[1] += factor * (a1 - 4 * height * b1);
    c[2] += factor * (a2 - 4 * height * b2);
    c[3] += factor * (height * (12 * b1 * b1 - 2 * per_q) - 4 * a1 * b1);
    c[4] += factor * (24 * height * b1 * b2 - 4 * (a1 * b2 + a2 * b1));
    c[5] += factor * (height * (12 * b2 * b2 - 2 * per_q) - 4 * a2 * b2);
  }
  return c;
}

bool smooth_across(const Surface& e, const Surface& source, double tolerance) {
  const Vec3 between = source.centroid - e.centroid;
  const double distance = length(between), r = e.radius;
  const double size = r / distance, bound = 0.3 * tolerance;
  if (!(size * size * size < bound)) return false;  // most that are not smooth, at the cost of a root
  double e_height = std::numeric_limits<double>::infinity(), source_height = e_height;
  for (const Vec3& v : e.shape.vertices()) e_height = std::min(e_height, dot(source.normal, v - source.centroid));
  for (const Vec3& w : source.shape.vertices()) source_height = std::min(source_height, dot(e.normal, w - e.centroid));
  if (!(e_height > 0 && source_height > 0 && size * size * (size + r / e_height) < bound)) return false;
  const Vec3 d = between / distance;
  const double cos_x = dot(e.normal, d), cos_s = -dot(source.normal, d);
  const double reach = std::max(source.radius, r) / distance, apart = distance - r;
  const double grazing = cos_x <= reach || cos_s <= reach ? grazing_factor(e.normal, source, cos_x, cos_s) : 0;
  const double apart2 = apart * apart, source_radius2 = source.radius * source.radius;
  return source.shape.count == 4 ? gauss_rule_holds(apart2, source_radius2, grazing, tolerance)
                                 : centroid_rule_holds(apart2, source_radius2, grazing, tolerance);
}

namespace {

// The adaptive cubature's cells and regions (unoccluded_form_factor, below).
struct Cell {
  Polygon shape;
  double area, value;  // value: F(x, S_j) at the centroid
  int depth;
  bool touches;  // the source's plane
};
struct Region {
  std::array<Cell, 4> children;
  double estimate, error;
};

// Its lists, kept per thread with their capacity: the row corrections take hundreds of
// thousands of near pairs, and lists made anew for each took 4% of MI's corrections at 20,000
// leaves and 5% of its refinement. Emptied at each use, so no result depends on them.
struct CubatureLists {
  std::vector<Polygon> roots;
  std::vector<Vec3> part;  // of a receiver cut by the source's plane
  std::vector<Region> regions;
  std::vector<std::pair<double, int>> open;
  std::vector<Cell> unsplit;
  void clear() { roots.clear(), part.clear(), regions.clear(), open.clear(), unsplit.clear(); }
};
CubatureLists& cubature_lists() {
  thread_local CubatureLists lists;
  return lists;
}

}  // namespace

UnoccludedFormFactor unoccluded_form_factor(const Surface& receiver, const Surface& source, double tolerance,
                                            int max_depth, int max_evaluations) {
  UnoccludedFormFactor result;
  const double source_radius = source.radius, receiver_radius = receiver.radius;
  const double on_plane = 1e-9 * source_radius;  // rounding: vertices this close lie on the plane
  auto height = [&](const Vec3& v) { return dot(source.normal, v - source.centroid); };
  auto cut_by_the_plane = [&] {
    bool front = false, behind = false;
    for (const Vec3& v : receiver.shape.vertices()) {
      const double h = height(v);
      front |= h > on_plane, behind |= h < -on_plane;
    }
    return front && behind;
  };
  // Far from the source, relative to the receiver's size r, F(x, S_j) is smooth: the midpoint
  // rule's relative error is of order (r / gap)^2, so beyond 2 r / sqrt(tolerance) it is within
  // a quarter of the tolerance (11.5 r at 3e-2; 20 r before, for 30% more evaluations in the
  // row corrections). The gap that counts is to the source's nearest point, not its centroid:
  // that is where F(x, S_j) changes. Measured in form_factor_test.cpp.
  // And F(x, S_j) is proportional to x's height above the source's plane, which varies across a
  // receiver tilted to it by r sin(tilt): its covariance with the rest of the kernel, which
  // varies by the distance, makes the midpoint rule's relative error about
  // sin(tilt) r^2 / (2 gap height), held within a quarter of the tolerance too. A ceiling leaf
  // 9 mm above the plane of a tilted block's face, 314 mm from it, read 3.5% low.
  const Vec3 between = source.centroid - receiver.centroid;
  const double distance = length(between);
  const double above = std::fabs(dot(source.normal, between));
  const double tilted = length(cross(receiver.normal, source.normal)) * receiver_radius * receiver_radius;
  auto far = [&](double gap) {
    return gap > 0 && gap * gap * tolerance > 4 * receiver_radius * receiver_radius &&
           gap * above * tolerance > 2 * tilted;
  };
  // Most pairs are far by the centroids' distance, which bounds the nearest point's from below.
  const double gap = far(distance - source_radius - receiver_radius)
                         ? distance - source_radius - receiver_radius
                         : std::max(0.0, hrad::distance(receiver.centroid, source) - receiver_radius);
  // Cut by the source's plane, F(x, S_j) falls to 0 along the cut, which samples spread over the
  // whole receiver may all miss: only the part in front is integrated, as triangles. A
  // receiver's vertices lie within its radius of its centroid.
  const bool cut = std::fabs(height(receiver.centroid)) <= receiver_radius && cut_by_the_plane();
  if (!cut && far(gap)) {
    result.evaluations = 1;
    result.value =
        inner_integral(receiver.centroid, receiver.normal, receiver_radius, source, between, distance, tolerance);
    return result;
  }
  // Nearer, F(x, S_j) is still smooth over the receiver while the source is a few of its sizes
  // away: x's horizon is the receiver's plane for every x, and the height factor is linear. So
  // a rule exact for cubics (over a quad, 2 x 2 Gauss points) errs by about (r / gap)^4 and,
  // with the tilt, sin(tilt) r^4 / (gap^3 height); one exact for quadratics (over a triangle,
  // three points) by a quarter of (r / gap)^3 and sin(tilt) r^3 / (gap^2 height). Each is held
  // within a quarter of the tolerance, as for one sample. Over random receivers from one to 20
  // of their radii from sources of one to 20 times their size, tilted and just above the
  // source's plane included, the largest errors measured were 0.21 and 0.26 of the quad's
  // terms and 0.27 and 0.22 of the triangle's. Four or three evaluations, where the cubature
  // below takes five to eight. Each point's inner integral is taken as one sample's is.
  const double r2 = receiver_radius * receiver_radius;
  const bool smooth = receiver.shape.count == 4 ? gap * gap * gap * gap * tolerance > 4 * r2 * r2 &&
                                                      gap * gap * gap * above * tolerance > 4 * tilted * r2
                                                : gap * gap * gap * tolerance > r2 * receiver_radius &&
                                                      gap * gap * above * tolerance > tilted * receiver_radius;
  if (!cut && gap > 0 && smooth) {
    auto at = [&](const Vec3& x) {
      const Vec3 to_source = source.centroid - x;
      return inner_integral(x, receiver.normal, 0, source, to_source, length(to_source), tolerance);
    };
    result.evaluations = receiver.shape.count;
    result.value = mean_by_rule(receiver, at);
    return result;
  }

  // Adaptive midpoint cubature with Richardson extrapolation, over the receiver's quadtree or,
  // cut, over the triangles of its part in front.
  CubatureLists& lists = cubature_lists();
  lists.clear();
  auto& roots = lists.roots;
  if (cut) {
    auto& part = lists.part;
    const auto vertices = receiver.shape.vertices();
    for (size_t k = 0; k < vertices.size(); ++k) {
      const Vec3 &a = vertices[k], &b = vertices[(k + 1) % vertices.size()];
      const double ha = height(a), hb = height(b);
      if (ha >= 0) part.push_back(a);
      if ((ha < 0) != (hb < 0)) part.push_back(a + (b - a) * (ha / (ha - hb)));
    }
    for (size_t k = 1; k + 1 < part.size(); ++k) {
      const Polygon piece = make_triangle(part[0], part[k], part[k + 1]);
      if (area(piece) > 0) roots.push_back(piece);
    }
  } else {
    roots.push_back(receiver.shape);
  }
  // Within a receiver's size of the source, F(x, S_j) peaks inside the receiver, and one and four
  // samples can agree by chance (a 200 mm floor sliver 15 mm from a wall read 21% high): the
  // first comparison is of four and 16. Touching the source's plane, as along a shared edge, the
  // peak is at the edge and four and 16 can agree too (a 65 x 236 mm sliver along a wall, 6%
  // high): there, 16 and 64. Only the cells along the edge hold the peak, so only they are held
  // to that depth.
  const bool close = gap < 2 * receiver_radius;
  auto min_depth = [&](const Cell& c) { return std::min(max_depth, close ? (c.touches ? 3 : 2) : 1); };
  auto cell = [&](const Polygon& shape, int depth) {
    ++result.evaluations;
    bool on_the_plane = false;  // matters only close to the source
    if (close)
      for (const Vec3& v : shape.vertices()) on_the_plane |= std::fabs(height(v)) <= on_plane;
    return Cell{shape, area(shape), point_to_polygon(centroid(shape), receiver.normal, source), depth, on_the_plane};
  };
  // A cell whose four children are evaluated: their estimate, and how far it is from the cell's
  // own. The error is held to the tolerance over the whole receiver, the cell that differs most
  // split first, so that near a shared edge or a contact the few cells that hold the peak take
  // the depth. A bound per unit of area instead split every cell along an edge down to
  // max_depth, and the slivers of a cut to rounding: RenderPark's office had 240,000 links of
  // more than 1,024 evaluations each.
  auto& regions = lists.regions;
  auto& open = lists.open;  // (error, region): a heap, the largest first
  auto& unsplit = lists.unsplit;
  double settled = 0;              // the regions at max_depth
  double estimate = 0, error = 0;  // of every region; of those that may be split
  for (const Polygon& p : roots) unsplit.push_back(cell(p, 0));
  auto split = [&](const Cell& c) {
    Region r{{}, 0, 0};
    const auto shapes = subdivide(c.shape);
    double fine = 0;
    for (int k = 0; k < 4; ++k)
      r.children[k] = cell(shapes[k], c.depth + 1), fine += r.children[k].area * r.children[k].value;
    const double coarse = c.area * c.value;
    r.estimate = fine + (fine - coarse) / 3;  // Richardson: the midpoint rule's error is O(h^2)
    r.error = std::fabs(fine - coarse);
    if (c.depth + 1 < min_depth(c)) {
      unsplit.insert(unsplit.end(), r.children.begin(), r.children.end());
      return;
    }
    estimate += r.estimate;
    if (c.depth + 1 >= max_depth) {
      settled += r.estimate;
      return;
    }
    error += r.error;
    open.emplace_back(r.error, static_cast<int>(regions.size()));
    std::push_heap(open.begin(), open.end());
    regions.push_back(r);
  };
  auto split_unsplit = [&] {
    while (!unsplit.empty()) {
      const Cell c = unsplit.back();
      unsplit.pop_back();
      split(c);
    }
  };
  split_unsplit();
  while (!open.empty() && error > tolerance * std::fabs(estimate) && result.evaluations < max_evaluations) {
    std::pop_heap(open.begin(), open.end());
    const Region& worst = regions[open.back().second];
    open.pop_back();
    estimate -= worst.estimate, error -= worst.error;
    unsplit.assign(worst.children.begin(), worst.children.end());
    split_unsplit();
  }
  double integral = settled;
  for (const auto& [e, r] : open) integral += regions[r].estimate;
  result.value = integral / receiver.area;
  return result;
}

FormFactorEstimate estimate_form_factor(const Surface& receiver, const Surface& source, int samples, std::uint64_t key,
                                        const RayCaster* visibility, FormFactorMethod method) {
  RandomStream rng(key);
  auto on_receiver = latin_hypercube(samples, rng);
  auto on_source = latin_hypercube(samples, rng);
  std::vector<double> value(samples);
  std::vector<Segment> segments;
  segments.reserve(samples);
  std::vector<int> segment_sample;
  const AreaMap receiver_map = make_area_map(receiver.shape), source_map = make_area_map(source.shape);
  for (int k = 0; k < samples; ++k) {
    Vec3 x = sample_point(receiver_map, on_receiver[k].first, on_receiver[k].second);
    Vec3 y = sample_point(source_map, on_source[k].first, on_source[k].second);
    double f = point_kernel(x, receiver.normal, y, source.normal);
    if (f == 0) continue;  // facing away: no ray needed
    value[k] = method == FormFactorMethod::point_pairs ? source.area * f : point_to_polygon(x, receiver.normal, source);
    segments.push_back({x, y, receiver.patch, source.patch});
    segment_sample.push_back(k);
  }
  std::vector<std::uint8_t> blocked(segments.size(), 0);
  if (visibility) visibility->occluded(segments, blocked);

  FormFactorEstimate estimate;
  estimate.samples = samples;
  for (size_t s = 0; s < segments.size(); ++s) {
    if (blocked[s])
      value[segment_sample[s]] = 0;
    else
      ++estimate.visible;
  }
  double sum = 0, sum2 = 0;
  for (double v : value) sum += v, sum2 += v * v;
  double mean = sum / samples;
  double variance = samples > 1 ? std::fmax(0.0, (sum2 - samples * mean * mean) / (samples - 1)) : 0;
  estimate.value = mean;
  estimate.standard_error = std::sqrt(variance / samples);
  return estimate;
}

}  // namespace hrad
