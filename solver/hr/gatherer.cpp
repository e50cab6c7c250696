#include "solver/hr/gatherer.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

#include "solver/parallel.h"

namespace hrad {

Gatherer::Gatherer(const Scene& scene, Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                   const RowScales& rows, ClusterTree& clusters, const std::vector<ClusterLink>& cluster_links,
                   const ClusterLeafLight& leaf_light)
    : scene_(scene),
      h_(h),
      links_(links),
      by_receiver_(by_receiver),
      rows_(rows),
      sent_(h.elements.size()),
      next_sent_(h.elements.size()),
      clusters_(clusters),
      cluster_links_(cluster_links),
      from_clusters_(h.elements.size()),
      cluster_sent_(h.elements.size()),
      leaf_light_(leaf_light) {
  for (size_t e = 0; e < h.elements.size(); ++e) sent_[e] = cluster_sent_[e] = h.elements[e].radiosity;
  if (rows.per_link()) {
    carried_.resize(links.size());
    moments_.resize(h.elements.size());
    smooth_irradiance_.resize(h.elements.size());
  }
  pull_cluster_radiosity(clusters_, h_);
  if (cluster_links.empty()) return;
  const std::size_t n = cluster_links.size();
  auto entries_before = [&](std::size_t k) { return leaf_light.first[k] + leaf_light.sent_first[k]; };
  part_first_.assign(cluster_parts + 1, n);
  part_first_[0] = 0;
  for (int p = 1, k = 0; p < cluster_parts; ++p) {
    const double share = static_cast<double>(entries_before(n)) * p / cluster_parts;
    while (static_cast<std::size_t>(k) < n && static_cast<double>(entries_before(k)) < share) ++k;
    part_first_[p] = static_cast<std::size_t>(k);
  }
  part_light_.assign(cluster_parts, std::vector<Rgb>(h.elements.size()));
}

Iteration Gatherer::solve(double tolerance, int max_iterations, const StopToken& stop) {
  Iteration it;
  for (it.count = 1; it.count <= max_iterations; ++it.count) {
    stop.check();
    if (rows_.per_link()) send_along_links();
    gather();
    gather_clusters();
    auto [change, largest] = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, h_.patch_count), std::pair<double, double>{0, 0},
        [&](const tbb::blocked_range<int>& r, std::pair<double, double> acc) {
          std::vector<int> path;
          for (int root = r.begin(); root != r.end(); ++root) {
            auto [rc, rl] = push_pull(root, path);
            acc = {std::max(acc.first, rc), std::max(acc.second, rl)};
          }
          return acc;
        },
        [](std::pair<double, double> a, std::pair<double, double> b) {
          return std::pair<double, double>{std::max(a.first, b.first), std::max(a.second, b.second)};
        });
    std::swap(sent_, next_sent_);
    pull_cluster_radiosity(clusters_, h_);
    it.residual = largest > 0 ? change / largest : 0;
    if (!(it.residual > tolerance)) {
      it.converged = std::isfinite(it.residual);
      return it;
    }
  }
  it.count = max_iterations;
  return it;
}

Rgb Gatherer::absorbed() const {
  Rgb sum;
  for (const Element& el : h_.elements) {
    if (!el.is_leaf()) continue;
    const Rgb& rho = scene_.material(scene_.patches[el.surface.patch]).reflectance;
    sum += (Rgb{1, 1, 1} - rho) * el.irradiance * el.surface.area;
  }
  return sum;
}

namespace {
// The monomials of an element's centroid's offset from its parent's, in their patch's axes.
Monomials from_parent(const Hierarchy& h, const Element& el, const std::vector<PlaneAxes>& axes) {
  return monomials(el.surface.centroid - h.elements[el.parent].surface.centroid, axes[el.surface.patch]);
}
}  // namespace

void Gatherer::pull_moments() {
  // Children are made after their parents, so each element's are complete before it moves
  // them to its parent's centroid.
  const int n = static_cast<int>(h_.elements.size());
  for (int e = 0; e < n; ++e) moments_[e] = RgbQuadratic{};
  for (int e = n - 1; e >= 0; --e) {
    const Element& el = h_.elements[e];
    RgbQuadratic& m = moments_[e];
    if (el.is_leaf()) m[0] = el.radiosity * (el.surface.area * rows_.column_scale[e]);
    if (el.parent < 0) continue;
    const Monomials offset = from_parent(h_, el, rows_.axes);
    const RgbQuadratic moved = moments_about(m, offset[1], offset[2]);
    for (int j = 0; j < 6; ++j) moments_[el.parent][j] += moved[j];
  }
}

void Gatherer::send_along_links() {
  pull_moments();
  parallel_for_index(links_.size(), [&](size_t l) {
    const int source = links_[l].source;
    Rgb sum;
    if (rows_.sent_quadratic[l]) {
      const float* q = rows_.sent.data() + rows_.sent_first[l];
      for (int j = 0; j < 6; ++j) sum += moments_[source][j] * q[j];
    } else {
      const int* leaf = rows_.leaves.data() + rows_.leaves_first[source];
      for (std::size_t k = rows_.sent_first[l]; k < rows_.sent_first[l + 1]; ++k)
        sum += h_.elements[*leaf++].radiosity * rows_.sent[k];
    }
    carried_[l] = {static_cast<float>(sum.r), static_cast<float>(sum.g), static_cast<float>(sum.b)};
  });
}

