#include "solver/fields.h"

#include <algorithm>

#include "solver/information.h"

namespace hrad {

void compute_fields(const Scene& scene, Solution& s, double eps) {
  const Hierarchy& h = s.hierarchy;
  const LinksByElement g = group_by_receiver(h, s.links);
  s.fields.assign(h.elements.size(), {});
  // Per unit area, so that an ancestor's sums pass to a child in proportion to its area.
  std::vector<double> mi_density(h.elements.size(), 0), delta_density(h.elements.size(), 0);
  // Eq. (6) is over the leaf mesh, but a link stands for its source element whole. Spread over
  // the source's leaves in proportion to area (the link's own constant-kernel approximation),
  // F_ij contributes -F log F + F H(s), H(s) the entropy of the area fractions of s's leaves.
  // Eq. (7) is unchanged by that spreading, so I_dv needs no such term.
  std::vector<double> leaf_area_entropy(h.elements.size(), 0);
  for (size_t e = h.elements.size(); e-- > 0;) {  // children follow their parents
    const Element& el = h.elements[e];
    if (el.is_leaf()) continue;
    for (int c = el.first_child; c < el.first_child + 4; ++c) {
      const double share = h.elements[c].surface.area / el.surface.area;
      leaf_area_entropy[e] += share * leaf_area_entropy[c] - x_log_x(share);
    }
  }
  SolveStats& st = s.stats;
  st.entropy = st.mutual_information = st.link_delta = 0;
  for (size_t e = 0; e < h.elements.size(); ++e) {  // parents precede their children
    const Element& el = h.elements[e];
    ElementFields& f = s.fields[e];
    if (el.parent >= 0) {
      f.entropy = s.fields[el.parent].entropy;
      f.oracle = s.fields[el.parent].oracle;
      mi_density[e] = mi_density[el.parent];
      delta_density[e] = delta_density[el.parent];
    }
    for (int k = g.offset[e]; k < g.offset[e + 1]; ++k) {
      const Link& l = s.links[g.order[k]];
      const double form_factor = std::clamp(l.form_factor, 0.0, 1.0);
      f.entropy += form_factor * leaf_area_entropy[l.source] - x_log_x(form_factor);
      mi_density[e] += l.mutual_information / el.surface.area;
      delta_density[e] += l.delta / el.surface.area;
      if (eps > 0) f.oracle = std::max(f.oracle, l.oracle / eps);
    }
    f.mutual_information = mi_density[e] * el.surface.area;
    f.delta = delta_density[e] * el.surface.area;
    if (el.is_leaf()) {
      st.entropy += el.surface.area / scene.total_area * f.entropy;
      st.mutual_information += f.mutual_information;
      st.link_delta += f.delta;
    }
  }
}

}  // namespace hrad
