#include "solver/hr/rows.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "solver/form_factor.h"
#include "solver/link.h"

namespace hrad {

namespace {

template <typename Body>
void parallel_over(std::size_t count, Body body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
  });
}

// The leaves in depth-first order, so that those below any element are consecutive, from
// first[e]; count[e] of them.
void order_leaves(const Hierarchy& h, std::vector<int>& leaves, std::vector<int>& first, std::vector<int>& count) {
  const int n = static_cast<int>(h.elements.size());
  first.assign(n, 0);
  count.assign(n, 0);
  std::vector<int> open;
  for (int root = 0; root < h.patch_count; ++root) {
    open.push_back(root);
    while (!open.empty()) {
      const int e = open.back();
      open.pop_back();
      first[e] = static_cast<int>(leaves.size());
      const Element& el = h.elements[e];
      if (el.is_leaf()) {
        leaves.push_back(e);
        continue;
      }
      for (int c = el.first_child + 3; c >= el.first_child; --c) open.push_back(c);
    }
  }
  // Children are made after their parents, so they come later.
  for (int e = n - 1; e >= 0; --e) {
    if (h.elements[e].is_leaf()) count[e] = 1;
    if (h.elements[e].parent >= 0) count[h.elements[e].parent] += count[e];
  }
}

}  // namespace

