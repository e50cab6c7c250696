#pragma once
// Jacobi iteration of B = E + rho H on a set of links: every element gathers along its links
// from what the sources send, then each patch's quadtree pushes irradiance down and pulls
// radiosity up, with the leaves' receiving and sending factors (rows.h). With correction, a
// leaf gathers along its ancestors' links itself, with its own form factors. Links with a cluster
// end gather too, each patch of a cluster end taking and giving its share (cluster.h).

#include <array>
#include <utility>
#include <vector>

#include "solver/cluster.h"
#include "solver/hr/rows.h"

namespace hrad {

// A quadratic across an element (coefficients of its monomials, form_factor.h), or the
// moments of one, per channel: for RowScales's smooth links.
using RgbQuadratic = std::array<Rgb, 6>;

struct Iteration {
  int count = 0;
  double residual = 0;
  bool converged = false;
};

class Gatherer {
 public:
  Gatherer(const Scene& scene, Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
           const RowScales& rows, ClusterTree& clusters, const std::vector<ClusterLink>& cluster_links,
           const ClusterLeafLight& leaf_light);

  Iteration solve(double tolerance, int max_iterations, const StopToken& stop = {});
  // Power absorbed by the leaves, from the irradiance they gathered (black patches count too).
  Rgb absorbed() const;

 private:
  // With correction: the radiosity each link carries, from its source's leaves.
  void send_along_links();
  // Per element, sum over its leaves x of A_x B_x (column scale) times the monomials of x's
  // offset from it: what a link smooth at its source carries, with the link's quadratic.
  void pull_moments();
  Rgb carried(int link) const {
    if (!rows_.per_link()) return sent_[links_[link].source];
    const CarriedRgb& c = carried_[link];
    return {c.r, c.g, c.b};
  }
  void gather();
  // Along the links with a cluster end, into from_clusters_.
  void gather_clusters();
  // Pushes irradiance down and pulls radiosity up through the quadtree below e; path holds e's
  // ancestors. Returns (largest change, largest B) of the leaves below e, as the max channel.
  std::pair<double, double> push_pull(int e, std::vector<int>& path);

  const Scene& scene_;
  Hierarchy& h_;
  const std::vector<Link>& links_;
  const LinksByElement& by_receiver_;
  const RowScales& rows_;
  // Per element, the radiosity its links carry: its leaves' B, weighted by sending factors; as of
  // the last iteration, and as the current one builds it.
  std::vector<Rgb> sent_, next_sent_;
  // Per link, with correction, in single precision: there are millions.
  struct CarriedRgb {
    float r = 0, g = 0, b = 0;
  };
  std::vector<CarriedRgb> carried_;
  std::vector<RgbQuadratic> moments_;
  // Per element, the irradiance along its smooth links as a quadratic across it, that of its
  // ancestors' added once push_pull reaches it.
  std::vector<RgbQuadratic> smooth_irradiance_;
  ClusterTree& clusters_;
  const std::vector<ClusterLink>& cluster_links_;
  std::vector<Rgb> from_clusters_;  // per leaf: what it gathers along links with a cluster end
  // Those links in a fixed number of consecutive parts with about as many entries each, every
  // part gathering into its own copy of from_clusters_: in parallel, and added in the same order
  // whatever the threads. Many links share a leaf.
  static constexpr int cluster_parts = 4;
  std::vector<std::size_t> part_first_;  // cluster_parts + 1 link indices
  std::vector<std::vector<Rgb>> part_light_;
  std::vector<Rgb> cluster_sent_;       // per element: its leaves' radiosity as links with a cluster end carry it
  const ClusterLeafLight& leaf_light_;  // how those links light the leaves
};

}  // namespace hrad