void Gatherer::gather() {
  parallel_for_index(h_.elements.size(), [&](size_t e) {
    Rgb sum;
    for (int k = by_receiver_.offset[e]; k < by_receiver_.offset[e + 1]; ++k) {
      const int l = by_receiver_.order[k];
      sum += carried(l) * links_[l].form_factor;
    }
    h_.elements[e].gathered = sum;
    if (!rows_.per_link()) return;
    RgbQuadratic& field = smooth_irradiance_[e];
    field = RgbQuadratic{};
    const float* q = rows_.received_quadratic.data() + rows_.received_quadratic_first[e];
    for (int k = rows_.smooth_from[e]; k < by_receiver_.offset[e + 1]; ++k, q += 6) {
      const Rgb c = carried(by_receiver_.order[k]);
      for (int j = 0; j < 6; ++j) field[j] += c * q[j];
    }
  });
}

void Gatherer::gather_clusters() {
  if (cluster_links_.empty()) return;
  const ClusterLeafLight& light = leaf_light_;
  tbb::parallel_for(0, cluster_parts, [&](int p) {
    std::vector<Rgb>& into = part_light_[p];
    std::fill(into.begin(), into.end(), Rgb{});
    for (std::size_t k = part_first_[p]; k < part_first_[p + 1]; ++k) {
      if (light.first[k] == light.first[k + 1]) continue;  // it lights no leaf
      Rgb carried;
      for (std::size_t i = light.sent_first[k]; i < light.sent_first[k + 1]; ++i)
        carried += cluster_sent_[light.sent_leaf[i]] * light.sent_factor[i];
      const Rgb gathered = carried * cluster_links_[k].link.form_factor;  // irradiance, over the receiver's area
      for (std::size_t i = light.first[k]; i < light.first[k + 1]; ++i)
        into[light.leaf[i]] += gathered * light.factor[i];
    }
  });
  parallel_for_index(from_clusters_.size(), [&](std::size_t e) {
    Rgb sum;
    for (const std::vector<Rgb>& part : part_light_) sum += part[e];
    from_clusters_[e] = sum;
  });
}

std::pair<double, double> Gatherer::push_pull(int e, std::vector<int>& path) {
  Element& el = h_.elements[e];
  path.resize(el.level);
  if (el.is_leaf()) {
    el.irradiance = el.gathered * rows_.receiving(e, el.level) + from_clusters_[e];
    if (rows_.per_link()) {
      const float* received = rows_.received.data() + rows_.received_first[e];
      for (int level = 0; level < el.level; ++level) {
        const int ancestor = path[level];
        for (int k = by_receiver_.offset[ancestor]; k < rows_.smooth_from[ancestor]; ++k)
          el.irradiance += carried(by_receiver_.order[k]) * *received++;
      }
      if (el.parent >= 0) el.irradiance += quadratic_at(smooth_irradiance_[el.parent], from_parent(h_, el, rows_.axes));
    } else {
      for (int level = 0; level < el.level; ++level)
        el.irradiance += h_.elements[path[level]].gathered * rows_.receiving(e, level);
    }
    const Material& m = scene_.material(scene_.patches[el.surface.patch]);
    const Rgb b = m.emission + m.reflectance * el.irradiance;
    const Rgb d = b - el.radiosity;
    el.radiosity = b;
    cluster_sent_[e] = rows_.cluster_send.empty() ? b : b * rows_.cluster_send[e];
    if (!rows_.per_link()) {
      next_sent_[e] = b * rows_.sending(e, el.level);
      for (int level = 0; level < el.level; ++level) {
        const int ancestor = path[level];
        next_sent_[ancestor] += b * (rows_.sending(e, level) * el.surface.area / h_.elements[ancestor].surface.area);
      }
    }
    return {std::max({std::fabs(d.r), std::fabs(d.g), std::fabs(d.b)}), max_channel(b)};
  }
  el.irradiance = el.level > 0 ? h_.elements[el.parent].irradiance + el.gathered : el.gathered;
  if (rows_.per_link() && el.parent >= 0) {
    // The parent's quadratic about this element's centroid, added to its own.
    const Monomials offset = from_parent(h_, el, rows_.axes);
    const RgbQuadratic moved = quadratic_about(smooth_irradiance_[el.parent], offset[1], offset[2]);
    for (int j = 0; j < 6; ++j) smooth_irradiance_[e][j] += moved[j];
  }
  next_sent_[e] = Rgb{};
  Rgb b, sent_to_clusters;
  double change = 0, largest = 0, area = 0;
  const int first = el.first_child;
  for (int c = first; c < first + 4; ++c) area += h_.elements[c].surface.area;
  for (int c = first; c < first + 4; ++c) {
    path.resize(el.level);
    path.push_back(e);
    auto [cc, cl] = push_pull(c, path);
    b += h_.elements[c].radiosity * (h_.elements[c].surface.area / area);
    sent_to_clusters += cluster_sent_[c] * (h_.elements[c].surface.area / area);
    change = std::max(change, cc), largest = std::max(largest, cl);
  }
  h_.elements[e].radiosity = b;
  cluster_sent_[e] = sent_to_clusters;
  return {change, largest};
}
}  // namespace hrad
