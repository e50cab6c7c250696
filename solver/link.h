#pragma once
// Links: the interactions of hierarchical radiosity, receiver i gathering from source j, and the
// lines drawn between the two elements to estimate them.

#include <cstdint>
#include <span>
#include <vector>

#include "solver/form_factor.h"
#include "solver/hierarchy.h"
#include "solver/ray_caster.h"

namespace hrad {

struct Link {
  int receiver = -1, source = -1;  // element indices
  double form_factor = 0;          // F_ij, unitless
  double visibility = 1;           // visible fraction of the lines, weighted by the kernel F(x, y)
  // Bits. Single precision, as a link holds a millionth of a scene's total (summed in double)
  // and links are most of a solve's memory; Iv_ij (13) is their I_ij + delta_ij.
  float entropy = 0;             // H_ij (9)
  float mutual_information = 0;  // I_ij (11)
  float delta = 0;               // delta_ij (15)
  bool has_transport = false;    // form factor and information computed
  double oracle_factor = 0;      // the oracle's value divided by its radiometric factor rho_i B_j
  double oracle = 0;             // the oracle's value at the last refinement
};

// Lines between a receiver and a source: `points` stratified points x_p on the receiver, each
// joined to `lines_per_point` stratified points on the source.
struct LinkSamples {
  int points = 0, lines_per_point = 0;
  std::vector<double> kernel;           // F(x,y) V(x,y) per line, 1/unit^2 (eq. 2)
  std::vector<double> point_to_source;  // F_j(x_p) = A_j * mean over x_p's lines of kernel
  double visibility = 1;                // sum over the lines of F(x, y) V over the sum of F(x, y)
  double unoccluded = 0;                // cluster links: A_j times the mean F(x, y), without V
  int rays = 0;                         // visibility rays cast
};

// The extremes and mean of a set of sample values (KS, IS and RS look at all three).
struct SampleRange {
  double min = 0, max = 0, mean = 0;
};
SampleRange sample_range(const std::vector<double>& values);

// Whether any part of each element lies in front of the other's plane: pairs that fail cannot
// exchange light and get no link.
bool can_interact(const Surface& receiver, const Surface& source);

// The lines' receiver points are keyed by (seed, receiver) alone, so all links of one receiver
// see the same points; source points by (seed, receiver, source).
LinkSamples sample_link(const Surface& receiver, int receiver_id, const Surface& source, int source_id, int points,
                        int lines_per_point, std::uint64_t seed, const RayCaster& caster);

// sample_link for the oracles that read the lines (KS, IS, MI): where its lines call a link
// hidden (all blocked, or a near pair's solid-angle lines all blocked) and there were fewer
// than look_again_lines, that many are drawn again, keyed apart (4 times the oracles' 10), and
// unless they too see nothing they sample the link instead. The row corrections estimate a
// partly visible link's visibility anew, so the second look moves what the oracles see and
// which links the corrections take. Not for the transport lines of oracles that cast none (TP,
// TI): in RenderPark's office it cast 55 M more rays and changed no error.
inline constexpr int look_again_lines = 40;
LinkSamples sample_link_looking_again(const Surface& receiver, int receiver_id, const Surface& source, int source_id,
                                      int points, int lines_per_point, std::uint64_t seed, const RayCaster& caster);

// The part of F_ij that other surfaces block, estimated without bias: from stratified points
// on the receiver (blocked_points), one line each, in a direction uniform in the solid angle
// the source subtends there (or, far from it, to a point uniform on its area), each blocked line
// counting its share of the unoccluded form factor. F_ij without visibility minus this is exact
// where nothing blocks, unlike a visible fraction (a ratio of two sums, whose bias at 8 lines
// lost 1% of a closed box's power). The points depend on the receiver alone, so one set serves
// all its links with as many lines. Reproducible for (seed, ids).
std::vector<Vec3> blocked_points(const Surface& receiver, int receiver_id, int points, std::uint64_t seed);

// The lines of many pairs, cast in one stream into buffers that are kept: a leaf's row
// corrections take hundreds of pairs of a few lines each.
class BlockedLines {
 public:
  // The lines from `points` on the receiver to the source, as pair `pair`.
  void add(const Surface& receiver, int receiver_id, std::span<const Vec3> points, const Surface& source, int source_id,
           std::uint64_t seed, int pair);
  // Casts the lines added since the last cast, adds each pair's blocked form factor to
  // blocked[pair] (and, where given, what all its lines stand for, blocked or not, to
  // all[pair]), and returns the rays cast.
  std::uint64_t cast(const RayCaster& caster, std::span<double> blocked, std::span<double> all = {});

 private:
  std::vector<Segment> segments_;
  std::vector<double> weight_;  // the form factor a blocked line stands for
  std::vector<int> pair_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::pair<double, double>> draws_;
};

// A form factor estimate with one point and no rays: the exact inner integral F(c_i, S_j) at
// the receiver's centroid; where that is 0 (the centroid in the source's plane, as when the two
// touch) the reciprocal one from the source's centroid, A_j/A_i F(c_j, S_i), at most 1.
double cheap_form_factor(const Surface& receiver, const Surface& source);

// Fills F_ij and the information quantities of a link from its lines; with point_to_polygon,
// F_ij is the unoccluded form factor (integrated to quadrature_tolerance) times their visibility.
void set_transport(Link& link, const LinkSamples& samples, const Surface& receiver, const Surface& source,
                   double total_area, FormFactorMethod method, double quadrature_tolerance);

// Whether a link carries light: one whose lines all stopped, after their second look, has
// visibility 0 and carries none. A NaN visibility counts as carrying, so that it shows.
inline bool carries_light(const Link& l) { return !(l.visibility <= 0); }

// Links grouped by an end: the links of element e are order[offset[e] .. offset[e + 1]).
struct LinksByElement {
  std::vector<int> order, offset;
};
LinksByElement group_by_receiver(const Hierarchy& h, const std::vector<Link>& links);
LinksByElement group_by_source(const Hierarchy& h, const std::vector<Link>& links);
// The same of the links that carry light, for solving: a link whose lines all stopped, after
// their second look (visibility 0), carries none, yet it cost the row corrections a factor for
// every leaf below either end and the gathering a term (TI at 20,000 leaves: 12% of its links,
// 16% of those factors). The solution keeps them, for its fields.
LinksByElement group_carrying_by_receiver(const Hierarchy& h, const std::vector<Link>& links);
LinksByElement group_carrying_by_source(const Hierarchy& h, const std::vector<Link>& links);

}  // namespace hrad
