#pragma once
// Volume clusters above the patches (Smits, Arvo and Greenberg 1994; Sillion 1995): a bounding
// volume tree whose leaves are the patches, so that link HR can start from one link, the root
// cluster with itself, and refine it down to where light is exchanged, instead of linking
// every pair of patches.
//
// A cluster stands for its patches as a whole: its area is theirs, its radiosity their
// area-weighted mean, and a link with a cluster end has the form factor of the patches it
// stands for, area-averaged over the receiver's, F_RS = 1/A_R sum_{p in R} sum_{q in S} A_p F_pq,
// estimated by lines between area-uniform points with each patch's own orientation (so it is
// bounded by the orientations, not isotropic). The leaves below each end take a part of the
// link's power, and give one to the radiosity it carries, by their own orientation and
// visibility toward the other end (ClusterLeafLight): a lamp's emitting patches face its desk,
// its shade's the room, and sending the cluster's mean radiosity to the room created power.
// Power is conserved link by link: A_R F_RS B_S arrives.
//
// Links with a cluster end are kept only between ends that are far apart for their sizes (see
// well_separated): there the kernel is bounded and its lines estimate it well. Others are split
// before any oracle is asked.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "solver/hierarchy.h"
#include "solver/limits.h"
#include "solver/link.h"

namespace hrad {

class Oracle;
class RayCaster;

// An end of a link with a cluster end: an element (>= 0) or a cluster (< 0).
constexpr bool is_cluster(int node) { return node < 0; }
constexpr int cluster_node(int cluster) { return ~cluster; }
constexpr int cluster_index(int node) { return ~node; }

struct Cluster {
  Box bounds;          // of its patches
  double radius = 0;   // half the bounds' diagonal
  double area = 0;     // of its patches
  Rgb reflectance;     // the largest of its patches', per channel: the oracles' rho_i
  bool emits = false;  // whether any of its patches emits
  // Where all its patches lie in one plane and face one way (the pieces of a cut wall), that
  // plane, dot(plane_normal, x) = plane_offset: no light passes between it and what lies behind
  // or within it.
  bool planar = false;
  Vec3 plane_normal;
  double plane_offset = 0;
  // Where those patches also tile a convex triangle or quad (a cut wall, or a part of it cut
  // along its grid), that polygon: the cluster then exchanges light as an element of that shape
  // would, its inner integrals exact, and needs no separation from what it links to.
  bool flat = false;
  Surface outline;
  Rgb radiosity;                  // the area-weighted mean of its patches'
  int parent = -1;                // a cluster index; -1 for the root
  std::array<int, 2> children{};  // nodes
  int first = 0, count = 0;       // its patches: ClusterTree::order[first .. first + count)
  int level = 0;                  // 0 for the root
};

// The share of a link's power that one patch of a cluster end takes (receiving) or gives
// (sending): a cluster's patches face many ways, and what each exchanges follows its
// orientation toward the other end and whether it sees it, not its area (cluster.cpp,
// orientation_shares). Shares from the transport's own lines were unbiased but put 30% of a
// cluster's light on a patch of 0.2% of its area, whose row then summed to 6 in a furnace.
struct PatchShare {
  int patch = -1;
  float share = 0;  // of the cluster end's total, which sums to 1
};

struct PatchShares {
  std::vector<PatchShare> receiving, sending;
};

// A link with a cluster end: receiver and source are nodes.
struct ClusterLink {
  Link link;
  // For a cluster end with transport, where the other end is too large to weigh its leaves by
  // (ClusterLeafLight); none otherwise, as for most links, so held apart (two empty vectors in
  // each of a cut box's million links had its peak above the memory budget).
  std::shared_ptr<const PatchShares> shares;
  int points = 0;  // of its transport (cluster_transport); 0 before it

  const std::vector<PatchShare>& receiving() const { return shares ? shares->receiving : none(); }
  const std::vector<PatchShare>& sending() const { return shares ? shares->sending : none(); }

 private:
  static const std::vector<PatchShare>& none() {
    static const std::vector<PatchShare> empty;
    return empty;
  }
};

struct ClusterTree {
  std::vector<Cluster> clusters;    // clusters[0] is the root; empty for a scene of one patch
  std::vector<int> order;           // the patches, each cluster's consecutive
  std::vector<double> area_before;  // area_before[k]: the area of order[0 .. k)
  std::vector<int> parent;          // per patch, the cluster that holds it directly; -1 if none
  std::vector<int> position;        // per patch, its index in order
  std::vector<AreaMap> area_map;    // per patch, for its points: lines to clusters sample many

