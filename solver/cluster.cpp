#include "solver/cluster.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <unordered_map>

#include "solver/form_factor.h"
#include "solver/information.h"
#include "solver/oracle.h"
#include "solver/random.h"
#include "solver/ray_caster.h"

namespace hrad {

namespace {

// A node as a random stream's key: clusters are negative, offset into keys of their own, apart
// from elements'.
std::uint64_t node_key(int node) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(node) + (1LL << 40)); }

Box polygon_bounds(const Polygon& p) {
  Box b;
  for (const Vec3& v : p.vertices()) b.extend(v);
  return b;
}

// A point of a node, area-uniform over its patches for (u, v) uniform in the unit square.
struct NodePoint {
  Vec3 x, normal;
  int patch = -1;
};

class NodeSampler {
 public:
  NodeSampler(const ClusterTree& t, const Hierarchy& h, int node) : t_(t), h_(h) {
    if (is_cluster(node)) {
      const Cluster& c = t.clusters[cluster_index(node)];
      first_ = c.first, count_ = c.count;
    } else {
      element_ = node;
      element_map_ = make_area_map(h.elements[node].surface.shape);
    }
  }

  NodePoint at(double u, double v) const {
    if (element_ >= 0) {
      const Surface& s = h_.elements[element_].surface;
      return {sample_point(element_map_, u, v), s.normal, s.patch};
    }
    // u picks the patch by area, then places within it, so stratified u stays stratified.
    const double from = t_.area_before[first_], to = t_.area_before[first_ + count_];
    const double target = from + u * (to - from);
    const auto begin = t_.area_before.begin() + first_ + 1, end = t_.area_before.begin() + first_ + count_;
    const int k = static_cast<int>(std::upper_bound(begin, end, target) - t_.area_before.begin()) - 1;
    const double below = t_.area_before[k], width = t_.area_before[k + 1] - below;
    u = width > 0 ? std::clamp((target - below) / width, 0.0, 1.0) : 0.5;
    const int patch = t_.order[k];
    const Surface& s = h_.elements[patch].surface;
    return {sample_point(t_.area_map[patch], u, v), s.normal, s.patch};
  }

 private:
  const ClusterTree& t_;
  const Hierarchy& h_;
  int element_ = -1, first_ = 0, count_ = 0;
  AreaMap element_map_;
};

// A point of the node that light can travel to or from x along a line (both cosines positive):
// only such a line says whether something blocks what x exchanges with the node. A line to a
// point behind x's plane runs into whatever x lies on: from the tall block's top, lines to the
// 60% of a wall below the top's plane all ran into the block, and in the closed Cornell box as
// a furnace through clusters the top gathered 7% too little. (u, v) first, then up to 16 draws
// of rng; none where the node hardly faces x.
std::optional<NodePoint> facing_point(const NodeSampler& on, const Vec3& x, const Vec3& normal,
                                      std::pair<double, double> uv, RandomStream& rng) {
  constexpr int tries = 16;
  for (int k = 0; k < tries; ++k) {
    const NodePoint y = k == 0 ? on.at(uv.first, uv.second) : on.at(rng.next(), rng.next());
    if (point_kernel(x, normal, y.x, y.normal) > 0) return y;
  }
  return std::nullopt;
}

// Each patch of a cluster's share of what it exchanges with the other end: its area times its
// inner integral to an element end, F(c_p, E) at its centroid, or for a cluster end its area
// times cos / d^2 toward the cluster's centre; times the visible fraction of `lines` lines from
// points of the patch to points of the other end, as a patch in another's shadow takes none of
// the light (without, the Cornell box's short block had a face 20% too bright with MI). By
// area where no patch faces the other end or none sees it.
std::vector<PatchShare> orientation_shares(const ClusterTree& t, const Hierarchy& h, int cluster, int other, int lines,
                                           std::uint64_t seed, const RayCaster& caster, int& rays) {
  const Cluster& c = t.clusters[cluster_index(cluster)];
  std::vector<PatchShare> shares(c.count);
  const Box b = node_bounds(t, h, other);
  const Vec3 centre = (b.lower + b.upper) * 0.5;
  const NodeSampler on_other(t, h, other);
  std::vector<Segment> segments;
  std::vector<int> of_share;
  for (int k = 0; k < c.count; ++k) {
    const int patch = t.order[c.first + k];
    const Surface& p = h.elements[patch].surface;
    double w = 0;
    if (!is_cluster(other)) {
      const Surface& e = h.elements[other].surface;
      if (dot(p.centroid - e.centroid, e.normal) > 0) w = p.area * point_to_polygon(p.centroid, p.normal, e);
    } else {
      const Vec3 d = centre - p.centroid;
      const double d2 = dot(d, d);
      if (d2 > 0) w = p.area * std::max(0.0, dot(d, p.normal)) / (d2 * std::sqrt(d2));
    }
    shares[k] = {patch, static_cast<float>(w)};
    if (!(w > 0)) continue;
    RandomStream rng(stream_key(seed, static_cast<std::uint64_t>(patch), node_key(other), 5));
    const auto from = latin_hypercube(lines, rng), to = latin_hypercube(lines, rng);
    for (int l = 0; l < lines; ++l) {
      const Vec3 x = sample_point(t.area_map[patch], from[l].first, from[l].second);
      if (const auto y = facing_point(on_other, x, p.normal, to[l], rng)) {
        segments.push_back({x, y->x, patch, y->patch});
        of_share.push_back(k);
      }
    }
  }
  std::vector<std::uint8_t> blocked(segments.size());
  caster.occluded(segments, blocked);
  rays += static_cast<int>(segments.size());
  std::vector<int> visible(c.count, 0), cast(c.count, 0);
  for (size_t k = 0; k < segments.size(); ++k) visible[of_share[k]] += !blocked[k], ++cast[of_share[k]];
  double total = 0;
  for (int k = 0; k < c.count; ++k) {
    if (cast[k] > 0) shares[k].share = static_cast<float>(shares[k].share * visible[k] / cast[k]);
    total += shares[k].share;
  }
  for (PatchShare& s : shares)
    s.share =
        total > 0 ? static_cast<float>(s.share / total) : static_cast<float>(h.elements[s.patch].surface.area / c.area);
  std::erase_if(shares, [](const PatchShare& s) { return s.share == 0; });
  return shares;
}

}  // namespace

