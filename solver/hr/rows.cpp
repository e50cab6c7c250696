#include "solver/hr/rows.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "solver/form_factor.h"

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

std::size_t RowScales::bytes() const {
  return first.size() * sizeof(int) + (receive.size() + send.size() + own_send.size()) * sizeof(double) +
         (received_first.size() + sent_first.size()) * sizeof(std::size_t) +
         (received.size() + sent.size()) * sizeof(float) + (leaves.size() + leaves_first.size()) * sizeof(int);
}

RowScales row_scales(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                     const LinksByElement& by_source, bool correct, double tolerance) {
  const int n = static_cast<int>(h.elements.size());
  RowScales rows;
  rows.first.assign(n, -1);
  int size = 0;
  for (int e = 0; e < n; ++e)
    if (h.elements[e].is_leaf()) rows.first[e] = size, size += h.elements[e].level + 1;
  rows.receive.assign(size, 1);
  rows.send.assign(size, 1);
  std::vector<double> linked(n, 0);  // per element, the sum of its links' form factors
  parallel_over(n, [&](int e) {
    for (int k = by_receiver.offset[e]; k < by_receiver.offset[e + 1]; ++k)
      linked[e] += links[by_receiver.order[k]].form_factor;
  });
  std::vector<std::size_t> above;  // per element, the links of its strict ancestors
  std::vector<int> leaf_count;
  std::vector<double> sends;  // per leaf and level: what the leaf sends along that ancestor's links
  if (correct) {
    above.assign(n, 0);
    rows.received_first.assign(n, 0);
    std::size_t pairs = 0;
    for (int e = 0; e < n; ++e) {
      const int parent = h.elements[e].parent;
      if (parent >= 0) above[e] = above[parent] + (by_receiver.offset[parent + 1] - by_receiver.offset[parent]);
      if (h.elements[e].is_leaf()) rows.received_first[e] = pairs, pairs += above[e];
    }
    rows.received.assign(pairs, 0);
    order_leaves(h, rows.leaves, rows.leaves_first, leaf_count);
    rows.sent_first.assign(links.size() + 1, 0);
    for (std::size_t l = 0; l < links.size(); ++l) {
      const int source = links[l].source;
      rows.sent_first[l + 1] = rows.sent_first[l] + (h.elements[source].is_leaf() ? 0 : leaf_count[source]);
    }
    rows.sent.assign(rows.sent_first.back(), 0);
    sends.assign(size, 0);
    // The slot of a level, a leaf's form factors to an ancestor's sources and the weights of a
    // link's source leaves are each filled by one element, so elements fill theirs in parallel.
    parallel_over(n, [&](int e) {
      const Element& el = h.elements[e];
      const int received_from = by_receiver.offset[e], received_to = by_receiver.offset[e + 1];
      const int sent_from = by_source.offset[e], sent_to = by_source.offset[e + 1];
      if (received_from == received_to && sent_from == sent_to) return;
      parallel_over(leaf_count[e], [&](int i) {
        const int leaf = rows.leaves[rows.leaves_first[e] + i];
        const Surface& x = h.elements[leaf].surface;
        // A leaf's own links were integrated over the leaf already.
        if (leaf != e) {
          float* received = rows.received.data() + rows.received_first[leaf] + above[e];
          for (int k = received_from; k < received_to; ++k) {
            const Link& l = links[by_receiver.order[k]];
            const Surface& source = h.elements[l.source].surface;
            *received++ = static_cast<float>(l.visibility * unoccluded_form_factor(x, source, tolerance).value);
          }
        }
        double& sent = sends[rows.first[leaf] + el.level];
        for (int k = sent_from; k < sent_to; ++k) {
          const int index = by_source.order[k];
          const Link& l = links[index];
          const Surface& receiver = h.elements[l.receiver].surface;
          const double reaching = l.visibility * unoccluded_form_factor(x, receiver, tolerance).value;
          sent += reaching;
          if (leaf != e && l.form_factor > 0)
            rows.sent[rows.sent_first[index] + i] =
                static_cast<float>(reaching * x.area / (receiver.area * l.form_factor));
        }
      });
    });
    rows.own_send.assign(n, 1);
  }

  std::atomic<int> clamped = 0;
  parallel_over(n, [&](int leaf) {
    const Element& el = h.elements[leaf];
    if (!el.is_leaf()) return;
    const int first = rows.first[leaf];
    double row = 0, column = 0;  // what the leaf sees, and what its light reaches
    float* received = correct ? rows.received.data() + rows.received_first[leaf] : nullptr;
    if (correct) {
      row = linked[leaf];
      for (std::size_t k = 0; k < above[leaf]; ++k) row += received[k];
      for (int level = 0; level <= el.level; ++level) column += sends[first + level];
    } else {
      for (int e = leaf; e >= 0; e = h.elements[e].parent) row += linked[e];
    }
    // Neither can exceed 1 but by quadrature or Monte Carlo error, which a reflectance near 1
    // would amplify into created power.
    if (row > 1) {
      for (int level = 0; level <= el.level; ++level) rows.receive[first + level] /= row;
      if (correct)
        for (std::size_t k = 0; k < above[leaf]; ++k) received[k] = static_cast<float>(received[k] / row);
      ++clamped;
    }
    if (column > 1) rows.own_send[leaf] = 1 / column;
  });
  rows.clamped = clamped;
  if (correct)
    parallel_over(links.size(), [&](std::size_t l) {
      const int* leaves = rows.leaves.data() + rows.leaves_first[links[l].source];
      for (std::size_t k = rows.sent_first[l]; k < rows.sent_first[l + 1]; ++k)
        rows.sent[k] = static_cast<float>(rows.sent[k] * rows.own_send[*leaves++]);
    });
  return rows;
}

RowScales patch_source_scales(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                              const LinksByElement& by_source) {
  RowScales rows = row_scales(h, links, by_receiver, by_source, false, 0);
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
