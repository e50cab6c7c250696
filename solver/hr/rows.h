#pragma once
// Corrections that make a hierarchy of links behave, for each leaf, like links of the leaf's own.
//
// Hierarchical radiosity hands a leaf the links of its ancestors, with form factors averaged
// over the ancestors, not over the leaf: a leaf's row then need not sum to what the leaf sees
// (1 in a closed scene), and even a constant radiosity is not reproduced next to a shared
// edge. Symmetrically, a source element's links carry its leaves' radiosity in proportion to
// their areas, not to how much of it each leaf sends along each link: a face next to a coarse
// floor element gets the element's mean, though it sees mostly the floor at its foot.
//
// Both are corrected per link and leaf, with visible form factors of the leaf's own: the
// unoccluded one integrated exactly (unoccluded_form_factor) times the link's visible fraction,
// or, where the link's lines found it partly blocked, minus what the leaf's own few lines find
// blocked (otherwise a floor leaf in a block's shadow takes the visibility of its coarse
// ancestor's links: a strip at the short block's foot gathered 0.039 for 0.021):
// - receiving: each link of an ancestor reaches the leaf with F(leaf, S_j), not F(ancestor, S_j);
// - sending: a link from source S to R carries sum_x B_x A_x F(x, R) / (A_R F_RS) over the
//   leaves x of S: what they send to R, by reciprocity, with A_R F_RS as R's leaves sum it, so
//   that every link delivers exactly what is sent along it.
// A leaf's lines go to its partly visible links by their shares of its row (of what it gathers,
// weighed by the sources' radiosities) and column, as many as keep the lines' noise in each
// within RowCorrection::noise; where the leaf is the source, also by its share of what the
// receiver gathers along the link. Eight lines for every link and leaf, as before, spent most
// rays on links that carry little, and left a leaf's column (so a closed box's power) with the
// noise of the few that carry much: KS lost 0.73% of a closed Cornell box, now 0.3%.
// A leaf's form factor to an element serves once, whether that element is one of its sources
// or one of its receivers (a third of the pairs, on TP's Cornell box at 5,000 leaves).
// Together they approximate F(y, x) between the leaves y of R and x of S by the separable
// F(y, S) F(R, x) / F(R, S). One ratio per ancestor and level instead, such as
// sum_j F(leaf, S_j) / sum_j F(ancestor, S_j), would lump the links: at a corner, where a leaf
// sees the adjacent wall far more than its ancestor does, the wall's weight would scale the
// light's contribution too, and leaves of different depths would alternate.
// Where a link is smooth at an end (wholly visible, the end small next to the distance and to
// its height above the other's plane), F(x, other end) is a quadratic across that end, and its
// leaves take their factors from it: a receiver's leaves through a quadratic field of
// irradiance pushed down its quadtree, a source's through its leaves' moments pulled up. On
// TI's Cornell box this spared three fifths of the pairs and a sixth of the corrections' time, and
// moved no error; the leaves' own rules had read those pairs 0.05% high on average.
//
// Power is then conserved link by link, and what a leaf sends in all sums to its column,
// sum_R F(x, R) over its links' receivers: 1 in a closed scene, to quadrature and visibility
// error. Columns above 1 are scaled to 1, so no power is created and the iteration contracts.
// A constant radiosity and a single unoccluded source are reproduced to quadrature accuracy.
// The figures are measured in tests/row_corrections_test.cpp.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/cluster.h"
#include "solver/limits.h"
#include "solver/link.h"
#include "solver/uninitialized.h"

namespace hrad {

struct RowScales {
  // Factors per leaf and level of its ancestry (the leaf's own level included): leaf e's are at
  // first[e] + level; first is -1 for an interior element. Without correction only rows that
  // sum above 1 (quadrature or Monte Carlo error) differ from 1, scaled to 1, which keeps the
  // iteration a contraction.
  std::vector<int> first;
  std::vector<double> receive;  // on what the ancestor at that level gathered
  std::vector<double> send;     // on the leaf's radiosity in what that ancestor sends, by area