double node_area(const ClusterTree& t, const Hierarchy& h, int node) {
  return is_cluster(node) ? t.clusters[cluster_index(node)].area : h.elements[node].surface.area;
}

Box node_bounds(const ClusterTree& t, const Hierarchy& h, int node) {
  return is_cluster(node) ? t.clusters[cluster_index(node)].bounds : polygon_bounds(h.elements[node].surface.shape);
}

double node_radius(const ClusterTree& t, const Hierarchy& h, int node) {
  return is_cluster(node) ? t.clusters[cluster_index(node)].radius : node_bounds(t, h, node).diagonal() / 2;
}

const Rgb& node_radiosity(const ClusterTree& t, const Hierarchy& h, int node) {
  return is_cluster(node) ? t.clusters[cluster_index(node)].radiosity : h.elements[node].radiosity;
}

const Surface* node_polygon(const ClusterTree& t, const Hierarchy& h, int node) {
  if (!is_cluster(node)) return &h.elements[node].surface;
  const Cluster& c = t.clusters[cluster_index(node)];
  return c.flat ? &c.outline : nullptr;
}

namespace {
// The radius that a link's ends must be apart by: that of its larger end without a polygon.
double separating_radius(const ClusterTree& t, const Hierarchy& h, int receiver, int source) {
  double r = 0;
  for (int node : {receiver, source})
    if (!node_polygon(t, h, node)) r = std::max(r, t.clusters[cluster_index(node)].radius);
  return r;
}

bool emitting_cluster(const ClusterTree& t, int node) {
  return is_cluster(node) && t.clusters[cluster_index(node)].emits;
}
}  // namespace

bool well_separated(const ClusterTree& t, const Hierarchy& h, int receiver, int source) {
  if (receiver == source || emitting_cluster(t, source)) return false;
  const double r = separating_radius(t, h, receiver, source);
  if (r == 0) return true;
  const Box a = node_bounds(t, h, receiver), b = node_bounds(t, h, source);
  double gap2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({0.0, axis(b.lower, k) - axis(a.upper, k), axis(a.lower, k) - axis(b.upper, k)});
    gap2 += g * g;
  }
  return gap2 >= r * r;
}

int end_to_separate(const ClusterTree& t, const Hierarchy& h, int receiver, int source) {
  auto keeps_close = [&](int node, bool is_source) {
    return is_cluster(node) && (!node_polygon(t, h, node) || (is_source && emitting_cluster(t, node)));
  };
  const bool r = keeps_close(receiver, false) || receiver == source, s = keeps_close(source, true);
  if (r && s) return node_radius(t, h, receiver) >= node_radius(t, h, source) ? receiver : source;
  return r ? receiver : source;
}

namespace {

struct Plane {
  Vec3 normal;
  double offset = 0;  // dot(normal, x) for x in it
};

std::optional<Plane> plane_of(const ClusterTree& t, const Hierarchy& h, int node) {
  if (!is_cluster(node)) {
    const Surface& s = h.elements[node].surface;
    return Plane{s.normal, dot(s.normal, s.centroid)};
  }
  const Cluster& c = t.clusters[cluster_index(node)];
  if (!c.planar) return std::nullopt;
  return Plane{c.plane_normal, c.plane_offset};
}

// Whether some point of a node lies ahead of a plane: of an element's polygon; of a cluster's
// bounds, unless the cluster lies in that very plane (a tilted wall's pieces have bounds that
// stick out of it on both sides).
bool partly_ahead(const ClusterTree& t, const Hierarchy& h, int node, const Plane& plane) {
  const double tolerance = plane_tolerance * node_radius(t, h, node);
  if (!is_cluster(node)) {
    for (const Vec3& v : h.elements[node].surface.shape.vertices())
      if (dot(v, plane.normal) - plane.offset > tolerance) return true;
    return false;
  }
  const Cluster& c = t.clusters[cluster_index(node)];
  if (c.planar) {
    const double along = dot(c.plane_normal, plane.normal);
    if (std::abs(along) > 1 - 1e-12 && std::abs(along * c.plane_offset - plane.offset) <= tolerance) return false;
  }
  const Box& b = c.bounds;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 x{corner & 1 ? b.upper.x : b.lower.x, corner & 2 ? b.upper.y : b.lower.y,
                 corner & 4 ? b.upper.z : b.lower.z};
    if (dot(x, plane.normal) - plane.offset > tolerance) return true;
  }
  return false;
}

// Whether some patch of a cluster has part of the other node ahead of its plane: one whose
// patches all face away from the other exchanges nothing with it (in RenderPark's office, a
// fifth of the links with a cluster end that carried nothing).
bool some_patch_faces(const ClusterTree& t, const Hierarchy& h, int cluster, int other) {
  const Cluster& c = t.clusters[cluster_index(cluster)];
  for (int k = c.first; k < c.first + c.count; ++k) {
    const Surface& p = h.elements[t.order[k]].surface;
    if (partly_ahead(t, h, other, {p.normal, dot(p.normal, p.centroid)})) return true;
  }
  return false;
}

}  // namespace

