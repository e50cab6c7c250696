#include "solver/hr/rows.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "solver/form_factor.h"
#include "solver/link.h"

namespace hrad {

namespace {

template <typename Body>
void parallel_over(std::size_t count, Body body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
  });
}

// The leaves in depth-first order, so that those below any element are consecutive, from
// first[e]; count[e] of them.
void order_leaves(const Hierarchy& h, std::vector<int>& leaves, std::vector<int>& first, std::vector<int>& count) {
  const int n = static_cast<int>(h.elements.size());
  first.assign(n, 0);
  std::vector<int> open;
  for (int root = 0; root < h.patch_count; ++root) {
    open.push_back(root);
    while (!open.empty()) {
      const int e = open.back();
      open.pop_back();
      first[e] = static_cast<int>(leaves.size());
      const Element& el = h.elements[e];
      if (el.is_leaf()) {
        leaves.push_back(e);
        continue;
      }
      for (int c = el.first_child + 3; c >= el.first_child; --c) open.push_back(c);
    }
  }
  count = leaf_counts(h);
}

// An element's links lie scattered through `links`, and with millions of them (TI at 20,000
// leaves: 3.1 M) waiting for each was a third of the corrections' loop's own work, form
// factors and lines apart. Fetched this many ahead (with, when sending, their places in
// `sent`), TI's corrections there took 6% less.
constexpr int ahead = 8;

// Whether a link's lines found its source seen from its receiver.
enum class Seen { not_at_all, partly, wholly };
Seen seen(const Link& l) {
  return !carries_light(l) ? Seen::not_at_all : l.visibility >= 1 ? Seen::wholly : Seen::partly;
}

// A leaf's points for its correction lines, by their count: they depend on the leaf alone, so
// its links with as many lines share one set.
class LinePoints {
 public:
  LinePoints(const Surface& leaf, int id, std::uint64_t seed) : leaf_(leaf), id_(id), seed_(seed) {}
  const std::vector<Vec3>& of(int count) {
    for (const auto& [n, points] : sets_)
      if (n == count) return points;
    return sets_.emplace_back(count, blocked_points(leaf_, id_, count, seed_)).second;
  }

 private:
  const Surface& leaf_;
  int id_;
  std::uint64_t seed_;
  std::vector<std::pair<int, std::vector<Vec3>>> sets_;
};

// What a leaf's lines are shared out by: the links' shares of its row and column, estimated
// with the links' own form factors (the leaf's are known only as the lines are cast).
// Per element, sums over the partly visible links of it and its ancestors:
struct LineShares {
  std::vector<double> row;           // of B_S F_unoccluded, over what the element gathers
  std::vector<double> column;        // of F_unoccluded(element, R)
  std::vector<double> per_gathered;  // 1 / what it gathers (luminance), 0 for nothing
};

LineShares line_shares(const Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
                       const LinksByElement& by_source, const std::vector<double>& brightness) {
  const int n = static_cast<int>(h.elements.size());
  // The radiosities are the uncorrected solution's, which the links were refined on.
  std::vector<double> gathered(n, 0), received(n, 0);
  LineShares s{std::vector<double>(n, 0), std::vector<double>(n, 0), std::vector<double>(n, 0)};
  parallel_over(n, [&](int e) {
    for (int k = by_receiver.offset[e], last = by_receiver.offset[e + 1]; k < last; ++k) {
      if (k + ahead < last) __builtin_prefetch(&links[by_receiver.order[k + ahead]]);
      const Link& l = links[by_receiver.order[k]];
      const double b = brightness[l.source];
      gathered[e] += b * l.form_factor;
      if (seen(l) == Seen::partly) received[e] += b * l.form_factor / l.visibility;
    }
    const double area = h.elements[e].surface.area;
    for (int k = by_source.offset[e], last = by_source.offset[e + 1]; k < last; ++k) {
      if (k + ahead < last) __builtin_prefetch(&links[by_source.order[k + ahead]]);
      const Link& l = links[by_source.order[k]];
      if (seen(l) == Seen::partly)
        s.column[e] += h.elements[l.receiver].surface.area * l.form_factor / (l.visibility * area);
    }
  });
  // Children are made after their parents.
  for (int e = 0; e < n; ++e) {
    const int parent = h.elements[e].parent;
    if (parent >= 0) gathered[e] += gathered[parent], received[e] += received[parent], s.column[e] += s.column[parent];
    s.per_gathered[e] = gathered[e] > 0 ? 1 / gathered[e] : 0;
    s.row[e] = received[e] * s.per_gathered[e];
  }
  return s;
}

}  // namespace