RowScales row_scales(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                     const LinksByElement& by_source, const RowCorrection& how, CorrectionCost* cost) {
  const bool correct = how.correct;
  const int n = static_cast<int>(h.elements.size());
  RowScales rows;
  rows.first.assign(n, -1);
  int size = 0;
  for (int e = 0; e < n; ++e)
    if (h.elements[e].is_leaf()) rows.first[e] = size, size += h.elements[e].level + 1;
  rows.receive.assign(size, 1);
  rows.send.assign(size, 1);
  std::vector<double> linked;  // without correction, per element: the sum of its links' form factors
  if (!correct) {
    linked.assign(n, 0);
    parallel_over(n, [&](int e) {
      for (int k = by_receiver.offset[e]; k < by_receiver.offset[e + 1]; ++k)
        linked[e] += links[by_receiver.order[k]].form_factor;
    });
  }
  std::vector<std::size_t> above;  // per element, the links of its strict ancestors
  std::vector<int> leaf_count;
  std::vector<double> column;  // per leaf: the share of its light that reaches its links' receivers
  if (correct) {
    above.assign(n, 0);
    rows.received_first.assign(n, 0);
    std::size_t pairs = 0;
    for (int e = 0; e < n; ++e) {
      const int parent = h.elements[e].parent;
      if (parent >= 0) above[e] = above[parent] + (by_receiver.offset[parent + 1] - by_receiver.offset[parent]);
      if (h.elements[e].is_leaf()) rows.received_first[e] = pairs, pairs += above[e];
    }
    order_leaves(h, rows.leaves, rows.leaves_first, leaf_count);
    rows.sent_first.assign(links.size() + 1, 0);
    for (std::size_t l = 0; l < links.size(); ++l)
      rows.sent_first[l + 1] = rows.sent_first[l] + leaf_count[links[l].source];
    // These arrays grow with leaves x the links above them, beyond the estimate per leaf and link.
    how.limits.check(h.elements.size(), rows.leaves.size(), links.size(),
                     (pairs + rows.sent_first.back()) * sizeof(float));
    rows.received.assign(pairs, 0);
    rows.sent.assign(rows.sent_first.back(), 0);
    std::vector<double> sends(size, 0);  // per leaf and level: what reaches that ancestor's receivers
    std::atomic<std::uint64_t> rays = 0;
    // The visible form factor from leaf x of a link's receiver to its source, or from leaf x of
    // its source to its receiver: the link's visible fraction of the exact unoccluded one, or
    // where its lines found it partly blocked, what x's own lines find blocked subtracted.
    auto visible_form_factor = [&](const Link& l, int x, int other) {
      const Surface &from = h.elements[x].surface, &to = h.elements[other].surface;
      const double unoccluded = unoccluded_form_factor(from, to, how.tolerance).value;
      if (!how.caster || how.lines <= 0 || l.visibility <= 0 || l.visibility >= 1) return l.visibility * unoccluded;
      int cast = 0;
      const double blocked = blocked_form_factor(from, x, to, other, how.lines, how.seed, *how.caster, cast);
      rays += static_cast<std::uint64_t>(cast);
      return std::max(0.0, unoccluded - blocked);
    };
    // The slot of a level, a leaf's form factors to an ancestor's sources and the power a
    // link's source leaves send along it are each filled by one element, so elements fill
    // theirs in parallel.
    parallel_over(n, [&](int e) {
      const Element& el = h.elements[e];
      const int received_from = by_receiver.offset[e], received_to = by_receiver.offset[e + 1];
      const int sent_from = by_source.offset[e], sent_to = by_source.offset[e + 1];
      if (received_from == received_to && sent_from == sent_to) return;
      parallel_over(leaf_count[e], [&](int i) {
        how.limits.stop.check();
        const int leaf = rows.leaves[rows.leaves_first[e] + i];
        const Surface& x = h.elements[leaf].surface;
        // A leaf's own links were integrated over the leaf already.
        if (leaf != e) {
          float* received = rows.received.data() + rows.received_first[leaf] + above[e];
          for (int k = received_from; k < received_to; ++k) {
            const Link& l = links[by_receiver.order[k]];
            *received++ = static_cast<float>(visible_form_factor(l, leaf, l.source));
          }
        }
        double& sent = sends[rows.first[leaf] + el.level];
        for (int k = sent_from; k < sent_to; ++k) {
          const int index = by_source.order[k];
          const Link& l = links[index];
          const double reaching =
              leaf == e ? l.visibility * unoccluded_form_factor(x, h.elements[l.receiver].surface, how.tolerance).value
                        : visible_form_factor(l, leaf, l.receiver);
          sent += reaching;
          rows.sent[rows.sent_first[index] + i] = static_cast<float>(reaching * x.area);  // power per unit B
        }
      });
    });
    column.assign(n, 0);
    parallel_over(n, [&](int leaf) {
      if (!h.elements[leaf].is_leaf()) return;
      for (int level = 0; level <= h.elements[leaf].level; ++level) column[leaf] += sends[rows.first[leaf] + level];
    });
    if (cost) cost->rays = rays;
  }

  std::atomic<int> clamped = 0;
  std::vector<double> send_scale(correct ? n : 0, 1);
  parallel_over(n, [&](int leaf) {
    const Element& el = h.elements[leaf];
    if (!el.is_leaf()) return;
    const int first = rows.first[leaf];
    double row = 0;  // what the leaf sees, without correction
    if (!correct)
      for (int e = leaf; e >= 0; e = h.elements[e].parent) row += linked[e];
    // Neither can exceed 1 but by quadrature or Monte Carlo error. Without correction, rows
    // are kept to 1, which keeps the iteration a contraction. With it, every link delivers
    // what is sent along it (below), so the columns decide: kept to 1, no power is created,
    // and the iteration contracts in the area-weighted sum of |B| by the largest reflectance.
    // Rows are then left as they are: keeping them to 1 too cut the errors' upper half only,
    // and lost 1.3% of a closed Cornell box's power.
    if (!correct && row > 1) {
      for (int level = 0; level <= el.level; ++level) rows.receive[first + level] /= row;
      ++clamped;
    }
    if (correct && column[leaf] > 1) send_scale[leaf] = 1 / column[leaf], ++clamped;
  });
  rows.clamped = clamped;
  if (!correct) return rows;
  if (!how.cluster_column.empty()) {
    // Links with a cluster end weigh a leaf's light by its centroid's inner integral and a few
    // lines (ClusterLeafLight), not as exactly as the element links. Kept to 1 with the element
    // links' part leaf by leaf, a leaf in a corner (whose element part is large) would lose
    // what the others lack (a furnished room lost 1.4%). So each patch's mean column is kept
    // to 1, by scaling its cluster part. Without, a furnished office created 3% of its power:
    // the element links' part had been kept to 1, but not the whole.
    std::vector<double> area(h.patch_count, 0), element_part(h.patch_count, 0), cluster_part(h.patch_count, 0);
    std::vector<double> part(n, 0);  // per element: its and its ancestors' cluster column
    for (int e = 0; e < n; ++e) {
      const int parent = h.elements[e].parent;
      part[e] = how.cluster_column[e] + (parent >= 0 ? part[parent] : 0);
      const Element& el = h.elements[e];
      if (!el.is_leaf()) continue;
      const int p = el.surface.patch;
      area[p] += el.surface.area;
      element_part[p] += el.surface.area * std::min(column[e], 1.0);
      cluster_part[p] += el.surface.area * part[e];
    }
    std::vector<double> patch_scale(h.patch_count, 1);
    for (int p = 0; p < h.patch_count; ++p)
      if (element_part[p] + cluster_part[p] > area[p])
        patch_scale[p] = std::max(0.0, area[p] - element_part[p]) / cluster_part[p];
    rows.cluster_send.assign(n, 1);
    for (int e = 0; e < n; ++e)
      if (h.elements[e].is_leaf()) rows.cluster_send[e] = patch_scale[h.elements[e].surface.patch];
  }

  // What a link delivers to its receiver's leaves, per unit of the radiosity it carries: the
  // sum of their areas times their form factors to its source (A_R F_RS for a leaf receiver).
  // The power its source leaves send along it is divided by this, not by A_R F_RS, so that
  // each link delivers exactly what is sent along it: the two ends' estimates of F_RS differ
  // by their quadrature and visibility errors, and a closed Cornell box created 0.4-1.8% of
  // its power from the difference.
  std::vector<double> delivered(links.size(), 0);
  parallel_over(n, [&](int e) {
    const Element& el = h.elements[e];
    const int from = by_receiver.offset[e], to = by_receiver.offset[e + 1];
    if (from == to) return;
    if (el.is_leaf()) {
      for (int k = from; k < to; ++k)
        delivered[by_receiver.order[k]] =
            el.surface.area * links[by_receiver.order[k]].form_factor * rows.receive[rows.first[e] + el.level];
      return;
    }
    for (int i = 0; i < leaf_count[e]; ++i) {
      const int leaf = rows.leaves[rows.leaves_first[e] + i];
      const float* received = rows.received.data() + rows.received_first[leaf] + above[e];
      for (int k = from; k < to; ++k) delivered[by_receiver.order[k]] += h.elements[leaf].surface.area * *received++;
    }
  });
  parallel_over(links.size(), [&](std::size_t l) {
    const int* leaves = rows.leaves.data() + rows.leaves_first[links[l].source];
    const double per_delivered = delivered[l] > 0 ? 1 / delivered[l] : 0;
    for (std::size_t k = rows.sent_first[l]; k < rows.sent_first[l + 1]; ++k)
      rows.sent[k] = static_cast<float>(rows.sent[k] * send_scale[*leaves++] * per_delivered);
  });
  return rows;
}