bool nodes_can_interact(const ClusterTree& t, const Hierarchy& h, int receiver, int source) {
  for (auto [node, other] : {std::pair{receiver, source}, std::pair{source, receiver}}) {
    if (const auto plane = plane_of(t, h, node); plane && !partly_ahead(t, h, other, *plane)) return false;
    if (is_cluster(node) && !some_patch_faces(t, h, node, other)) return false;
  }
  return true;
}

LinkSamples sample_nodes(const ClusterTree& t, const Hierarchy& h, int receiver, int source, int points,
                         int lines_per_point, std::uint64_t seed, const RayCaster& caster, bool with_visibility) {
  LinkSamples s;
  s.points = points;
  s.lines_per_point = lines_per_point;
  const int n = points * lines_per_point;
  s.kernel.assign(n, 0);
  s.point_to_source.assign(points, 0);
  RandomStream rng(stream_key(seed, node_key(receiver), node_key(source), 2));
  const NodeSampler on_receiver(t, h, receiver), on_source(t, h, source);
  const auto receiver_uv = latin_hypercube(points, rng);
  const auto source_uv = latin_hypercube(n, rng);
  std::vector<Segment> segments;
  std::vector<int> line_of_segment;
  double unoccluded = 0;
  for (int p = 0; p < points; ++p) {
    const NodePoint x = on_receiver.at(receiver_uv[p].first, receiver_uv[p].second);
    for (int l = 0; l < lines_per_point; ++l) {
      const int line = p * lines_per_point + l;
      const NodePoint y = on_source.at(source_uv[line].first, source_uv[line].second);
      const double f = point_kernel(x.x, x.normal, y.x, y.normal);
      if (f == 0) continue;
      unoccluded += f;
      s.kernel[line] = f;
      segments.push_back({x.x, y.x, x.patch, y.patch});
      line_of_segment.push_back(line);
    }
  }
  std::vector<std::uint8_t> blocked(segments.size());
  if (with_visibility) {
    caster.occluded(segments, blocked);
    s.rays = static_cast<int>(segments.size());
  }
  for (size_t k = 0; k < segments.size(); ++k)
    if (blocked[k]) s.kernel[line_of_segment[k]] = 0;
  double visible = 0;
  for (double f : s.kernel) visible += f;
  s.visibility = unoccluded > 0 ? visible / unoccluded : 1;
  const double source_area = node_area(t, h, source);
  s.unoccluded = n > 0 ? source_area * unoccluded / n : 0;
  for (int p = 0; p < points; ++p) {
    double sum = 0;
    for (int l = 0; l < lines_per_point; ++l) sum += s.kernel[p * lines_per_point + l];
    s.point_to_source[p] = source_area * sum / lines_per_point;
  }
  return s;
}

double cluster_oracle_factor(const Oracle& oracle, const ClusterTree& t, const Hierarchy& h, int receiver, int source,
                             double total_area, int transport_samples, std::uint64_t seed, const RayCaster& caster,
                             int* rays) {
  const OracleSampling asked = oracle.sampling();
  // Between two polygons, as between elements: point pairs' kernel is unbounded where they meet.
  const Surface *r = node_polygon(t, h, receiver), *s = node_polygon(t, h, source);
  const bool polygons = r && s;
  LinkSamples samples;
  if (asked.points > 0 || !polygons) {
    const OracleSampling sampling = asked.points > 0 ? asked : OracleSampling{transport_samples, 1};
    samples =
        sample_nodes(t, h, receiver, source, sampling.points, sampling.lines_per_point, seed, caster, asked.points > 0);
  }
  if (rays) *rays += samples.rays;
  return oracle.geometric_factor({.receiver_area = node_area(t, h, receiver),
                                  .source_area = node_area(t, h, source),
                                  .total_area = total_area,
                                  .cheap_form_factor = polygons ? cheap_form_factor(*r, *s) : samples.unoccluded,
                                  .samples = samples});
}

int child_holding(const ClusterTree& t, int node, int patch) {
  const int at = t.position[patch];
  for (int child : t.clusters[cluster_index(node)].children) {
    if (!is_cluster(child)) {
      if (child == patch) return child;
      continue;
    }
    const Cluster& c = t.clusters[cluster_index(child)];
    if (at >= c.first && at < c.first + c.count) return child;
  }
  return -1;  // not below node
}

