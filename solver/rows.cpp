#include "solver/rows.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "solver/form_factor.h"

namespace hrad {

namespace {
LinksByElement group_by(const Hierarchy& h, const std::vector<Link>& links, int Link::*end) {
  LinksByElement g;
  g.offset.assign(h.elements.size() + 1, 0);
  for (const Link& l : links) ++g.offset[l.*end + 1];
  for (size_t e = 0; e < h.elements.size(); ++e) g.offset[e + 1] += g.offset[e];
  g.order.resize(links.size());
  std::vector<int> next(g.offset.begin(), g.offset.end() - 1);
  for (size_t k = 0; k < links.size(); ++k) g.order[next[links[k].*end]++] = static_cast<int>(k);
  return g;
}
}  // namespace

LinksByElement group_by_receiver(const Hierarchy& h, const std::vector<Link>& links) {
  return group_by(h, links, &Link::receiver);
}
LinksByElement group_by_source(const Hierarchy& h, const std::vector<Link>& links) {
  return group_by(h, links, &Link::source);
}

RowScales row_scales(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                     const LinksByElement& by_source, bool correct, double tolerance) {
  RowScales rows;
  rows.first.assign(h.elements.size(), -1);
  int size = 0;
  for (size_t e = 0; e < h.elements.size(); ++e)
    if (h.elements[e].is_leaf()) rows.first[e] = size, size += h.elements[e].level + 1;
  rows.receive.assign(size, 1);
  rows.send.assign(size, 1);

  std::atomic<int> clamped = 0;
  tbb::parallel_for(
      tbb::blocked_range<int>(0, static_cast<int>(h.elements.size())), [&](const tbb::blocked_range<int>& r) {
        for (int leaf = r.begin(); leaf != r.end(); ++leaf) {
          const Element& el = h.elements[leaf];
          if (!el.is_leaf()) continue;
          double* receive = &rows.receive[rows.first[leaf]];
          double* send = &rows.send[rows.first[leaf]];
          double row = 0, column = 0;  // what the leaf sees, and what its light reaches
          for (int e = leaf; e >= 0; e = h.elements[e].parent) {
            const int level = h.elements[e].level;
            double linked = 0, seen = 0;
            for (int k = by_receiver.offset[e]; k < by_receiver.offset[e + 1]; ++k) {
              const Link& l = links[by_receiver.order[k]];
              linked += l.form_factor;
              // A leaf's own links were integrated over the leaf already.
              if (correct && e != leaf)
                seen +=
                    l.visibility * unoccluded_form_factor(el.surface, h.elements[l.source].surface, tolerance).value;
            }
            if (!correct || e == leaf) seen = linked;
            if (linked > 0) receive[level] = seen / linked;
            row += seen;
            if (!correct) continue;
            double sent = 0, sends = 0;  // as linked from the ancestor, and from the leaf
            for (int k = by_source.offset[e]; k < by_source.offset[e + 1]; ++k) {
              const Link& l = links[by_source.order[k]];
              const Surface& receiver = h.elements[l.receiver].surface;
              sent += receiver.area * l.form_factor / h.elements[e].surface.area;
              sends += l.visibility * unoccluded_form_factor(el.surface, receiver, tolerance).value;
            }
            if (sent > 0) send[level] = sends / sent;
            column += sends;
          }
          // Neither can exceed 1 but by quadrature or Monte Carlo error, which a reflectance near 1
          // would amplify into created power.
          if (row > 1) {
            for (int level = 0; level <= el.level; ++level) receive[level] /= row;
            ++clamped;
          }
          if (column > 1)
            for (int level = 0; level <= el.level; ++level) send[level] /= column;
        }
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
