// How the cluster tree is built (cluster.h): median splits, except where the patches are the
// pieces of a few planar surfaces (a wall cut into a grid, a floor cut around furniture), which
// are kept whole and split along their own pieces, so that clusters stay flat (Cluster::flat)
// down to the patches.

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <span>

#include "solver/cluster.h"

namespace hrad {

namespace {

int longest_axis(const Box& b) {
  const Vec3 extent = b.upper - b.lower;
  return extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
}

// The convex hull of coplanar points where it is a triangle or a quad (a Polygon's shapes) of
// area `area`, so that polygons of that total area with those corners tile it (they do not
// overlap in a valid scene); counter-clockwise about the normal.
std::optional<Polygon> tiled_hull(std::span<const Vec3> points, double area, const Vec3& normal) {
  const Vec3 u = normalize(cross(normal, std::abs(normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
  const Vec3 v = cross(normal, u);
  struct Corner {
    double u, v;
    const Vec3* x;
  };
  std::vector<Corner> corners;
  corners.reserve(points.size());
  for (const Vec3& x : points) corners.push_back({dot(x, u), dot(x, v), &x});
  std::sort(corners.begin(), corners.end(),
            [](const Corner& a, const Corner& b) { return a.u != b.u ? a.u < b.u : a.v < b.v; });
  // Andrew's monotone chain; corners on an edge (turns within rounding of straight) are dropped.
  const double straight = 1e-9 * area;
  auto turn = [](const Corner& o, const Corner& a, const Corner& b) {
    return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u);
  };
  std::vector<Corner> hull(2 * corners.size() + 1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], corners[i]) <= straight) --k;
    hull[k++] = corners[i];
  }
  for (std::size_t i = corners.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && turn(hull[k - 2], hull[k - 1], corners[i]) <= straight) --k;
    hull[k++] = corners[i];
  }
  hull.resize(k > 0 ? k - 1 : 0);
  if (hull.size() < 3 || hull.size() > 4) return std::nullopt;
  const Polygon shape = hull.size() == 3 ? make_triangle(*hull[0].x, *hull[1].x, *hull[2].x)
                                         : make_quad(*hull[0].x, *hull[1].x, *hull[2].x, *hull[3].x);
  if (std::abs(hrad::area(shape) - area) > 1e-6 * area) return std::nullopt;
  return shape;
}

// The patches of a few planar surfaces, found once for the whole scene. A sheet: patches in one
// plane joined corner to corner. A tile: patches of a sheet that tile a convex triangle or quad,
// merged two by two (each time the pair whose union is smallest), with the tree of those merges:
// a wall cut into a grid is one tile, its merges the grid's halves, quarters and so on.
struct Sheets {
  std::vector<int> sheet, tile;  // per patch
  std::vector<int> rank;         // per patch: its place in its tile's merges, depth first
  // A merge as (its first patch in rank order, its patches) -> the patches of its first part.
  std::map<std::pair<int, int>, int> first_part;
};