std::vector<double> cluster_columns(const Hierarchy& h, const ClusterTree& t, const std::vector<ClusterLink>& links,
                                    const ClusterLeafLight& light) {
  std::vector<double> column(h.elements.size(), 0);
  for (size_t k = 0; k < links.size(); ++k) {
    const Link& l = links[k].link;
    const double delivered = node_area(t, h, l.receiver) * l.form_factor;  // per unit radiosity carried
    for (std::size_t i = light.sent_first[k]; i < light.sent_first[k + 1]; ++i) {
      const int leaf = light.sent_leaf[i];
      column[leaf] += delivered * light.sent_factor[i] / h.elements[leaf].surface.area;
    }
  }
  return column;
}

RowScales patch_source_scales(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                              const LinksByElement& by_source) {
  RowScales rows = row_scales(h, links, by_receiver, by_source, RowCorrection{.correct = false});
  std::vector<double> sent(h.patch_count, 0);  // sum of A_a F_a,patch / A_patch
  for (int p = 0; p < h.patch_count; ++p)
    for (int k = by_source.offset[p]; k < by_source.offset[p + 1]; ++k) {
      const Link& l = links[by_source.order[k]];
      sent[p] += h.elements[l.receiver].surface.area * l.form_factor / h.elements[p].surface.area;
    }
  for (size_t leaf = 0; leaf < h.elements.size(); ++leaf) {
    const Element& el = h.elements[leaf];
    if (!el.is_leaf()) continue;
    double row = 0;
    for (int k = by_receiver.offset[leaf]; k < by_receiver.offset[leaf + 1]; ++k)
      row += links[by_receiver.order[k]].form_factor;
    const int patch = el.surface.patch;
    if (sent[patch] > 0) rows.send[rows.first[leaf]] = std::min(row, 1.0) / sent[patch];
  }
  return rows;
}

}  // namespace hrad
