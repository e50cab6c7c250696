#pragma once
// Link refinement of link hierarchical radiosity: the initial links between patches, the
// oracle-driven splitting of links, and the uniform baseline's regular mesh.

#include <memory>
#include <vector>

#include "solver/oracle.h"
#include "solver/solution.h"

namespace hrad {

class RayCaster;

class Refiner {
 public:
  Refiner(const Scene& scene, const RayCaster& caster, const SolveOptions& options);

  const Oracle* oracle() const { return oracle_.get(); }
  const Rgb& reflectance(const Hierarchy& h, int e) const {
    return scene_.material(scene_.patches[h.elements[e].surface.patch]).reflectance;
  }
  const Rgb& reflectance(const Hierarchy& h, const ClusterTree& t, int node) const {
    return is_cluster(node) ? t.clusters[cluster_index(node)].reflectance : reflectance(h, node);
  }

  // A new link with its oracle factor; its transport too when the oracle's lines provide it.
  Link make_link(const Hierarchy& h, int receiver, int source) const;
  // Computes a link's form factor and information from transport_samples lines, if not yet done.
  void ensure_transport(const Hierarchy& h, Link& link) const;
  void complete_transport(const Hierarchy& h, std::vector<Link>& links) const;

  // Every pair of patches that can interact.
  std::vector<Link> initial_links(const Hierarchy& h) const;

  // A link with a cluster end (its ends are nodes, cluster.h) and its oracle factor, from lines
  // between the two; not sampled where its ends are not well separated (the root's link with
  // itself too), as it is split at once.
  ClusterLink make_cluster_link(const Hierarchy& h, const ClusterTree& t, int receiver, int source) const;
  // Form factors, information and patch shares of the links with a cluster end, from a quarter
  // of cluster_samples lines to 8 times as many, by the share of its receiver's light each
  // brings at the last solve; a link kept from an earlier pass is sampled again if its share
  // now asks for more.
  void complete_cluster_transport(const Hierarchy& h, const ClusterTree& t, std::vector<ClusterLink>& links) const;

  // Refines the links with a cluster end: those not well separated always, by splitting their
  // (larger) cluster; the others where the oracle asks, by splitting the larger end, element or
  // cluster. Links between two elements that result join `links`, for refine(). Returns the
  // links refined.
  int refine_clusters(Hierarchy& h, const ClusterTree& t, std::vector<ClusterLink>& cluster_links,
                      std::vector<Link>& links, double eps) const;

  // Refines with the current radiosities until no link asks for more; returns the links refined.
  // With a leaf budget (max_leaves > 0) the links that ask most are granted first, and each
  // split it refuses raises eps to that link's oracle value: what is refined is then what the
  // raised epsilon asks for, not every split below it that needs no new leaf.
  int refine(Hierarchy& h, std::vector<Link>& links, double& eps) const;

  // The uniform baseline: every patch split regularly to the element area that brings the leaf
  // count closest to `leaves` (a patch's count moves in steps of 4), every leaf gathering from
  // every patch (Cohen's substructuring), no oracle.
  std::vector<Link> uniform_links(Hierarchy& h, int leaves) const;

 private:
  bool splittable(const Element& e) const { return e.surface.area > min_split_area_ && e.level < options_.max_depth; }
  // Which element of the link to split (-1: none), given its current oracle value.
  int element_to_split(const Hierarchy& h, const Link& link, double eps) const;

  const Scene& scene_;
  const RayCaster& caster_;
  const SolveOptions& options_;
  std::unique_ptr<Oracle> oracle_;
  double total_area_, min_split_area_;
};

}  // namespace hrad
