#include "solver/hr/rows.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "solver/form_factor.h"

namespace hrad {

RowScales row_scales(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                     const LinksByElement& by_source, bool correct, double tolerance) {
  const int n = static_cast<int>(h.elements.size());
  RowScales rows;
  rows.first.assign(n, -1);
  int size = 0;
  for (int e = 0; e < n; ++e)
    if (h.elements[e].is_leaf()) rows.first[e] = size, size += h.elements[e].level + 1;
  // Per leaf and level: what the ancestor's links deliver integrated over the leaf, and what
  // the leaf would send along the links the ancestor is the source of. The slot of a level is
  // filled by the one ancestor at that level, so ancestors can fill theirs in parallel.
  std::vector<double> seen(size, 0), sends(size, 0);
  std::vector<double> linked(n, 0), sent(n, 0);  // per element, as its links have it
  auto parallel_over = [](int count, auto body) {
    tbb::parallel_for(tbb::blocked_range<int>(0, count), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i != r.end(); ++i) body(i);
    });
  };
  parallel_over(n, [&](int e) {
    const Element& el = h.elements[e];
    for (int k = by_receiver.offset[e]; k < by_receiver.offset[e + 1]; ++k)
      linked[e] += links[by_receiver.order[k]].form_factor;
    if (!correct) return;
    struct End {
      const Surface* surface;
      double visibility;
    };
    std::vector<End> sources, receivers;
    for (int k = by_receiver.offset[e]; k < by_receiver.offset[e + 1]; ++k) {
      const Link& l = links[by_receiver.order[k]];
      sources.push_back({&h.elements[l.source].surface, l.visibility});
    }
    for (int k = by_source.offset[e]; k < by_source.offset[e + 1]; ++k) {
      const Link& l = links[by_source.order[k]];
      receivers.push_back({&h.elements[l.receiver].surface, l.visibility});
      sent[e] += h.elements[l.receiver].surface.area * l.form_factor / el.surface.area;
    }
    if (sources.empty() && receivers.empty()) return;
    std::vector<int> leaves, open{e};
    while (!open.empty()) {
      const int d = open.back();
      open.pop_back();
      if (h.elements[d].is_leaf())
        leaves.push_back(d);
      else
        for (int c = h.elements[d].first_child; c < h.elements[d].first_child + 4; ++c) open.push_back(c);
    }
    parallel_over(static_cast<int>(leaves.size()), [&](int i) {
      const int leaf = leaves[i];
      const Surface& x = h.elements[leaf].surface;
      const int slot = rows.first[leaf] + el.level;
      // A leaf's own links were integrated over the leaf already.
      if (leaf == e) {
        seen[slot] = linked[e];
      } else {
        for (const End& s : sources)
          seen[slot] += s.visibility * unoccluded_form_factor(x, *s.surface, tolerance).value;
      }
      for (const End& r : receivers)
        sends[slot] += r.visibility * unoccluded_form_factor(x, *r.surface, tolerance).value;
    });
  });

  rows.receive.assign(size, 1);
  rows.send.assign(size, 1);
  std::atomic<int> clamped = 0;
  parallel_over(n, [&](int leaf) {
    const Element& el = h.elements[leaf];
    if (!el.is_leaf()) return;
    const int first = rows.first[leaf];
    double row = 0, column = 0;  // what the leaf sees, and what its light reaches
    for (int e = leaf; e >= 0; e = h.elements[e].parent) {
      const int slot = first + h.elements[e].level;
      if (!correct) {
        row += linked[e];
        continue;
      }
      if (linked[e] > 0) rows.receive[slot] = seen[slot] / linked[e];
      row += seen[slot];
      if (sent[e] > 0) rows.send[slot] = sends[slot] / sent[e];
      column += sends[slot];
    }
    // Neither can exceed 1 but by quadrature or Monte Carlo error, which a reflectance near 1
    // would amplify into created power.
    if (row > 1) {
      for (int level = 0; level <= el.level; ++level) rows.receive[first + level] /= row;
      ++clamped;
    }
    if (column > 1)
      for (int level = 0; level <= el.level; ++level) rows.send[first + level] /= column;
  });
  rows.clamped = clamped;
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