ClusterTransport cluster_transport(const ClusterTree& t, const Hierarchy& h, int receiver, int source, int points,
                                   std::uint64_t seed, const RayCaster& caster, double tolerance) {
  ClusterTransport result;
  const Surface *receiver_polygon = node_polygon(t, h, receiver), *source_polygon = node_polygon(t, h, source);
  if (receiver_polygon && source_polygon) {
    // As between elements (Refiner::ensure_transport): the unoccluded form factor integrated to
    // `tolerance`, times the visible fraction of lines between the polygons. The points' mean
    // inner integral below varies by tens of per cent where two polygons meet.
    const LinkSamples samples =
        sample_link(*receiver_polygon, receiver, *source_polygon, source, points, 1, seed, caster);
    result.visibility = samples.visibility;
    result.kernel = samples.kernel;
    result.rays = samples.rays;
    if (samples.visibility > 0)
      result.form_factor =
          unoccluded_form_factor(*receiver_polygon, *source_polygon, tolerance, 6, solver_evaluations).value *
          samples.visibility;
  } else if (!receiver_polygon && !source_polygon) {
    RandomStream rng(stream_key(seed, node_key(receiver), node_key(source), 4));
    const NodeSampler on_receiver(t, h, receiver), on_source(t, h, source);
    const auto receiver_uv = latin_hypercube(points, rng), source_uv = latin_hypercube(points, rng);
    std::vector<Segment> segments;
    std::vector<NodePoint> x(points), y(points);
    result.kernel.assign(points, 0);
    double unoccluded = 0;
    for (int p = 0; p < points; ++p) {
      x[p] = on_receiver.at(receiver_uv[p].first, receiver_uv[p].second);
      y[p] = on_source.at(source_uv[p].first, source_uv[p].second);
      result.kernel[p] = point_kernel(x[p].x, x[p].normal, y[p].x, y[p].normal);
      unoccluded += result.kernel[p];
      segments.push_back({x[p].x, y[p].x, x[p].patch, y[p].patch});
    }
    std::vector<std::uint8_t> blocked(segments.size());
    caster.occluded(segments, blocked);
    result.rays = points;
    double visible = 0;
    for (int p = 0; p < points; ++p) {
      if (blocked[p]) result.kernel[p] = 0;
      if (result.kernel[p] == 0) continue;
      visible += result.kernel[p];
    }
    result.visibility = unoccluded > 0 ? visible / unoccluded : 1;
    result.form_factor = points > 0 ? node_area(t, h, source) * visible / points : 0;
  } else {
    // Points on one end, the other's polygon (an element's, or a flat cluster's outline)
    // integrated exactly from each, less what lines from them find blocked (BlockedLines:
    // directions uniform in the solid angle the polygon subtends, each blocked one its share of
    // the inner integral). Unbiased, and exact where nothing blocks. A visible fraction of one
    // line per point to a point uniform on the polygon instead weighs its far parts as its near
    // ones, and counted lines that no light could take
    // (Clusters.ABlocksLinkToAWallCountsOnlyLinesThatLightCouldTake). The polygon is the
    // source's where it has one; else the receiver's, by reciprocity.
    const bool polygon_receives = !source_polygon;
    const int sampled = polygon_receives ? source : receiver, polygon = polygon_receives ? receiver : source;
    const Surface& e = polygon_receives ? *receiver_polygon : *source_polygon;
    // Keyed as when the sampled end was always a cluster and the polygon an element's: scenes
    // without flat clusters solve as they did, to every digit.
    RandomStream rng(stream_key(seed, static_cast<std::uint64_t>(cluster_index(sampled)), polygon, 3));
    const NodeSampler on_sampled(t, h, sampled), on_polygon(t, h, polygon);
    const auto sampled_uv = latin_hypercube(points, rng), polygon_uv = latin_hypercube(points, rng);
    std::map<int, std::vector<Vec3>> by_patch;  // the points that face the polygon, by patch
    // The kernel samples of the information measures: F(x, y) V to a point uniform on the
    // polygon, whose kernel is 0 where light cannot pass, with a line only where it is not.
    std::vector<Segment> segments;
    std::vector<std::size_t> sample_of_segment;
    double unoccluded = 0;
    for (int p = 0; p < points; ++p) {
      const NodePoint x = on_sampled.at(sampled_uv[p].first, sampled_uv[p].second);
      // One-sided: a point behind the polygon's plane exchanges nothing with it (point_to_polygon
      // would count the polygon's back as its front).
      if (dot(x.x - e.centroid, e.normal) <= 0) continue;
      const double f = point_to_polygon(x.x, x.normal, e);
      if (!(f > 0)) continue;
      unoccluded += f;
      by_patch[x.patch].push_back(x.x);
      const NodePoint y = on_polygon.at(polygon_uv[p].first, polygon_uv[p].second);
      result.kernel.push_back(point_kernel(x.x, x.normal, y.x, y.normal));
      if (result.kernel.back() > 0) {
        segments.push_back({x.x, y.x, x.patch, y.patch});
        sample_of_segment.push_back(result.kernel.size() - 1);
      }
    }
    // Per patch, BlockedLines gives the mean blocked part over its points.
    BlockedLines lines;
    std::vector<double> points_of_patch;
    for (const auto& [patch, x] : by_patch) {
      lines.add(h.elements[patch].surface, patch, x, e, polygon, stream_key(seed, node_key(sampled), 7),
                static_cast<int>(points_of_patch.size()));
      points_of_patch.push_back(static_cast<double>(x.size()));
    }
    std::vector<double> mean_blocked(by_patch.size(), 0);
    result.rays = static_cast<int>(lines.cast(caster, mean_blocked));
    const double blocked = std::inner_product(mean_blocked.begin(), mean_blocked.end(), points_of_patch.begin(), 0.0);
    const double visible = std::clamp(unoccluded - blocked, 0.0, unoccluded);
    result.visibility = unoccluded > 0 ? visible / unoccluded : 1;
    std::vector<std::uint8_t> hidden(segments.size());
    caster.occluded(segments, hidden);
    result.rays += static_cast<int>(segments.size());
    for (size_t k = 0; k < segments.size(); ++k)
      if (hidden[k]) result.kernel[sample_of_segment[k]] = 0;
    result.kernel.resize(points, 0);  // the points that see none of the polygon count as 0
    const double from_sampled = points > 0 ? visible / points : 0;  // F(sampled, polygon)
    result.form_factor = polygon_receives ? from_sampled * node_area(t, h, sampled) / e.area : from_sampled;
  }
  // Four lines a patch: a shadow's edge is then placed to a quarter of the patch.
  // Only where the other end is too large to weigh the leaves by (ClusterLeafLight).
  constexpr int share_lines = 4;
  auto weighed = [&](int node) {
    return node_polygon(t, h, node) || t.clusters[cluster_index(node)].count <= weighed_patches;
  };
  if (is_cluster(receiver) && !weighed(source))
    result.receiving = orientation_shares(t, h, receiver, source, share_lines, seed, caster, result.rays);
  if (is_cluster(source) && !weighed(receiver))
    result.sending = orientation_shares(t, h, source, receiver, share_lines, seed, caster, result.rays);
  return result;
}