Sheets find_sheets(const Scene& scene) {
  const int n = static_cast<int>(scene.patches.size());
  const double unit = 1e-6 * scene.bounds.diagonal();
  Sheets s;
  std::map<std::array<long long, 4>, int> plane_of_key;
  std::vector<int> plane(n);
  for (int p = 0; p < n; ++p) {
    const Patch& q = scene.patches[p];
    const std::array<long long, 4> key{std::llround(q.normal.x * 1e6), std::llround(q.normal.y * 1e6),
                                       std::llround(q.normal.z * 1e6), std::llround(dot(q.normal, q.centroid) / unit)};
    plane[p] = plane_of_key.emplace(key, static_cast<int>(plane_of_key.size())).first->second;
  }
  // Patches that share a corner in one plane: neighbours, and of one sheet.
  std::map<std::array<long long, 4>, std::vector<int>> at_corner;
  for (int p = 0; p < n; ++p)
    for (const Vec3& v : scene.patches[p].shape.vertices())
      at_corner[{plane[p], std::llround(v.x / unit), std::llround(v.y / unit), std::llround(v.z / unit)}].push_back(p);
  // Merge items: the patches first, then each merge of two.
  struct Item {
    std::vector<Vec3> hull;
    double area = 0;
    int first = -1, second = -1;  // merged items; -1 for a patch
    int patches = 1;
    int patch = -1;  // one of them: its normal is the sheet's
    std::set<int> near;
  };
  std::vector<Item> items(n);
  for (int p = 0; p < n; ++p) {
    const auto corners = scene.patches[p].shape.vertices();
    items[p].hull.assign(corners.begin(), corners.end());
    items[p].area = scene.patches[p].area;
    items[p].patch = p;
  }
  for (const auto& [corner, patches] : at_corner)
    for (int a : patches)
      for (int b : patches)
        if (a != b) items[a].near.insert(b);
  // Sheets: the near relation's connected parts.
  s.sheet.assign(n, -1);
  for (int p = 0, sheets = 0; p < n; ++p) {
    if (s.sheet[p] >= 0) continue;
    std::vector<int> open{p};
    s.sheet[p] = sheets;
    while (!open.empty()) {
      const int q = open.back();
      open.pop_back();
      for (int r : items[q].near)
        if (s.sheet[r] < 0) s.sheet[r] = sheets, open.push_back(r);
    }
    ++sheets;
  }
  // Rounds of merges: each item merges at most once a round, the smallest first, with the
  // neighbour whose union with it is smallest and tiled.
  std::vector<int> alive(n);
  std::iota(alive.begin(), alive.end(), 0);
  for (bool any = true; any;) {
    any = false;
    std::stable_sort(alive.begin(), alive.end(), [&](int a, int b) { return items[a].area < items[b].area; });
    std::vector<char> taken(items.size(), 0);
    std::vector<int> next;
    for (int a : alive) {
      if (taken[a]) continue;
      int best = -1;
      Polygon best_hull;
      for (int b : items[a].near) {
        if (taken[b] || (best >= 0 && items[b].area >= items[best].area)) continue;
        std::vector<Vec3> corners = items[a].hull;
        corners.insert(corners.end(), items[b].hull.begin(), items[b].hull.end());
        if (const auto hull = tiled_hull(corners, items[a].area + items[b].area, scene.patches[items[a].patch].normal))
          best = b, best_hull = *hull;
      }
      taken[a] = 1;
      if (best < 0) {
        next.push_back(a);
        continue;
      }
      taken[best] = 1;
      const int m = static_cast<int>(items.size());
      taken.push_back(1);
      Item merged;
      merged.hull.assign(best_hull.vertices().begin(), best_hull.vertices().end());
      merged.area = items[a].area + items[best].area;
      merged.first = a, merged.second = best;
      merged.patches = items[a].patches + items[best].patches;
      merged.patch = items[a].patch;
      for (int part : {a, best})
        for (int r : items[part].near)
          if (r != a && r != best) merged.near.insert(r);
      for (int r : merged.near) {
        items[r].near.erase(a), items[r].near.erase(best);
        items[r].near.insert(m);
      }
      items.push_back(std::move(merged));
      next.push_back(m);
      any = true;
    }
    alive = std::move(next);
  }
  // Each tile's patches in depth-first order of its merges.
  std::sort(alive.begin(), alive.end());
  s.tile.assign(n, -1);
  s.rank.assign(n, -1);
  int rank = 0;
  for (size_t tile = 0; tile < alive.size(); ++tile) {
    std::vector<int> open{alive[tile]};
    std::vector<std::pair<int, int>> merges;  // (item, rank of its first patch: the next one given)
    while (!open.empty()) {
      const int i = open.back();
      open.pop_back();
      if (items[i].first < 0) {
        s.tile[i] = static_cast<int>(tile);
        s.rank[i] = rank++;
        continue;
      }
      merges.emplace_back(i, rank);
      open.push_back(items[i].second);
      open.push_back(items[i].first);
    }
    for (auto [i, first_rank] : merges) s.first_part[{first_rank, items[i].patches}] = items[items[i].first].patches;
  }
  return s;
}

// Marks a cluster planar where its patches all lie in its first one's plane and face its way,
// and flat where they also tile a triangle or a quad.
void set_plane(const Scene& scene, const ClusterTree& t, Cluster& c) {
  const Patch& first = scene.patches[t.order[c.first]];
  const Vec3 n = first.normal;
  const double offset = dot(n, first.centroid), tolerance = plane_tolerance * c.radius;
  std::vector<Vec3> corners;
  for (int k = c.first; k < c.first + c.count; ++k) {
    const Patch& p = scene.patches[t.order[k]];
    if (dot(p.normal, n) < 1 - 1e-12) return;
    for (const Vec3& v : p.shape.vertices()) {
      if (std::abs(dot(n, v) - offset) > tolerance) return;
      corners.push_back(v);
    }
  }
  c.planar = true;
  c.plane_normal = n;
  c.plane_offset = offset;
  if (const auto hull = tiled_hull(corners, c.area, n)) {
    c.flat = true;
    c.outline = make_surface(*hull);
  }
}

