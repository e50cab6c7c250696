#include "solver/hr/refiner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "solver/information.h"
#include "solver/parallel.h"
#include "solver/ray_caster.h"

namespace hrad {

namespace {
// Grows v to n elements a million at a time, asking whether to stop in between: tens of millions
// of links take seconds to copy into a larger array and to initialise.
template <typename T>
void grow(std::vector<T>& v, std::size_t n, const StopToken& stop) {
  constexpr std::size_t step = std::size_t{1} << 20;
  if (n > v.capacity()) {
    std::vector<T> larger;
    larger.reserve(std::max(n, 2 * v.capacity()));
    for (std::size_t k = 0; k < v.size(); k += step) {
      stop.check();
      larger.insert(larger.end(), v.begin() + k, v.begin() + std::min(v.size(), k + step));
    }
    v.swap(larger);
  }
  while (v.size() < n) {
    stop.check();
    v.resize(std::min(n, v.size() + step));
  }
}
}  // namespace

Refiner::Refiner(const Scene& scene, const RayCaster& caster, const SolveOptions& options)
    : scene_(scene),
      caster_(caster),
      options_(options),
      total_area_(scene.total_area),
      min_split_area_(options.min_area * scene.total_area) {
  if (options.oracle != "uniform" && options.oracle != "none") oracle_ = make_oracle(options.oracle, options.samples);
}

Link Refiner::make_link(const Hierarchy& h, int receiver, int source) const {
  Link link;
  link.receiver = receiver;
  link.source = source;
  options_.limits.stop.check();
  if (!oracle_) return link;
  const Surface& r = h.elements[receiver].surface;
  const Surface& s = h.elements[source].surface;
  const OracleSampling sampling = oracle_->sampling();
  LinkSamples samples;
  if (sampling.points > 0)
    samples = sample_link_looking_again(r, receiver, s, source, sampling.points, sampling.lines_per_point,
                                        options_.seed, caster_);
  link.oracle_factor = oracle_->geometric_factor(element_oracle_input(r, s, total_area_, samples));
  if (sampling.points > 0)
    set_transport(link, samples, r, s, total_area_, options_.form_factor, options_.quadrature_tolerance);
  return link;
}

void Refiner::ensure_transport(const Hierarchy& h, Link& link) const {
  if (link.has_transport) return;
  options_.limits.stop.check();
  const Surface& r = h.elements[link.receiver].surface;
  const Surface& s = h.elements[link.source].surface;
  LinkSamples samples =
      sample_link(r, link.receiver, s, link.source, options_.transport_samples, 1, options_.seed, caster_);
  set_transport(link, samples, r, s, total_area_, options_.form_factor, options_.quadrature_tolerance);
}

int Refiner::element_to_split(const Hierarchy& h, const Link& link, double eps) const {
  if (link.oracle < eps) return -1;
  const Element& r = h.elements[link.receiver];
  const Element& s = h.elements[link.source];
  const bool receiver_first = r.surface.area >= s.surface.area;
  const int first = receiver_first ? link.receiver : link.source;
  const int second = receiver_first ? link.source : link.receiver;
  if (splittable(h.elements[first])) return first;
  if (splittable(h.elements[second])) return second;
  return -1;
}

std::vector<Link> Refiner::initial_links(const Hierarchy& h) const {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < h.patch_count; ++i) {
    options_.limits.stop.check();
    for (int j = 0; j < h.patch_count; ++j)
      if (can_interact(h.elements[i].surface, h.elements[j].surface)) pairs.emplace_back(i, j);
  }
  options_.limits.check(h.elements.size(), count_leaves(h), pairs.size());
  std::vector<Link> links(pairs.size());
  parallel_for_index(pairs.size(), [&](size_t k) { links[k] = make_link(h, pairs[k].first, pairs[k].second); });
  return links;
}

ClusterLink Refiner::make_cluster_link(const Hierarchy& h, const ClusterTree& t, int receiver, int source) const {
  ClusterLink made;
  Link& link = made.link;
  link.receiver = receiver;
  link.source = source;
  // Ends too close for a link are split before any oracle is asked: their lines would be wasted
  // (most of the links that the root's link with itself is split into, in a furnished scene).
  if (!oracle_ || !well_separated(t, h, receiver, source)) return made;
  link.oracle_factor = cluster_oracle_factor(*oracle_, t, h, receiver, source, total_area_, options_.transport_samples,
                                             options_.seed, caster_);
  return made;
}

