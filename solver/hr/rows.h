#pragma once
// Corrections that make a hierarchy of links behave, for each leaf, like links of the leaf's own.
//
// Hierarchical radiosity hands a leaf the links of its ancestors, with form factors averaged
// over the ancestors, not over the leaf: a leaf's row then need not sum to what the leaf sees
// (1 in a closed scene), and even a constant radiosity is not reproduced next to a shared
// edge. Symmetrically, a source element's links carry its leaves' power in proportion to their
// areas, not to how much of it each leaf sends along those links: power is created or lost
// where radiosity varies inside a coarse source.
//
// Both are corrected per leaf and per level of its ancestry, from form factors of the leaf's
// own, integrated exactly without visibility (unoccluded_form_factor) times the link's visible
// fraction, so no new rays:
// - receiving: what the ancestor at level k gathered reaches the leaf scaled by
//   sum_j F(leaf, S_j) / sum_j F(ancestor, S_j) over that ancestor's links;
// - sending: the leaf's radiosity enters the radiosity that its ancestor at level k sends with
//   weight sum_a F(leaf, R_a) / sum_a (A_a F_a,ancestor / A_ancestor) over the links the ancestor
//   is the source of (reciprocity: what the leaf sends to R_a, over what its ancestor sends).
// The leaves of an element tile it, so each side's factors average to 1 over them (to
// quadrature accuracy): the corrections move power between leaves, they do not make it, and in
// a closed scene what is absorbed is what is emitted. A constant radiosity and a single
// unoccluded source are reproduced exactly.

#include <vector>

#include "solver/link.h"

namespace hrad {

// Factors per leaf and level of its ancestry (the leaf's own level included).
struct RowScales {
  std::vector<int> first;       // per element: leaf e's factors are at first[e] + level; -1 if interior
  std::vector<double> receive;  // on what the ancestor at that level gathered
  std::vector<double> send;     // on the leaf's radiosity in what that ancestor sends
  int clamped = 0;              // leaves whose row summed above 1 (quadrature or Monte Carlo error), scaled to 1

  double receiving(int leaf, int level) const { return receive[first[leaf] + level]; }
  double sending(int leaf, int level) const { return send[first[leaf] + level]; }
};

// With correct = false every factor is 1 except on rows above 1, scaled to 1 (which keeps the
// iteration a contraction), and by_source is not read; with correct = true the factors are as above, with form factors
// integrated to `tolerance`.
RowScales row_scales(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                     const LinksByElement& by_source, bool correct, double tolerance);

// The sending correction for a mesh whose leaves gather from whole patches (the uniform
// baseline), at the cost of one pass over the links: the receivers of a patch's links tile what
// it sees, so a leaf's light reaches F(leaf, receivers) = its own row, by reciprocity.
RowScales patch_source_scales(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                              const LinksByElement& by_source);

}  // namespace hrad