// Orders order[first .. first + count) so that its first `half` patches, returned, make one
// child and the rest the other:
// - where the patches lie in at most a quarter as many sheets as there are patches, the sheets
//   kept whole, ordered along the longest axis of their centroids and split where the halves
//   come closest to equal (planes alone would keep the tops of a furnished room's boxes, all at
//   one height, together across the room: its solve took 10% longer);
// - in one sheet, its tiles likewise; in one tile, as its merges went;
// - elsewhere, at the median along the longest axis of the patches' centroids.
int split_in_two(const Scene& scene, const Sheets& sheets, ClusterTree& t, int first, int count) {
  const auto begin = t.order.begin() + first, end = begin + count;
  auto groups_of = [&](const std::vector<int>& group) {
    std::set<int> distinct;
    for (auto k = begin; k != end && static_cast<int>(distinct.size()) * 4 <= count; ++k) distinct.insert(group[*k]);
    return static_cast<int>(distinct.size());
  };
  auto keep_whole = [&](const std::vector<int>& group) {
    std::map<int, std::pair<Vec3, int>> centre;  // group -> (sum of centroids, patches)
    for (auto k = begin; k != end; ++k) {
      auto& [sum, patches] = centre[group[*k]];
      sum += scene.patches[*k].centroid, ++patches;
    }
    Box centres;
    for (auto& [g, c] : centre) centres.extend(c.first = c.first * (1.0 / c.second));
    const int longest = longest_axis(centres);
    std::vector<int> by_axis;
    for (const auto& [g, c] : centre) by_axis.push_back(g);
    std::sort(by_axis.begin(), by_axis.end(), [&](int a, int b) {
      const double ca = axis(centre[a].first, longest), cb = axis(centre[b].first, longest);
      return ca != cb ? ca < cb : a < b;
    });
    std::map<int, int> place;
    for (size_t q = 0; q < by_axis.size(); ++q) place[by_axis[q]] = static_cast<int>(q);
    std::sort(begin, end, [&](int a, int b) {
      const int pa = place[group[a]], pb = place[group[b]];
      return pa != pb ? pa < pb : sheets.rank[a] < sheets.rank[b];
    });
    int half = 0, best = count, below = 0;
    for (size_t q = 0; q + 1 < by_axis.size(); ++q) {
      below += centre[by_axis[q]].second;
      if (std::abs(2 * below - count) < best) best = std::abs(2 * below - count), half = below;
    }
    return half;
  };
  const int in_sheets = groups_of(sheets.sheet);
  if (in_sheets >= 2 && in_sheets * 4 <= count) return keep_whole(sheets.sheet);
  if (in_sheets == 1) {
    const int in_tiles = groups_of(sheets.tile);
    if (in_tiles >= 2 && in_tiles * 4 <= count) return keep_whole(sheets.tile);
    if (in_tiles == 1) {
      std::sort(begin, end, [&](int a, int b) { return sheets.rank[a] < sheets.rank[b]; });
      if (const auto merge = sheets.first_part.find({sheets.rank[*begin], count}); merge != sheets.first_part.end())
        return merge->second;
    }
  }
  Box centroids;
  for (auto k = begin; k != end; ++k) centroids.extend(scene.patches[*k].centroid);
  const int longest = longest_axis(centroids);
  const int half = count / 2;
  std::nth_element(begin, begin + half, end, [&](int a, int b) {
    const double ca = axis(scene.patches[a].centroid, longest), cb = axis(scene.patches[b].centroid, longest);
    return ca != cb ? ca < cb : a < b;  // ties by index, so the tree does not depend on the library
  });
  return half;
}

// Builds the cluster over order[first .. first + count) (count >= 2) and returns its index.
int build(const Scene& scene, const Sheets& sheets, ClusterTree& t, int first, int count, int parent, int level) {
  const int index = static_cast<int>(t.clusters.size());
  t.clusters.emplace_back();
  const int half = split_in_two(scene, sheets, t, first, count);
  std::array<int, 2> children{};
  const std::array<std::pair<int, int>, 2> halves{{{first, half}, {first + half, count - half}}};
  for (int c = 0; c < 2; ++c) {
    const auto [from, n] = halves[c];
    if (n == 1) {
      children[c] = t.order[from];
      t.parent[t.order[from]] = index;
    } else {
      children[c] = cluster_node(build(scene, sheets, t, from, n, index, level + 1));
    }
  }
  Cluster& cl = t.clusters[index];
  cl.parent = parent;
  cl.children = children;
  cl.first = first;
  cl.count = count;
  cl.level = level;
  for (int k = first; k < first + count; ++k) {
    const Patch& p = scene.patches[t.order[k]];
    for (const Vec3& v : p.shape.vertices()) cl.bounds.extend(v);
    cl.area += p.area;
    const Rgb& rho = scene.material(p).reflectance;
    cl.emits = cl.emits || !is_black(scene.material(p).emission);
    cl.reflectance = {std::max(cl.reflectance.r, rho.r), std::max(cl.reflectance.g, rho.g),
                      std::max(cl.reflectance.b, rho.b)};
  }
  cl.radius = cl.bounds.diagonal() / 2;
  set_plane(scene, t, cl);
  return index;
}

}  // namespace

ClusterTree build_cluster_tree(const Scene& scene) {
  ClusterTree t;
  const int n = static_cast<int>(scene.patches.size());
  t.parent.assign(n, -1);
  t.order.resize(n);
  std::iota(t.order.begin(), t.order.end(), 0);
  if (n >= 2) {
    t.clusters.reserve(n - 1);
    build(scene, find_sheets(scene), t, 0, n, -1, 0);
  }
  t.area_before.assign(n + 1, 0);
  t.position.resize(n);
  t.area_map.reserve(n);
  for (const Patch& p : scene.patches) t.area_map.push_back(make_area_map(p.shape));
  for (int k = 0; k < n; ++k) {
    t.area_before[k + 1] = t.area_before[k] + scene.patches[t.order[k]].area;
    t.position[t.order[k]] = k;
  }
  return t;
}

}  // namespace hrad