void Refiner::complete_cluster_transport(const Hierarchy& h, const ClusterTree& t,
                                         std::vector<ClusterLink>& links) const {
  // No per-leaf correction follows, so a link's noise moves the power it carries, and its
  // receiver's light as much as the link brings of it: a quarter of cluster_samples where that
  // is little, up to 8 times as many where it is much (share_scale, by the last solve). 64
  // everywhere took a fifth of RenderPark's office's time, most of it on links that bring less
  // than a thousandth of their receiver's light.
  // Between two polygons (an element or a flat cluster at each end) the form factor is
  // integrated, not sampled, as between elements: the lines give only its visibility, from as
  // many as an element link's to begin with, and more only where they find it partly blocked.
  const ReceivedLight received = received_light(t, h);
  parallel_for_index(links.size(), [&](size_t k) {
    ClusterLink& link = links[k];
    const bool integrated = node_polygon(t, h, link.link.receiver) && node_polygon(t, h, link.link.source);
    const int fewest = std::max(1, integrated ? options_.transport_samples : options_.cluster_samples / 4);
    if (!link.link.has_transport) {
      options_.limits.stop.check();
      set_cluster_transport(link, t, h, fewest, options_.seed, caster_, total_area_, options_.quadrature_tolerance);
    }
    if (integrated && (link.link.visibility == 0 || link.link.visibility == 1)) return;
    const int wanted = fewest * share_scale(share_of_light(t, h, received, link.link));
    if (wanted > link.points) {
      options_.limits.stop.check();
      set_cluster_transport(link, t, h, wanted, options_.seed, caster_, total_area_, options_.quadrature_tolerance);
    }
  });
}

int Refiner::refine_clusters(Hierarchy& h, const ClusterTree& t, std::vector<ClusterLink>& cluster_links,
                             std::vector<Link>& links, double eps) const {
  int refined = 0, leaves = count_leaves(h);
  std::vector<int> active(cluster_links.size());
  std::iota(active.begin(), active.end(), 0);
  // Neither is a node: nodes are elements (>= 0) or clusters (< 0, cluster.h).
  constexpr int kept = std::numeric_limits<int>::max(), replaced = kept;
  while (!active.empty()) {
    std::vector<int> split_of(active.size(), kept);
    parallel_for_index(active.size(), [&](size_t a) {
      Link& l = cluster_links[active[a]].link;
      l.oracle = l.oracle_factor * max_channel(reflectance(h, t, l.receiver) * node_radiosity(t, h, l.source));
      const double r = node_radius(t, h, l.receiver), s = node_radius(t, h, l.source);
      if (!well_separated(t, h, l.receiver, l.source)) {
        // A cluster: splitting an element would refine where no oracle asked.
        split_of[a] = end_to_separate(t, h, l.receiver, l.source);
      } else if (l.oracle >= eps) {
        // The larger end, as for elements; an element only if it may be split.
        const int larger = r >= s ? l.receiver : l.source, smaller = r >= s ? l.source : l.receiver;
        for (int end : {larger, smaller})
          if (is_cluster(end) || splittable(h.elements[end])) {
            split_of[a] = end;
            break;
          }
      }
    });
    // The children pairs of each split link, serially, so that ids do not depend on threads.
    std::vector<std::pair<int, int>> cluster_pairs, element_pairs;
    for (size_t a = 0; a < active.size(); ++a) {
      const int end = split_of[a];
      if (end == kept) continue;
      std::vector<int> children;
      if (is_cluster(end)) {
        const auto& c = t.clusters[cluster_index(end)].children;
        children.assign(c.begin(), c.end());
      } else {
        if (h.elements[end].is_leaf()) {
          if (options_.max_leaves > 0 && leaves + 3 > options_.max_leaves) continue;
          leaves += 3;
        }
        const int first = split(h, end);
        for (int c = first; c < first + 4; ++c) children.push_back(c);
      }
      ++refined;
      Link& l = cluster_links[active[a]].link;
      std::vector<std::pair<int, int>> pairs;
      if (l.receiver == l.source) {
        for (int r : children)
          for (int s : children)
            if (r != s || is_cluster(r)) pairs.emplace_back(r, s);
      } else {
        for (int c : children) pairs.push_back(end == l.receiver ? std::pair{c, l.source} : std::pair{l.receiver, c});
      }
      for (auto [r, s] : pairs) {
        if (is_cluster(r) || is_cluster(s)) {
          if (nodes_can_interact(t, h, r, s)) cluster_pairs.emplace_back(r, s);
        } else if (can_interact(h.elements[r].surface, h.elements[s].surface)) {
          element_pairs.emplace_back(r, s);
        }
      }
      l.receiver = l.source = replaced;
    }
    std::erase_if(cluster_links, [&](const ClusterLink& l) { return l.link.receiver == replaced; });
    const size_t first_cluster_link = cluster_links.size(), first_link = links.size();
    grow(cluster_links, first_cluster_link + cluster_pairs.size(), options_.limits.stop);
    grow(links, first_link + element_pairs.size(), options_.limits.stop);
    parallel_for_index(cluster_pairs.size(), [&](size_t k) {
      cluster_links[first_cluster_link + k] = make_cluster_link(h, t, cluster_pairs[k].first, cluster_pairs[k].second);
    });
    parallel_for_index(element_pairs.size(), [&](size_t k) {
      links[first_link + k] = make_link(h, element_pairs[k].first, element_pairs[k].second);
    });
    options_.limits.check(h.elements.size(), leaves, links.size() + cluster_links.size());
    active.resize(cluster_pairs.size());
    std::iota(active.begin(), active.end(), static_cast<int>(first_cluster_link));
  }
  return refined;
}