namespace {

// The leaves below element e, depth first.
void leaves_below(const Hierarchy& h, int e, std::vector<int>& out) {
  std::vector<int> open{e};
  while (!open.empty()) {
    const int x = open.back();
    open.pop_back();
    if (h.elements[x].is_leaf())
      out.push_back(x);
    else
      for (int c = 0; c < 4; ++c) open.push_back(h.elements[x].first_child + c);
  }
}

// One end's leaves and their weights for a link: per unit of the end (the element, or each
// patch of a cluster with its share), each leaf's area times its inner integral to the other
// end's polygons (times its lines' visible fraction where the link is partly visible),
// normalised over the unit. `receiving`: as irradiance per unit of the link's (the unit's
// factor is its irradiance over the link's); else as weights of the radiosity carried.
struct LeafWeighing {
  const ClusterTree& t;
  const Hierarchy& h;
  const RayCaster& caster;
  double tolerance;
  std::uint64_t seed;
  int max_patches;

  // What a leaf's lines found: its inner integral to the polygons they went to, what its lines
  // stand for, blocked and in all, and its visible fraction (no lines: -1).
  struct Seen {
    double unoccluded = 0, blocked = 0, lines = 0, fraction = -1;
  };

  // Scales each patch's leaves that lines saw to the patch's visible fraction from all their
  // lines together (weighed by the leaves' areas): a leaf's 4 lines give its visible fraction
  // as a ratio, which few lines bias up where most is hidden (a block's face behind the tall
  // block sent the back wall 40% more than its share, and its top too little). The leaves keep
  // their own ratios' shape; leaves without lines take their patch's fraction.
  void keep_patch_totals(const std::vector<int>& leaves, std::vector<double>& weight,
                         const std::vector<Seen>& seen) const {
    // A patch's leaves are consecutive: leaves_below gathers each element's in turn.
    auto patch_of = [&](size_t i) { return h.elements[leaves[i]].surface.patch; };
    for (size_t first = 0, last = 0; first < leaves.size(); first = last) {
      double unoccluded = 0, blocked = 0, lines = 0, shaped = 0;
      for (last = first; last < leaves.size() && patch_of(last) == patch_of(first); ++last) {
        if (seen[last].fraction < 0) continue;
        const double a = h.elements[leaves[last]].surface.area;
        unoccluded += a * seen[last].unoccluded;
        blocked += a * seen[last].blocked;
        lines += a * seen[last].lines;
        shaped += a * seen[last].unoccluded * seen[last].fraction;
      }
      if (!(unoccluded > 0 && lines > 0)) continue;
      const double visible = unoccluded * (1 - blocked / lines);
      for (size_t i = first; i < last; ++i)
        weight[i] *= seen[i].fraction >= 0 && shaped > 0 ? seen[i].fraction * visible / shaped : visible / unoccluded;
    }
  }