RowScales row_scales(const Hierarchy& h, const std::vector<Link>& links, LinksByElement& by_receiver,
                     LinksByElement by_source, const RowCorrection& how, CorrectionCost* cost) {
  const bool correct = how.correct;
  const int n = static_cast<int>(h.elements.size());
  RowScales rows;
  rows.first.assign(n, -1);
  int size = 0;
  for (int e = 0; e < n; ++e)
    if (h.elements[e].is_leaf()) rows.first[e] = size, size += h.elements[e].level + 1;
  rows.receive.assign(size, 1);
  rows.send.assign(size, 1);
  std::vector<double> linked;  // without correction, per element: the sum of its links' form factors
  if (!correct) {
    linked.assign(n, 0);
    parallel_over(n, [&](int e) {
      for (int k = by_receiver.offset[e]; k < by_receiver.offset[e + 1]; ++k)
        linked[e] += links[by_receiver.order[k]].form_factor;
    });
  }
  std::vector<std::size_t> above;  // per element, the links of its strict ancestors
  std::vector<int> leaf_count;
  std::vector<double> column;  // per leaf: the share of its light that reaches its links' receivers
  if (correct) {
    order_leaves(h, rows.leaves, rows.leaves_first, leaf_count);
    // The links smooth at an end, each element's after its others in by_receiver and by_source
    // (smooth_from, sending_smooth_from).
    rows.smooth_from.assign(n, 0);
    std::vector<int> sending_smooth_from(n);
    rows.sent_quadratic.assign(links.size(), 0);
    for (int p = 0; p < h.patch_count; ++p) rows.axes.push_back(plane_axes(h.elements[p].surface));
    tbb::enumerable_thread_specific<std::vector<int>> smooth_per_thread;
    parallel_over(n, [&](int e) {
      const Element& el = h.elements[e];
      // Moves e's smooth links in `by` after its others; returns where they start.
      auto smooth_last = [&](LinksByElement& by, auto other) {
        int* first = by.order.data() + by.offset[e];
        int* last = by.order.data() + by.offset[e + 1];
        if (!how.smooth || el.is_leaf()) return static_cast<int>(last - by.order.data());
        std::vector<int>& smooth = smooth_per_thread.local();
        smooth.clear();
        int* kept = first;
        for (int* k = first; k != last; ++k) {
          if (last - k > ahead) __builtin_prefetch(&links[k[ahead]]);
          const Link& l = links[*k];
          if (seen(l) == Seen::wholly && smooth_across(el.surface, h.elements[other(l)].surface, how.tolerance))
            smooth.push_back(*k);
          else
            *kept++ = *k;
        }
        std::copy(smooth.begin(), smooth.end(), kept);
        return static_cast<int>(kept - by.order.data());
      };
      rows.smooth_from[e] = smooth_last(by_receiver, [](const Link& l) { return l.source; });
      sending_smooth_from[e] = smooth_last(by_source, [](const Link& l) { return l.receiver; });
      for (int k = sending_smooth_from[e]; k < by_source.offset[e + 1]; ++k)
        rows.sent_quadratic[by_source.order[k]] = 1;
    });
    above.assign(n, 0);
    rows.received_first.assign(n, 0);
    rows.received_quadratic_first.assign(n + 1, 0);
    std::size_t pairs = 0;
    for (int e = 0; e < n; ++e) {
      const int parent = h.elements[e].parent;
      if (parent >= 0) above[e] = above[parent] + (rows.smooth_from[parent] - by_receiver.offset[parent]);
      if (h.elements[e].is_leaf()) rows.received_first[e] = pairs, pairs += above[e];
      rows.received_quadratic_first[e + 1] =
          rows.received_quadratic_first[e] + 6 * (by_receiver.offset[e + 1] - rows.smooth_from[e]);
    }
    assign_in_parallel(rows.sent_first, links.size() + 1, std::size_t{0});  // first touched on every thread
    // A hidden link carries nothing: its source's leaves have no weights in it.
    for (std::size_t l = 0; l < links.size(); ++l)
      rows.sent_first[l + 1] = rows.sent_first[l] + (seen(links[l]) == Seen::not_at_all ? 0
                                                     : rows.sent_quadratic[l]           ? 6
                                                                                        : leaf_count[links[l].source]);
    // These arrays grow with leaves x the links above them, beyond the estimate per leaf and link.
    how.limits.check(h.elements.size(), rows.leaves.size(), links.size(),
                     (pairs + rows.sent_first.back() + rows.received_quadratic_first.back()) * sizeof(float));
    assign_in_parallel(rows.received, pairs, 0.0f);
    assign_in_parallel(rows.sent, rows.sent_first.back(), 0.0f);
    rows.received_quadratic.resize(rows.received_quadratic_first.back());  // each written below
    // The quadratics; a leaf's column takes those of its ancestors' smooth sending links, summed
    // per element.
    std::vector<Monomials> sending_quadratic(n, Monomials{});
    parallel_over(n, [&](int e) {
      const Surface& surface = h.elements[e].surface;
      const PlaneAxes& axes = rows.axes[surface.patch];
      float* into = rows.received_quadratic.data() + rows.received_quadratic_first[e];
      for (int k = rows.smooth_from[e], last = by_receiver.offset[e + 1]; k < last; ++k, into += 6) {
        if (k + ahead < last) __builtin_prefetch(&links[by_receiver.order[k + ahead]]);
        const Monomials q =
            quadratic_form_factor(surface, h.elements[links[by_receiver.order[k]].source].surface, axes);
        std::copy(q.begin(), q.end(), into);
      }
      for (int k = sending_smooth_from[e], last = by_source.offset[e + 1]; k < last; ++k) {
        if (k + ahead < last) {
          __builtin_prefetch(&links[by_source.order[k + ahead]]);
          __builtin_prefetch(&rows.sent_first[by_source.order[k + ahead]]);
        }
        const int l = by_source.order[k];
        const Monomials q = quadratic_form_factor(surface, h.elements[links[l].receiver].surface, axes);
        std::copy(q.begin(), q.end(), rows.sent.begin() + rows.sent_first[l]);
        for (int j = 0; j < 6; ++j) sending_quadratic[e][j] += rows.sent[rows.sent_first[l] + j];
      }
    });
    std::atomic<std::uint64_t> rays = 0;
    std::vector<double> brightness(n);  // luminance, apart from the elements for the cache's sake
    parallel_over(n, [&](int e) { brightness[e] = luminance(h.elements[e].radiosity); });
    const LineShares shares = line_shares(h, links, by_receiver, by_source, brightness);
    const double per_variance = 1 / (4 * how.noise * how.noise);
    // The visible form factor from leaf x of a link's receiver to its source, or from leaf x of
    // its source to its receiver: the link's visible fraction of the exact unoccluded one, or
    // where its lines found it partly blocked, what x's own lines find blocked subtracted.
    // The lines are given to the links in proportion to their shares of x's row (of what it
    // gathers) and column (Neyman's allocation), which keeps the standard deviation of each
    // sum within how.noise for the fewest lines: n lines estimate a share's blocked part within
    // share / (2 sqrt(n)), and with n = share * all shares / (4 noise^2), the sum's variance,
    // sum share^2 / (4 n), is noise^2. lines_per_unit() gives the factor on F_unoccluded(x,
    // other), only asked for partly visible links (TI at 20,000 leaves: 2.1 M of 25.9 M pairs;
    // evaluated for every pair, it was 2% of the corrections).
    // Returns the unoccluded part, or the visible form factor where no lines are needed; the
    // lines go to `pair.lines` as pair.index, whose blocked part the caller subtracts once a
    // leaf's lines are cast together.
    struct Pair {
      BlockedLines& lines;
      int index;
    };
    auto visible_or_unoccluded = [&](const Link& l, int x, int other, auto lines_per_unit, LinePoints& points,
                                     Pair pair) {
      if (!carries_light(l)) return 0.0;
      const Surface &from = h.elements[x].surface, &to = h.elements[other].surface;
      const double unoccluded = unoccluded_form_factor(from, to, how.tolerance, 6, solver_evaluations).value;
      if (!how.caster || how.lines <= 0 || l.visibility >= 1) return l.visibility * unoccluded;
      const double wanted = std::ceil(lines_per_unit() * unoccluded);
      // Not std::clamp: a diverging solve's NaN would pass it into the cast.
      const int lines = wanted < how.lines ? std::max(1, static_cast<int>(wanted)) : how.lines;
      pair.lines.add(from, x, points.of(lines), to, other, how.seed, pair.index);
      return unoccluded;
    };
    // Per thread: a leaf's lines, and per pair, the value above and the blocked part.
    struct Scratch {
      BlockedLines lines;
      std::vector<double> value, blocked;
      void start(std::size_t pairs) { value.resize(pairs), blocked.assign(pairs, 0); }
      double visible(std::size_t pair) const { return std::max(0.0, value[pair] - blocked[pair]); }
    };
    tbb::enumerable_thread_specific<Scratch> scratch_per_thread;
    auto cast = [&](Scratch& scratch) {
      if (how.caster) rays += scratch.lines.cast(*how.caster, scratch.blocked);
    };
    // A link's shares of a leaf x's row and column, and of what its other end gathers where x
    // is its source: along a link, the source's leaves' estimates of what reaches the receiver
    // decide how much the receiver gathers, and they share its variance as its row's links do.
    struct Shares {
      double row, column, brightness;
    };
    auto shares_of = [&](int x) {
      const int parent = h.elements[x].parent;
      return Shares{parent >= 0 ? shares.row[parent] : 0, parent >= 0 ? shares.column[parent] : 0,
                    luminance(h.elements[x].radiosity) * h.elements[x].surface.area};
    };
    auto in_gather = [&](const Shares& x, int receiver) {
      return x.brightness * shares.per_gathered[receiver] * shares.row[receiver] / h.elements[receiver].surface.area;
    };
    // Leaf by leaf, in depth-first order: neighbouring leaves share ancestors, whose links stay
    // in cache, and write to neighbouring places of each link's weights.
    // Receiving: the leaf's form factors to its strict ancestors' sources (its own links were
    // integrated over the leaf already), stored root first, each ancestor's in by_receiver order.
    // Sending: what it sends along each link of its ancestry, F(x, R). Where one of x's
    // ancestors receives from R, x's factor to R is known from receiving, whose lines are enough
    // for either use. Not where the two links' lines disagree on whether R is seen, unless x's
    // own lines settled it: a link's lines that all pass may have missed a small blocker, and
    // those that all stop may have missed a gap. Nor from x's own links: their visible fraction
    // is the link's, from its area-uniform samples, and with it a room with a box through its
    // floor lost 2.9% of its power under MI instead of 1.8%.
    column.assign(n, 0);
    struct Known {
      float value = -1;              // F(leaf, element), or -1
      Seen seen = Seen::not_at_all;  // as the link from the element found
    };
    tbb::enumerable_thread_specific<std::vector<Known>> known_per_thread{std::vector<Known>(n)};
    tbb::enumerable_thread_specific<std::vector<std::size_t>> sent_at_per_thread;
    parallel_over(rows.leaves.size(), [&](std::size_t i) {
      const int leaf = rows.leaves[i];
      how.limits.stop.check();
      const Shares x = shares_of(leaf);
      const Surface& surface = h.elements[leaf].surface;
      LinePoints points(surface, leaf, how.seed);
      Scratch& scratch = scratch_per_thread.local();
      std::vector<Known>& known = known_per_thread.local();  // per element as a source
      auto ancestors_links = [&](auto body) {
        for (int a = h.elements[leaf].parent, end = static_cast<int>(above[leaf]); a >= 0; a = h.elements[a].parent) {
          end -= rows.smooth_from[a] - by_receiver.offset[a];
          const int last = rows.smooth_from[a];
          for (int k = by_receiver.offset[a], slot = end; k < last; ++k, ++slot) {
            if (k + ahead < last) __builtin_prefetch(&links[by_receiver.order[k + ahead]]);
            body(links[by_receiver.order[k]], slot);
          }
        }
      };
      scratch.start(above[leaf]);
      ancestors_links([&](const Link& l, int slot) {
        auto lines_per_unit = [&] {
          const double in_row = shares.per_gathered[leaf] * brightness[l.source] * x.row;
          return std::max({in_row, x.column, in_gather(x, l.source)}) * per_variance;
        };
        scratch.value[slot] = visible_or_unoccluded(l, leaf, l.source, lines_per_unit, points, {scratch.lines, slot});
      });
      cast(scratch);
      float* received = rows.received.data() + rows.received_first[leaf];
      ancestors_links([&](const Link& l, int slot) {
        received[slot] = static_cast<float>(scratch.visible(slot));
        known[l.source] = {received[slot], seen(l)};
      });
      // The column takes the quadratics of the ancestors' smooth sending links. Where x's
      // factor to a source of a smooth receiving link serves the sending correction too, it is
      // not known here, and is integrated anew: that took 2% less time than evaluating the
      // quadratic for every such pair.
      const PlaneAxes& axes = rows.axes[surface.patch];
      for (int a = h.elements[leaf].parent; a >= 0; a = h.elements[a].parent)
        column[leaf] +=
            quadratic_at(sending_quadratic[a], monomials(surface.centroid - h.elements[a].surface.centroid, axes));

      const int position = rows.leaves_first[leaf];
      std::size_t pairs = 0;
      for (int a = leaf; a >= 0; a = h.elements[a].parent) pairs += by_source.offset[a + 1] - by_source.offset[a];
      scratch.start(pairs);
      std::vector<std::size_t>& sent_at = sent_at_per_thread.local();
      sent_at.clear();
      for (int a = leaf; a >= 0; a = h.elements[a].parent) {
        for (int k = by_source.offset[a], last = sending_smooth_from[a]; k < last; ++k) {
          if (k + ahead < last) {
            __builtin_prefetch(&links[by_source.order[k + ahead]]);
            __builtin_prefetch(&rows.sent_first[by_source.order[k + ahead]]);
          }
          const int index = by_source.order[k];
          const Link& l = links[index];
          // Hidden, it delivers nothing (its receiver's leaves take 0 from it), so nothing sent
          // along it counts in x's column. Counted from x's own lines, it had a share in keeping
          // the column to 1 without being sent.
          if (seen(l) == Seen::not_at_all) continue;
          const Known& above_x = known[l.receiver];
          double& reaching = scratch.value[sent_at.size()];
          if (above_x.value >= 0 && (above_x.seen == Seen::partly || above_x.seen == seen(l)))
            reaching = above_x.value;
          else if (a == leaf)
            reaching = h.elements[l.receiver].surface.area * l.form_factor / surface.area;  // reciprocity
          else
            reaching = visible_or_unoccluded(
                l, leaf, l.receiver, [&] { return std::max(x.column, in_gather(x, l.receiver)) * per_variance; },
                points, {scratch.lines, static_cast<int>(sent_at.size())});
          // At the leaf's place among the leaves of the link's source.
          sent_at.push_back(rows.sent_first[index] + (position - rows.leaves_first[a]));
        }
      }
      cast(scratch);
      for (std::size_t k = 0; k < sent_at.size(); ++k) {
        column[leaf] += scratch.visible(k);
        rows.sent[sent_at[k]] = static_cast<float>(scratch.visible(k) * surface.area);  // power per unit B
      }
      ancestors_links([&](const Link& l, int) { known[l.source].value = -1; });
    });
    if (cost) cost->rays = rays;
  }

  std::atomic<int> clamped = 0;
  std::vector<double>& send_scale = rows.column_scale;
  send_scale.assign(correct ? n : 0, 1);
  parallel_over(n, [&](int leaf) {
    const Element& el = h.elements[leaf];
    if (!el.is_leaf()) return;
    const int first = rows.first[leaf];
    double row = 0;  // what the leaf sees, without correction
    if (!correct)
      for (int e = leaf; e >= 0; e = h.elements[e].parent) row += linked[e];
    // Neither can exceed 1 but by quadrature or Monte Carlo error. Without correction, rows
    // are kept to 1, which keeps the iteration a contraction. With it, every link delivers
    // what is sent along it (below), so the columns decide: kept to 1, no power is created,
    // and the iteration contracts in the area-weighted sum of |B| by the largest reflectance.
    // Rows are then left as they are: keeping them to 1 too cut the errors' upper half only,
    // and lost 1.3% of a closed Cornell box's power.
    if (!correct && row > 1) {
      for (int level = 0; level <= el.level; ++level) rows.receive[first + level] /= row;
      ++clamped;
    }
    if (correct && column[leaf] > 1) send_scale[leaf] = 1 / column[leaf], ++clamped;
  });
  rows.clamped = clamped;
  if (!correct) return rows;
  if (!how.cluster_column.empty()) {
    // Links with a cluster end weigh a leaf's light by its centroid's inner integral and a few
    // lines (ClusterLeafLight), not as exactly as the element links. Kept to 1 with the element
    // links' part leaf by leaf, a leaf in a corner (whose element part is large) would lose
    // what the others lack (a furnished room lost 1.4%). So each patch's mean column is kept
    // to 1, by scaling its cluster part. Without, a furnished office created 3% of its power:
    // the element links' part had been kept to 1, but not the whole.
    std::vector<double> area(h.patch_count, 0), element_part(h.patch_count, 0), cluster_part(h.patch_count, 0);
    std::vector<double> part(n, 0);  // per element: its and its ancestors' cluster column
    for (int e = 0; e < n; ++e) {
      const int parent = h.elements[e].parent;
      part[e] = how.cluster_column[e] + (parent >= 0 ? part[parent] : 0);
      const Element& el = h.elements[e];
      if (!el.is_leaf()) continue;
      const int p = el.surface.patch;
      area[p] += el.surface.area;
      element_part[p] += el.surface.area * std::min(column[e], 1.0);
      cluster_part[p] += el.surface.area * part[e];
    }
    std::vector<double> patch_scale(h.patch_count, 1);
    for (int p = 0; p < h.patch_count; ++p)
      if (element_part[p] + cluster_part[p] > area[p])
        patch_scale[p] = std::max(0.0, area[p] - element_part[p]) / cluster_part[p];
    rows.cluster_send.assign(n, 1);
    for (int e = 0; e < n; ++e)
      if (h.elements[e].is_leaf()) rows.cluster_send[e] = patch_scale[h.elements[e].surface.patch];
  }

  // What a link delivers to its receiver's leaves, per unit of the radiosity it carries: the
  // sum of their areas times their form factors to its source (A_R F_RS for a leaf receiver).
  // The power its source leaves send along it is divided by this, not by A_R F_RS, so that
  // each link delivers exactly what is sent along it: the two ends' estimates of F_RS differ
  // by their quadrature and visibility errors, and a closed Cornell box created 0.4-1.8% of
  // its power from the difference.
  // Receiver by receiver, so that what its links deliver is summed over its leaves in their
  // order, in a few values per thread, not in an array over all links. A smooth link delivers
  // its quadratic times the sums of the receiver's leaves' areas times their monomials.
  tbb::enumerable_thread_specific<std::vector<double>> delivered_per_thread;
  parallel_over(n, [&](int e) {
    const Element& el = h.elements[e];
    const int from = by_receiver.offset[e], to = by_receiver.offset[e + 1], smooth = rows.smooth_from[e];
    if (from == to) return;
    std::vector<double>& delivered = delivered_per_thread.local();
    delivered.assign(to - from, 0);
    if (el.is_leaf()) {
      for (int k = from; k < to; ++k)
        delivered[k - from] =
            el.surface.area * links[by_receiver.order[k]].form_factor * rows.receive[rows.first[e] + el.level];
    } else {
      Monomials area_moments{};
      const PlaneAxes& axes = rows.axes[el.surface.patch];
      for (int i = 0; i < leaf_count[e]; ++i) {
        const int leaf = rows.leaves[rows.leaves_first[e] + i];
        const Surface& surface = h.elements[leaf].surface;
        const float* received = rows.received.data() + rows.received_first[leaf] + above[e];
        for (int k = 0; k < smooth - from; ++k) delivered[k] += surface.area * received[k];
        if (smooth == to) continue;
        const Monomials m = monomials(surface.centroid - el.surface.centroid, axes);
        for (int j = 0; j < 6; ++j) area_moments[j] += surface.area * m[j];
      }
      const float* q = rows.received_quadratic.data() + rows.received_quadratic_first[e];
      for (int k = smooth; k < to; ++k, q += 6) delivered[k - from] = quadratic_at(q, area_moments);
    }
    for (int k = from; k < to; ++k) {
      if (k + ahead < to) {
        __builtin_prefetch(&links[by_receiver.order[k + ahead]]);
        __builtin_prefetch(&rows.sent_first[by_receiver.order[k + ahead]]);
      }
      const int l = by_receiver.order[k];
      const double per_delivered = delivered[k - from] > 0 ? 1 / delivered[k - from] : 0;
      float* sent = rows.sent.data() + rows.sent_first[l];
      float* end = rows.sent.data() + rows.sent_first[l + 1];
      if (rows.sent_quadratic[l]) {
        for (; sent != end; ++sent) *sent = static_cast<float>(*sent * per_delivered);
        continue;
      }
      const int* leaves = rows.leaves.data() + rows.leaves_first[links[l].source];
      for (; sent != end; ++sent) *sent = static_cast<float>(*sent * send_scale[*leaves++] * per_delivered);
    }
  });
  return rows;
}

std::vector<double> cluster_columns(const Hierarchy& h, const ClusterTree& t, const std::vector<ClusterLink>& links,
                                    const ClusterLeafLight& light) {
  std::vector<double> column(h.elements.size(), 0);
  for (size_t k = 0; k < links.size(); ++k) {
    const Link& l = links[k].link;
    const double delivered = node_area(t, h, l.receiver) * l.form_factor;  // per unit radiosity carried
    for (std::size_t i = light.sent_first[k]; i < light.sent_first[k + 1]; ++i) {
      const int leaf = light.sent_leaf[i];
      column[leaf] += delivered * light.sent_factor[i] / h.elements[leaf].surface.area;
    }
  }
  return column;
}

RowScales patch_source_scales(const Hierarchy& h, const std::vector<Link>& links, LinksByElement& by_receiver,
                              const LinksByElement& by_source) {
  RowScales rows = row_scales(h, links, by_receiver, LinksByElement{}, RowCorrection{.correct = false});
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