  int root() const { return clusters.empty() ? 0 : cluster_node(0); }
};

// Median splits along the longest axis of the patches' centroids, down to single patches; where
// a cluster's patches form a few sheets (coplanar patches joined corner to corner, at most a
// quarter as many as patches), the split keeps each sheet whole, and within a sheet each tile
// (pieces that tile a convex triangle or quad), so that walls cut into many pieces make flat
// clusters down from the walls, not clusters that straddle each corner (cluster_tree.cpp).
ClusterTree build_cluster_tree(const Scene& scene);

// How far a point may lie off a plane and still be in it, relative to the size of what is tested.
constexpr double plane_tolerance = 1e-9;

// The polygon a node exchanges light through as a whole: an element's, or a flat cluster's
// outline; none (nullptr) for another cluster.
const Surface* node_polygon(const ClusterTree& t, const Hierarchy& h, int node);

// The area, bounds and radius of a node.
double node_area(const ClusterTree& t, const Hierarchy& h, int node);
Box node_bounds(const ClusterTree& t, const Hierarchy& h, int node);
double node_radius(const ClusterTree& t, const Hierarchy& h, int node);
const Rgb& node_radiosity(const ClusterTree& t, const Hierarchy& h, int node);

// Whether a link may join two nodes, one of them a cluster: apart by at least the radius of the
// (larger) cluster without a polygon, whose points' kernel to the other is then below
// 1 / (pi r^2). An element or flat cluster end may be larger or nearer: the transport integrates
// its polygon exactly from each point of the other end, as between elements.
// A cluster that holds an emitter is never a source: direct light, most of the power, would be
// averaged with its dark patches' (the oracles' few lines missed the Cornell box's light in a
// cluster with a larger patch, and gave a link from it an oracle value of 0).
bool well_separated(const ClusterTree& t, const Hierarchy& h, int receiver, int source);
// Which end of a link that is not well separated to split: the larger of its clusters that keep
// it so (those without a polygon, and an emitting source).
int end_to_separate(const ClusterTree& t, const Hierarchy& h, int receiver, int source);

// Whether any light can pass between the two nodes: false where an end with a plane (an
// element, or a cluster whose patches share one) has the other's whole bounds behind or in it,
// or where every patch of a cluster end has the other end behind or in its plane.
bool nodes_can_interact(const ClusterTree& t, const Hierarchy& h, int receiver, int source);

// Lines between two nodes, at least one a cluster: `points` area-stratified points over the
// receiver's patches, each joined to `lines_per_point` over the source's, their kernel with
// each point's own normal (eq. 2). samples.unoccluded holds A_S times the mean kernel without
// visibility; without with_visibility no line is cast and every one counts as visible.
LinkSamples sample_nodes(const ClusterTree& t, const Hierarchy& h, int receiver, int source, int points,
                         int lines_per_point, std::uint64_t seed, const RayCaster& caster, bool with_visibility = true);

// F_RS of a link with a cluster end from `points` stratified points on an end without a polygon
// (node_polygon). Where the other end has one (an element, a flat cluster), each point's exact
// inner integral to it (point_to_polygon; by reciprocity where that end receives) less what lines
// find blocked: bounded, where point pairs next to a large element have a kernel that varies by
// orders of magnitude. Between two clusters without one, the point pairs' mean kernel. Between
// two polygons, as between elements (next). samples.kernel holds the lines' visible kernels.
struct ClusterTransport {
  double form_factor = 0;
  double visibility = 1;
  std::vector<double> kernel;
  std::vector<PatchShare> receiving, sending;  // of the cluster ends, by their patches' orientation
  int rays = 0;
};
// Between two polygons, F_RS is their unoccluded form factor to `tolerance` (as an element
// link's) times the lines' visible fraction.
ClusterTransport cluster_transport(const ClusterTree& t, const Hierarchy& h, int receiver, int source, int points,
                                   std::uint64_t seed, const RayCaster& caster, double tolerance);

// The oracle's g(R, S) on a link with a cluster end, from its own lines between the nodes, or
// where it casts none (TP and TI, whose F_ij leaves visibility out) from the kernel of
// transport_samples point pairs, without rays: no closed form stands for a cluster; between two
// polygons (node_polygon), cheap_form_factor as between elements. Adds the lines cast to *rays
// where given.
double cluster_oracle_factor(const Oracle& oracle, const ClusterTree& t, const Hierarchy& h, int receiver, int source,
                             double total_area, int transport_samples, std::uint64_t seed, const RayCaster& caster,
                             int* rays = nullptr);

// A link with a cluster end given its transport from `samples` lines (cluster_transport): F_RS,
// visibility, information (eq. 11) and the patch shares of its cluster ends.
void set_cluster_transport(ClusterLink& link, const ClusterTree& t, const Hierarchy& h, int samples, std::uint64_t seed,
                           const RayCaster& caster, double total_area, double tolerance);

// The child of a cluster node that holds a patch below it: a cluster node, or the patch itself
// (-1 if the patch is not below it).
int child_holding(const ClusterTree& t, int node, int patch);

// How a link with a cluster end lights the leaves below its receiver and what it carries from
// those below its source. Receiving: per link, the leaves and the irradiance each gets per unit
// of the link's own (F_RS times what it carries). Sending: the leaves and the weight of each
// one's radiosity in what the link carries. A leaf's part follows its own inner integral to the
// other end, F(c_y, other) at its centroid (summed over a cluster's patches; inner_integral to
// `tolerance`, which takes the kernel where the patch is far for its size), times the
// visible fraction of its lines where the link is partly visible, across a cluster end's
// leaves as a whole: `lines` for a sending leaf; for a receiving one, that (or half as many,
// where a leaf is lit by a hundred links with a cluster end or more on average) times the
// share_scale of the link's share of its end's light. Where the other end is a cluster of more
// than weighed_patches patches, each patch of a cluster end keeps its PatchShare and its leaves
// weigh by area. A whole floor lit uniformly by a block's cluster was the worst of the Cornell
// box with KS.
// The largest cluster whose patches' inner integrals weigh the leaves at a link's other end
// (each leaf costs one per patch); beyond, patch shares (PatchShare) stand in.
constexpr int weighed_patches = 16;

// What each node received at the last solve, per channel: its leaves' irradiance times their
// area (a leaf split since has its parent's irradiance).
struct ReceivedLight {
  std::vector<Rgb> by_element;
  std::vector<Rgb> before;  // before[k]: by the patches order[0 .. k)
};
ReceivedLight received_light(const ClusterTree& t, const Hierarchy& h);
Rgb received_by(const ClusterTree& t, const ReceivedLight& r, int node);

// The share of its receiver's light at the last solve that a link brings, A_R F_RS B_S over
// what R received, the largest over the channels (0 where R received nothing yet): where it is
// large, the link's noise is its receiver's, and the link takes more lines (share_scale).
double share_of_light(const ClusterTree& t, const Hierarchy& h, const ReceivedLight& r, const Link& l);
// 1 where a link brings less than 1/512 of its receiver's light (one of hundreds that light it,
// whose noise averages out), up to max_share_scale, by powers of two at most 1 + 512 share: steps
// that a solve's small changes seldom cross.
constexpr int max_share_scale = 32;
int share_scale(double share);

// A link's entries depend on its ends, the leaves below them, its visibility and the lines
// alone, so each solve of a refinement keeps those of the links that refinement left as they
// were: given the previous solve's, a link whose ends still have as many leaves below them (a
// subdivision adds three) and the same visibility takes its entries, in RenderPark's office
// most of them. The previous solve's arrays are taken over where the links kept are in its
// order (they are after a refinement), so that it is left without entries. A link that its
// lines find wholly hidden (F_RS = 0) has none.
struct ClusterLeafLight {
  std::vector<std::size_t> first;  // per link, into leaf and factor; one past the last at the end
  std::vector<int> leaf;
  std::vector<float> factor;
  std::vector<std::size_t> sent_first;  // likewise, for the sending leaves
  std::vector<int> sent_leaf;
  std::vector<float> sent_factor;
  // Per link, what its entries were weighed for: its ends, the leaves below each, its visibility.
  std::vector<int> receiver, source, receiver_leaves, source_leaves;
  std::vector<double> visibility;
  std::vector<int> receiving_lines;  // per link, the lines each leaf below its receiver took
  int lines = 0;                     // each sending leaf's; the receiving ones' unit
  std::uint64_t rays = 0;            // cast for the links weighed anew
  int kept = 0;                      // links whose entries came from the previous solve's
};
ClusterLeafLight cluster_leaf_light(const ClusterTree& t, const Hierarchy& h, const std::vector<ClusterLink>& links,
                                    const RayCaster& caster, double tolerance, int lines = 4, std::uint64_t seed = 1,
                                    int max_patches = weighed_patches, const StopToken& stop = {},
                                    ClusterLeafLight* previous = nullptr);

// Pulls radiosity up from the patches: each cluster's is the area-weighted mean of its patches'.
void pull_cluster_radiosity(ClusterTree& t, const Hierarchy& h);

}  // namespace hrad