int Refiner::refine(Hierarchy& h, std::vector<Link>& links, double& eps) const {
  int refined = 0, leaves = count_leaves(h);
  // The radiosities do not change within a pass, so a link that does not ask now never will
  // (nor will one the budget refused, as the budget only fills): only new links are looked at
  // again, and those a budget deferred.
  std::vector<int> active(links.size());
  std::iota(active.begin(), active.end(), 0);
  constexpr int replaced = -1;  // receiver of a link whose children replace it
  std::size_t replaced_count = 0;
  const bool budget = options_.max_leaves > 0;
  while (!active.empty()) {
    std::vector<int> split_of(active.size());
    parallel_for_index(active.size(), [&](size_t a) {
      Link& l = links[active[a]];
      l.oracle = l.oracle_factor * max_channel(reflectance(h, l.receiver) * h.elements[l.source].radiosity);
      split_of[a] = element_to_split(h, l, eps);
    });
    std::vector<int> asking;
    for (size_t a = 0; a < active.size(); ++a)
      if (split_of[a] >= 0) asking.push_back(static_cast<int>(a));
    if (budget)
      std::stable_sort(asking.begin(), asking.end(),
                       [&](int a, int b) { return links[active[a]].oracle > links[active[b]].oracle; });
    // A budget's round grants, in order, at most half of the leaves left, and defers what comes
    // after, so that the children of what it grants compete with what it defers: what asks most
    // is granted first, children included.
    const int round_leaves = budget ? std::max(3, (options_.max_leaves - leaves) / 2) : 0;
    int leaves_granted = 0;
    // Split serially, in link order or by the budget's order, so that ids do not depend on threads.
    std::vector<int> granted, deferred;
    for (int a : asking) {
      const int e = split_of[a];
      if (links[active[a]].oracle < eps) break;  // raised by a refusal below; the rest are sorted
      const bool needs_leaves = h.elements[e].is_leaf();
      if (budget && needs_leaves && leaves + 3 > options_.max_leaves) {
        eps = links[active[a]].oracle;
        continue;
      }
      if (budget && (leaves_granted + (needs_leaves ? 3 : 0) > round_leaves || !deferred.empty())) {
        deferred.push_back(active[a]);
        continue;
      }
      if (needs_leaves) {
        split(h, e);
        leaves += 3;
        leaves_granted += 3;
      }
      granted.push_back(a);
    }
    if (granted.empty()) break;
    refined += static_cast<int>(granted.size());

    // The children of each granted link that can interact, appended in the granted order.
    struct Children {
      std::array<std::pair<int, int>, 4> pairs;
      int count = 0;
    };
    std::vector<Children> children(granted.size());
    parallel_for_index(granted.size(), [&](size_t g) {
      const int e = split_of[granted[g]];
      const Link& l = links[active[granted[g]]];
      for (int c = h.elements[e].first_child; c < h.elements[e].first_child + 4; ++c) {
        const int r = e == l.receiver ? c : l.receiver, s = e == l.source ? c : l.source;
        if (can_interact(h.elements[r].surface, h.elements[s].surface)) children[g].pairs[children[g].count++] = {r, s};
      }
    });
    std::vector<size_t> first(granted.size() + 1, links.size());
    for (size_t g = 0; g < granted.size(); ++g) first[g + 1] = first[g] + children[g].count;
    for (int a : granted) links[active[a]].receiver = replaced;
    replaced_count += granted.size();
    options_.limits.check(h.elements.size(), leaves, first.back() - replaced_count);
    grow(links, first.back(), options_.limits.stop);
    parallel_for_index(granted.size(), [&](size_t g) {
      for (int c = 0; c < children[g].count; ++c)
        links[first[g] + c] = make_link(h, children[g].pairs[c].first, children[g].pairs[c].second);
    });
    active.resize(first.back() - first.front());
    std::iota(active.begin(), active.end(), static_cast<int>(first.front()));
    active.insert(active.end(), deferred.begin(), deferred.end());
  }
  std::erase_if(links, [](const Link& l) { return l.receiver == replaced; });
  return refined;
}

std::vector<Link> Refiner::uniform_links(Hierarchy& h, int leaves) const {
  split_uniformly(h, leaves, min_split_area_, options_.max_depth);
  std::vector<std::pair<int, int>> pairs;
  for (int r = 0; r < static_cast<int>(h.elements.size()); ++r) {
    if (!h.elements[r].is_leaf()) continue;
    for (int s = 0; s < h.patch_count; ++s)
      if (can_interact(h.elements[r].surface, h.elements[s].surface)) pairs.emplace_back(r, s);
  }
  options_.limits.check(h.elements.size(), count_leaves(h), pairs.size());
  std::vector<Link> links(pairs.size());
  parallel_for_index(pairs.size(), [&](size_t k) { links[k] = make_link(h, pairs[k].first, pairs[k].second); });
  return links;
}

void Refiner::complete_transport(const Hierarchy& h, std::vector<Link>& links) const {
  parallel_for_index(links.size(), [&](size_t k) { ensure_transport(h, links[k]); });
}
}  // namespace hrad