  void operator()(const Link& l, bool receiving, const std::vector<PatchShare>& shares, int lines,
                  std::vector<std::pair<int, float>>& out, int& rays) const {
    const int end = receiving ? l.receiver : l.source, other = receiving ? l.source : l.receiver;
    std::vector<std::pair<const Surface*, int>> polygons;  // with their nodes
    if (const Surface* whole = node_polygon(t, h, other)) {
      polygons.emplace_back(whole, other);
    } else if (const Cluster& c = t.clusters[cluster_index(other)]; c.count <= max_patches) {
      for (int k = c.first; k < c.first + c.count; ++k)
        polygons.emplace_back(&h.elements[t.order[k]].surface, t.order[k]);
    }
    // Units that keep their part: the end as a whole where the leaves can be weighed by the
    // other end's polygons; else each patch of a cluster end with its share, by area within.
    std::vector<std::pair<std::vector<int>, double>> units;  // (elements whose leaves form it, its factor)
    if (!is_cluster(end)) {
      units.push_back({{end}, 1.0});
    } else if (const Cluster& c = t.clusters[cluster_index(end)]; !polygons.empty()) {
      units.push_back({std::vector<int>(t.order.begin() + c.first, t.order.begin() + c.first + c.count), 1.0});
    } else {
      for (const PatchShare& s : shares)
        units.push_back({{s.patch}, receiving ? c.area * s.share / h.elements[s.patch].surface.area : s.share});
    }
    const bool partly_visible = l.visibility > 0 && l.visibility < 1 && lines > 0;
    // Without lines (the solves that guide refinement), a flat cluster's leaves take and give
    // alike, as an element's do before its rows are corrected (rows.h): they all face one way.
    // (An element end's too made no difference that three seeds could tell on the Cornell box,
    // nor in the office's time.)
    const bool alike = lines == 0 && is_cluster(end) && t.clusters[cluster_index(end)].flat;
    std::vector<int> leaves;
    std::vector<double> weight, to_polygon, blocked, all_lines;
    std::vector<Seen> seen;
    std::vector<std::vector<Vec3>> points_to(polygons.size());
    BlockedLines lines_to;
    for (const auto& [unit, factor] : units) {
      leaves.clear();
      for (int e : unit) leaves_below(h, e, leaves);
      weight.assign(leaves.size(), 1);
      seen.assign(leaves.size(), {});
      for (size_t i = 0; i < leaves.size() && !polygons.empty() && leaves.size() > 1 && !alike; ++i) {
        const Surface& y = h.elements[leaves[i]].surface;
        to_polygon.assign(polygons.size(), 0);
        double w = 0;
        for (size_t q = 0; q < polygons.size(); ++q) {
          const Surface& polygon = *polygons[q].first;
          if (dot(y.centroid - polygon.centroid, polygon.normal) > 0)
            w += to_polygon[q] = inner_integral(y.centroid, y.normal, polygon, tolerance);
        }
        weight[i] = w;
        if (!(w > 0) || !partly_visible) continue;
        // The visible part by lines in directions uniform in the solid angle of each polygon
        // (BlockedLines), which weigh its parts by their form factor: lines to points uniform
        // on it made a block's face behind the tall block send a third more of the light a
        // cluster carried to the back wall than it does. The lines go to the polygons by their
        // inner integrals, stratified.
        RandomStream rng(stream_key(seed, static_cast<std::uint64_t>(leaves[i]), node_key(other), 6));
        const auto from = latin_hypercube(lines, rng);
        const AreaMap on_leaf = make_area_map(y.shape);
        for (auto& p : points_to) p.clear();
        double below = 0;
        for (int j = 0, q = 0; j < lines; ++j) {
          const double share = (j + 0.5) / lines * w;
          while (q + 1 < static_cast<int>(polygons.size()) && below + to_polygon[q] < share) below += to_polygon[q++];
          points_to[q].push_back(sample_point(on_leaf, from[j].first, from[j].second));
        }
        for (size_t q = 0; q < polygons.size(); ++q)
          if (!points_to[q].empty())
            lines_to.add(y, leaves[i], points_to[q], *polygons[q].first, polygons[q].second,
                         stream_key(seed, node_key(other), 6), static_cast<int>(q));
        blocked.assign(polygons.size(), 0);
        all_lines.assign(polygons.size(), 0);
        rays += static_cast<int>(lines_to.cast(caster, blocked, all_lines));
        // The leaf's visible fraction: each polygon's as the ratio of its lines' weights.
        Seen& mine = seen[i];
        double visible = 0;
        for (size_t q = 0; q < polygons.size(); ++q)
          if (all_lines[q] > 0) {
            mine.unoccluded += to_polygon[q];
            mine.blocked += blocked[q];
            mine.lines += all_lines[q];
            visible += to_polygon[q] * (1 - blocked[q] / all_lines[q]);
          }
        if (mine.unoccluded > 0) mine.fraction = visible / mine.unoccluded;
      }
      if (partly_visible) keep_patch_totals(leaves, weight, seen);
      double area = 0, weighted = 0;
      for (size_t i = 0; i < leaves.size(); ++i) {
        area += h.elements[leaves[i]].surface.area;
        weighted += h.elements[leaves[i]].surface.area * weight[i];
      }
      if (!(weighted > 0)) weight.assign(leaves.size(), 1), weighted = area;
      for (size_t i = 0; i < leaves.size(); ++i) {
        if (!(weight[i] > 0)) continue;
        const double a = h.elements[leaves[i]].surface.area;
        out.emplace_back(leaves[i], static_cast<float>(receiving ? factor * weight[i] * area / weighted
                                                                 : factor * a * weight[i] / weighted));
      }
    }
  }
};

}  // namespace

void set_cluster_transport(ClusterLink& link, const ClusterTree& t, const Hierarchy& h, int samples, std::uint64_t seed,
                           const RayCaster& caster, double total_area, double tolerance) {
  Link& l = link.link;
  ClusterTransport transport = cluster_transport(t, h, l.receiver, l.source, samples, seed, caster, tolerance);
  l.form_factor = transport.form_factor;
  l.visibility = transport.visibility;
  const LinkInformation info = link_information(l.form_factor, transport.kernel, node_area(t, h, l.receiver),
                                                node_area(t, h, l.source), total_area);
  l.entropy = static_cast<float>(info.entropy);
  l.mutual_information = static_cast<float>(info.mutual_information);
  l.delta = static_cast<float>(info.delta);
  l.has_transport = true;
  link.points = samples;
  PatchShares shares;
  if (is_cluster(l.receiver)) shares.receiving = std::move(transport.receiving);
  if (is_cluster(l.source)) shares.sending = std::move(transport.sending);
  link.shares = shares.receiving.empty() && shares.sending.empty()
                    ? nullptr
                    : std::make_shared<const PatchShares>(std::move(shares));
}

namespace {
// One side of a ClusterLeafLight: the receiving entries (0) or the sending ones (1).
struct LightSide {
  std::vector<std::size_t>& first;
  std::vector<int>& leaf;
  std::vector<float>& factor;
};
LightSide side(ClusterLeafLight& light, int s) {
  return s == 1 ? LightSide{light.sent_first, light.sent_leaf, light.sent_factor}
                : LightSide{light.first, light.leaf, light.factor};
}
}  // namespace

ReceivedLight received_light(const ClusterTree& t, const Hierarchy& h) {
  ReceivedLight r;
  r.by_element.resize(h.elements.size());
  for (size_t e = h.elements.size(); e-- > 0;) {  // children follow their parents
    const Element& el = h.elements[e];
    if (el.is_leaf()) {
      r.by_element[e] = el.irradiance * el.surface.area;
    } else {
      for (int c = el.first_child; c < el.first_child + 4; ++c) r.by_element[e] += r.by_element[static_cast<size_t>(c)];
    }
  }
  r.before.resize(t.order.size() + 1);
  for (size_t k = 0; k < t.order.size(); ++k)
    r.before[k + 1] = r.before[k] + r.by_element[static_cast<size_t>(t.order[k])];
  return r;
}

Rgb received_by(const ClusterTree& t, const ReceivedLight& r, int node) {
  if (!is_cluster(node)) return r.by_element[static_cast<size_t>(node)];
  const Cluster& c = t.clusters[static_cast<size_t>(cluster_index(node))];
  return r.before[static_cast<size_t>(c.first + c.count)] - r.before[static_cast<size_t>(c.first)];
}

