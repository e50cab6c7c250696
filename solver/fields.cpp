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
      f.entropy -= x_log_x(std::clamp(l.form_factor, 0.0, 1.0));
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