  // With correction, per leaf: F(leaf, S_j) times the link's visible fraction for each link of
  // its ancestors that has factors per leaf (below), root first and each ancestor's links in
  // by_receiver order, from received_first[leaf].
  std::vector<std::size_t> received_first;
  UninitializedVector<float> received;
  // With correction, per link: the weight of each leaf of its source (in the order of leaves,
  // from leaves_first[source]) in the radiosity the link carries, from sent_first[link]; or
  // for a link smooth at its source, the 6 coefficients of its quadratic, over what it delivers.
  std::vector<int> leaves, leaves_first;
  UninitializedVector<std::size_t> sent_first;
  UninitializedVector<float> sent;

  // Links smooth at an end (smooth_across: wholly visible, and F(x, other end) a quadratic
  // across that end, an interior element) take their leaves' form factors from the quadratic,
  // in the monomials of the leaf's centroid's offset from that end's (form_factor.h), instead
  // of one per leaf: TI at its fixed epsilon for 20,000 leaves, 8.5 M of 14.4 M receiving pairs
  // (0.77 M links) and 11.9 M of 19.3 M sending ones (1.23 M links). Axes per patch.
  // Receiving: by_receiver has each element's smooth links after the others, from
  // smooth_from[e]; their quadratics, 6 coefficients each, in received_quadratic from
  // received_quadratic_first[e].
  std::vector<int> smooth_from;
  std::vector<std::size_t> received_quadratic_first;
  UninitializedVector<float> received_quadratic;
  // Sending: per link, whether sent holds its quadratic; per leaf, the factor that keeps its
  // column to 1 (the stored weights have it already).
  std::vector<std::uint8_t> sent_quadratic;
  std::vector<double> column_scale;
  std::vector<PlaneAxes> axes;

  // With correction and clustering, per element: the factor on a leaf's radiosity in what links
  // with a cluster end carry from it (1 for an interior element); empty without clustering.
  std::vector<double> cluster_send;

  int clamped = 0;  // leaves whose row (without correction) or column (with) summed above 1, scaled to 1

  bool per_link() const { return !received_first.empty(); }
  double receiving(int leaf, int level) const { return receive[first[leaf] + level]; }
  double sending(int leaf, int level) const { return send[first[leaf] + level]; }
};

struct RowCorrection {
  bool correct = true;      // false: only rows above 1 are scaled, and by_source is not read
  double tolerance = 1e-2;  // of the unoccluded form factors' cubature
  bool smooth = true;       // quadratics for the links smooth at an end (RowScales)
  // With a caster: lines from each leaf for each partly visible link of its ancestry, and for
  // each partly visible link its leaves are a coarse source of, in proportion to the link's
  // share of the leaf's row or column, enough for the lines' standard deviation in the row (in
  // what the leaf gathers) and in the column to be `noise`, one at least and `lines` at most.
  // Without a caster, the links' fractions.
  const RayCaster* caster = nullptr;
  double noise = 1e-2;
  int lines = 64;
  std::uint64_t seed = 1;
  // Per element, what it sends along links with a cluster end, per unit of its area and
  // radiosity (cluster_columns): part of its leaves' columns, kept to 1 with the rest. Empty
  // without clustering.
  std::vector<double> cluster_column{};
  // Checked before the per-link and leaf arrays are made, with their bytes, and while they fill.
  Limits limits{};
};

struct CorrectionCost {
  std::uint64_t rays = 0;
};

// For RowCorrection::cluster_column: per leaf, the sum over the links with a cluster end that
// carry its light of A_R F_RS times its weight in them (light's sending part) / its area.
std::vector<double> cluster_columns(const Hierarchy& h, const ClusterTree& t, const std::vector<ClusterLink>& links,
                                    const ClusterLeafLight& light);

// With correction and how.smooth, each element's links in by_receiver are reordered, its smooth
// ones last (RowScales::smooth_from).
RowScales row_scales(const Hierarchy& h, const std::vector<Link>& links, LinksByElement& by_receiver,
                     LinksByElement by_source, const RowCorrection& how, CorrectionCost* cost = nullptr);

// The sending correction for a mesh whose leaves gather from whole patches (the uniform
// baseline), at the cost of one pass over the links: the receivers of a patch's links tile what
// it sees, so a leaf's light reaches F(leaf, receivers) = its own row, by reciprocity. It is one
// factor per leaf (the per-link one would cost leaves x links).
RowScales patch_source_scales(const Hierarchy& h, const std::vector<Link>& links, LinksByElement& by_receiver,
                              const LinksByElement& by_source);

}  // namespace hrad