double share_of_light(const ClusterTree& t, const Hierarchy& h, const ReceivedLight& r, const Link& l) {
  const Rgb brought = node_radiosity(t, h, l.source) * (l.form_factor * node_area(t, h, l.receiver));
  const Rgb got = received_by(t, r, l.receiver);
  double share = 0;
  for (double Rgb::*c : {&Rgb::r, &Rgb::g, &Rgb::b})
    if (got.*c > 0) share = std::max(share, brought.*c / got.*c);
  return share;
}

int share_scale(double share) {
  int scale = 1;
  while (2 * scale <= max_share_scale && 2 * scale <= 1 + 512 * share) scale *= 2;
  return scale;
}

ClusterLeafLight cluster_leaf_light(const ClusterTree& t, const Hierarchy& h, const std::vector<ClusterLink>& links,
                                    const RayCaster& caster, double tolerance, int lines, std::uint64_t seed,
                                    int max_source_patches, const StopToken& stop, ClusterLeafLight* previous) {
  const int n = static_cast<int>(links.size());
  // The leaves below each element and each cluster.
  const std::vector<int> below = leaf_counts(h);
  std::vector<int> before(t.order.size() + 1, 0);  // the leaves below order[0 .. k)
  for (size_t k = 0; k < t.order.size(); ++k) before[k + 1] = before[k] + below[static_cast<size_t>(t.order[k])];
  auto leaves_below_node = [&](int node) {
    if (!is_cluster(node)) return below[static_cast<size_t>(node)];
    const Cluster& c = t.clusters[static_cast<size_t>(cluster_index(node))];
    return before[static_cast<size_t>(c.first + c.count)] - before[static_cast<size_t>(c.first)];
  };
  // Only a solve with lines reads what the leaves received.
  const ReceivedLight received = lines > 0 ? received_light(t, h) : ReceivedLight{};
  // A leaf's few lines give its visible fraction as a coarse ratio, whose noise becomes the
  // leaf's where the link brings much of its light: the receiving leaves take from half of
  // `lines` (where a link is one of hundreds that light them, whose noise averages out) to 16
  // times as many. With 4 everywhere, the Cornell box's ceiling, lit mostly by a few links with
  // a cluster end, read 4.2% off with RS, against 1.7% without clustering; 2.3% with these and
  // the transport's points by the same share (Refiner::complete_cluster_transport).
  // Where a leaf is lit by a hundred links with a cluster end or more on average, as in
  // RenderPark's office (610 at 19,000 leaves), the noise of those that bring little of its
  // light averages out, and they take half of `lines`; the Cornell box's leaves are lit by a
  // few (1.7 with IS, 3.3 with RS at 5,000 leaves), and there half of them took IS from 1.59%
  // to 1.64% over six seeds (1.48% without clustering).
  std::size_t lit = 0;  // (link, leaf below its receiver) pairs
  if (lines > 0)
    for (const ClusterLink& link : links) lit += static_cast<std::size_t>(leaves_below_node(link.link.receiver));
  const std::size_t all_leaves = static_cast<std::size_t>(before[t.order.size()]);
  const int fewest = lit >= 100 * all_leaves ? (lines + 1) / 2 : lines;
  auto receiving_lines = [&](const Link& l) {
    return lines > 0 ? fewest * share_scale(share_of_light(t, h, received, l)) : 0;
  };
  auto key = [](int receiver, int source) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(receiver)) << 32 | static_cast<std::uint32_t>(source);
  };
  std::unordered_map<std::uint64_t, int> before_index;
  if (previous && previous->lines == lines) {
    before_index.reserve(previous->receiver.size());
    for (size_t j = 0; j < previous->receiver.size(); ++j)
      before_index.emplace(key(previous->receiver[j], previous->source[j]), static_cast<int>(j));
  }

  // A link whose ends have as many leaves below them as at the previous solve, and whose
  // visibility is the same, keeps its entries; the others are weighed anew.
  ClusterLeafLight light;
  light.lines = lines;
  light.receiver.resize(n), light.source.resize(n), light.visibility.resize(n);
  light.receiver_leaves.resize(n), light.source_leaves.resize(n), light.receiving_lines.resize(n);
  std::vector<int> from(n, -1);  // per link: j >= 0, kept from previous link j; -1, weighed anew
  tbb::parallel_for(0, n, [&](int k) {
    const Link& l = links[k].link;
    light.receiver[k] = l.receiver, light.source[k] = l.source, light.visibility[k] = l.visibility;
    light.receiver_leaves[k] = leaves_below_node(l.receiver), light.source_leaves[k] = leaves_below_node(l.source);
    light.receiving_lines[k] = receiving_lines(l);
    const auto found = before_index.find(key(l.receiver, l.source));
    if (found == before_index.end()) return;
    const int j = found->second;
    if (previous->receiver_leaves[j] == light.receiver_leaves[k] &&
        previous->source_leaves[j] == light.source_leaves[k] && previous->visibility[j] == l.visibility &&
        previous->receiving_lines[j] == light.receiving_lines[k])
      from[k] = j;
  });
  // A link that delivers nothing (its lines found it wholly hidden: most of those in RenderPark's
  // office) lights no leaf and carries no leaf's light.
  auto dark = [&](int k) { return links[k].link.form_factor == 0; };
  // Per link, its entries receiving (0) and sending (1): a link kept has as many as before, one
  // weighed anew writes its own straight to a slot of one per leaf below its end, closed up
  // after (a vector per link that held them until they were copied left a furnished box's solve
  // 80 MB of freed memory that the allocator kept).
  std::array<std::vector<std::size_t>, 2> count{std::vector<std::size_t>(n, 0), std::vector<std::size_t>(n, 0)};
  for (int k = 0; k < n; ++k)
    if (from[k] >= 0)
      for (int s : {0, 1}) count[s][k] = side(*previous, s).first[from[k] + 1] - side(*previous, s).first[from[k]];
  auto slot_size = [&](int s, int k) -> std::size_t {
    if (from[k] >= 0) return count[s][k];
    if (dark(k)) return 0;
    return static_cast<std::size_t>(s == 0 ? light.receiver_leaves[k] : light.source_leaves[k]);
  };
  // A refinement removes links and appends new ones, so the links kept follow the previous
  // solve's order: its arrays are then taken over, the kept entries moved down within them and
  // out again to their slots, instead of copied to new arrays (both at once were the larger
  // part of a cut box's peak memory).
  int last_kept = -1;
  bool in_order = true;
  for (int k = 0; k < n; ++k) {
    if (from[k] < 0) continue;
    in_order = in_order && from[k] > last_kept;
    last_kept = from[k];
  }
  const bool take_over = last_kept >= 0 && in_order;
  for (int s : {0, 1}) {
    const LightSide mine = side(light, s);
    mine.first.assign(n + 1, 0);
    for (int k = 0; k < n; ++k) mine.first[k + 1] = mine.first[k] + slot_size(s, k);
    if (!take_over) {
      mine.leaf.resize(mine.first[n]), mine.factor.resize(mine.first[n]);
      continue;
    }
    const LightSide old = side(*previous, s);
    mine.leaf = std::move(old.leaf), mine.factor = std::move(old.factor);
    std::vector<std::size_t> packed(n, 0);  // where each kept link's entries are, moved down
    std::size_t end = 0;
    for (int k = 0; k < n; ++k) {
      if (from[k] < 0) continue;
      const std::size_t begin = old.first[from[k]], size = count[s][k];
      if (begin != end) {  // end < begin: the links kept before are a part of those before
        std::copy(mine.leaf.begin() + begin, mine.leaf.begin() + begin + size, mine.leaf.begin() + end);
        std::copy(mine.factor.begin() + begin, mine.factor.begin() + begin + size, mine.factor.begin() + end);
      }
      packed[k] = end;
      end += size;
    }
    mine.leaf.resize(mine.first[n]), mine.factor.resize(mine.first[n]);  // end <= first[n]
    for (int k = n; k-- > 0;) {  // from the last: its slot lies above every earlier link's entries
      if (from[k] < 0 || packed[k] == mine.first[k]) continue;
      const std::size_t from_at = packed[k], to_end = mine.first[k] + count[s][k];
      std::copy_backward(mine.leaf.begin() + from_at, mine.leaf.begin() + from_at + count[s][k],
                         mine.leaf.begin() + to_end);
      std::copy_backward(mine.factor.begin() + from_at, mine.factor.begin() + from_at + count[s][k],
                         mine.factor.begin() + to_end);
    }
  }
  std::vector<int> rays(n, 0);
  const LeafWeighing weigh{t, h, caster, tolerance, seed, max_source_patches};
  tbb::parallel_for(0, n, [&](int k) {
    if (from[k] >= 0) {
      if (take_over) return;  // in place already
      for (int s : {0, 1}) {
        const LightSide mine = side(light, s), old = side(*previous, s);
        const std::size_t begin = old.first[from[k]], end = old.first[from[k] + 1];
        std::copy(old.leaf.begin() + begin, old.leaf.begin() + end, mine.leaf.begin() + mine.first[k]);
        std::copy(old.factor.begin() + begin, old.factor.begin() + end, mine.factor.begin() + mine.first[k]);
      }
      return;
    }
    if (dark(k)) return;
    stop.check();
    std::vector<std::pair<int, float>> weighed;
    const Link& l = links[k].link;
    const std::vector<PatchShare>& receiving = links[k].receiving();
    const std::vector<PatchShare>& sent = links[k].sending();
    for (int s : {0, 1}) {
      const LightSide mine = side(light, s);
      weighed.clear();
      weigh(l, s == 0, s == 1 ? sent : receiving, s == 1 ? lines : light.receiving_lines[k], weighed, rays[k]);
      for (const auto& [y, f] : weighed) {
        mine.leaf[mine.first[k] + count[s][k]] = y;
        mine.factor[mine.first[k] + count[s][k]] = f;
        ++count[s][k];
      }
    }
  });
  for (int s : {0, 1}) {  // closed up: each link's entries moved down to follow the last's
    const LightSide mine = side(light, s);
    std::size_t end = 0;
    for (int k = 0; k < n; ++k) {
      const std::size_t begin = mine.first[k];
      if (begin != end) {
        std::copy(mine.leaf.begin() + begin, mine.leaf.begin() + begin + count[s][k], mine.leaf.begin() + end);
        std::copy(mine.factor.begin() + begin, mine.factor.begin() + begin + count[s][k], mine.factor.begin() + end);
      }
      mine.first[k] = end;
      end += count[s][k];
    }
    mine.first[n] = end;
    mine.leaf.resize(end), mine.factor.resize(end);
  }
  for (int r : rays) light.rays += static_cast<std::uint64_t>(r);
  light.kept = static_cast<int>(std::count_if(from.begin(), from.end(), [](int j) { return j >= 0; }));
  return light;
}

void pull_cluster_radiosity(ClusterTree& t, const Hierarchy& h) {
  // Children are built after their parents: from the back, every child is done before its parent.
  for (size_t c = t.clusters.size(); c-- > 0;) {
    Cluster& cl = t.clusters[c];
    Rgb power;
    for (int child : cl.children) power += node_radiosity(t, h, child) * node_area(t, h, child);
    cl.radiosity = cl.area > 0 ? power * (1 / cl.area) : Rgb{};
  }
}

}  // namespace hrad
