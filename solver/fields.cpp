#include "solver/fields.h"

#include <algorithm>

#include "solver/information.h"

namespace hrad {

namespace {

// What the links with a cluster end add to the rows of the leaves they light.
struct LeafTerms {
  double entropy = 0, mutual_information = 0, delta = 0, oracle = 0;
};

// A leaf y below a link's receiving end R gathers F_yS = factor_y F_RS, factor_y its irradiance
// per unit of the link's (ClusterLeafLight), and takes I_RS and delta_RS by its share of the
// power the link delivers, A_y factor_y / A_R. As for an element link, F_yS is spread over the
// source's leaves in proportion to area: -F log F + F H_S, H_S the entropy of the area fractions
// of the source's leaves, a cluster's over all of its patches'.
std::vector<LeafTerms> cluster_link_terms(const Solution& s, const ClusterLeafLight& light,
                                          const std::vector<double>& leaf_area_entropy, double eps) {
  if (s.cluster_links.empty() || light.first.size() != s.cluster_links.size() + 1) return {};
  const ClusterTree& t = s.clusters;
  const Hierarchy& h = s.hierarchy;
  std::vector<double> cluster_entropy(t.clusters.size(), 0);
  for (size_t c = t.clusters.size(); c-- > 0;) {  // children follow their parents
    const Cluster& cl = t.clusters[c];
    for (int child : cl.children) {
      const double share = node_area(t, h, child) / cl.area;
      const double below = is_cluster(child) ? cluster_entropy[cluster_index(child)] : leaf_area_entropy[child];
      cluster_entropy[c] += share * below - x_log_x(share);
    }
  }
  std::vector<LeafTerms> terms(h.elements.size());
  for (size_t k = 0; k < s.cluster_links.size(); ++k) {
    const Link& l = s.cluster_links[k].link;
    const double source_entropy =
        is_cluster(l.source) ? cluster_entropy[cluster_index(l.source)] : leaf_area_entropy[l.source];
    const double receiver_area = node_area(t, h, l.receiver);
    for (size_t i = light.first[k]; i < light.first[k + 1]; ++i) {
      LeafTerms& leaf = terms[light.leaf[i]];
      const double form_factor = std::clamp(light.factor[i] * l.form_factor, 0.0, 1.0);
      const double share = h.elements[light.leaf[i]].surface.area * light.factor[i] / receiver_area;
      leaf.entropy += form_factor * source_entropy - x_log_x(form_factor);
      leaf.mutual_information += share * l.mutual_information;
      leaf.delta += share * l.delta;
      if (eps > 0) leaf.oracle = std::max(leaf.oracle, l.oracle / eps);
    }
  }
  return terms;
}

}  // namespace

void compute_fields(const Scene& scene, Solution& s, double eps, const ClusterLeafLight& light) {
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
  const std::vector<LeafTerms> from_clusters = cluster_link_terms(s, light, leaf_area_entropy, eps);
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
    if (!from_clusters.empty()) {
      const LeafTerms& c = from_clusters[e];
      f.entropy += c.entropy, f.mutual_information += c.mutual_information, f.delta += c.delta;
      f.oracle = std::max(f.oracle, c.oracle);
    }
    if (el.is_leaf()) {
      st.entropy += el.surface.area / scene.total_area * f.entropy;
      st.mutual_information += f.mutual_information;
      st.link_delta += f.delta;
    }
  }
}

}  // namespace hrad
