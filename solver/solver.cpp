#include "solver/solver.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "solver/information.h"
#include "solver/oracle.h"
#include "solver/ray_caster.h"
#include "solver/rows.h"

namespace hrad {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

template <typename Body>
void parallel_for_index(size_t n, Body body) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) body(i);
  });
}

class Refiner {
 public:
  Refiner(const Scene& scene, const RayCaster& caster, const SolveOptions& options)
      : scene_(scene),
        caster_(caster),
        options_(options),
        total_area_(scene.total_area),
        min_split_area_(options.min_area * scene.total_area) {
    if (options.oracle != "uniform" && options.oracle != "none") oracle_ = make_oracle(options.oracle, options.samples);
  }

  const Oracle* oracle() const { return oracle_.get(); }

  const Rgb& reflectance(const Hierarchy& h, int e) const {
    return scene_.material(scene_.patches[h.elements[e].surface.patch]).reflectance;
  }

  // A new link with its oracle factor; its transport too when the oracle's lines provide it.
  Link make_link(const Hierarchy& h, int receiver, int source) const {
    Link link;
    link.receiver = receiver;
    link.source = source;
    if (!oracle_) return link;
    const Surface& r = h.elements[receiver].surface;
    const Surface& s = h.elements[source].surface;
    const OracleSampling sampling = oracle_->sampling();
    LinkSamples samples;
    if (sampling.points > 0)
      samples = sample_link(r, receiver, s, source, sampling.points, sampling.lines_per_point, options_.seed, caster_);
    link.oracle_factor = oracle_->geometric_factor({r, s, total_area_, samples});
    if (sampling.points > 0)
      set_transport(link, samples, r, s, total_area_, options_.form_factor, options_.quadrature_tolerance);
    return link;
  }

  void ensure_transport(const Hierarchy& h, Link& link) const {
    if (link.has_transport) return;
    const Surface& r = h.elements[link.receiver].surface;
    const Surface& s = h.elements[link.source].surface;
    LinkSamples samples =
        sample_link(r, link.receiver, s, link.source, options_.transport_samples, 1, options_.seed, caster_);
    set_transport(link, samples, r, s, total_area_, options_.form_factor, options_.quadrature_tolerance);
  }

  bool splittable(const Element& e) const { return e.surface.area > min_split_area_ && e.level < options_.max_depth; }

  // Which element of the link to split (-1: none), given its current oracle value.
  int element_to_split(const Hierarchy& h, const Link& link, double eps) const {
    if (link.oracle < eps) return -1;
    const Element& r = h.elements[link.receiver];
    const Element& s = h.elements[link.source];
    const bool receiver_first = r.surface.area >= s.surface.area;
    const int first = receiver_first ? link.receiver : link.source;
    const int second = receiver_first ? link.source : link.receiver;
    if (splittable(h.elements[first])) return first;
    if (splittable(h.elements[second])) return second;
    return -1;
  }

  std::vector<Link> initial_links(const Hierarchy& h) const {
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < h.patch_count; ++i)
      for (int j = 0; j < h.patch_count; ++j)
        if (can_interact(h.elements[i].surface, h.elements[j].surface)) pairs.emplace_back(i, j);
    std::vector<Link> links(pairs.size());
    parallel_for_index(pairs.size(), [&](size_t k) { links[k] = make_link(h, pairs[k].first, pairs[k].second); });
    return links;
  }

  // Refines with the current radiosities until no link asks for more; returns the links refined,
  // or -1 as soon as the leaves exceed leaf_limit (> 0), leaving h and links mid-refinement.
  // With a leaf budget (max_leaves > 0) the links that ask most are granted first.
  int refine(Hierarchy& h, std::vector<Link>& links, double eps, int leaf_limit = 0) const {
    int refined = 0, leaves = count_leaves(h);
    // The radiosities do not change within a pass, so a link that does not ask now never will
    // (nor will one the budget refused, as the budget only fills): only new links are looked at again.
    std::vector<int> active(links.size());
    std::iota(active.begin(), active.end(), 0);
    constexpr int replaced = -1;  // receiver of a link whose children replace it
    while (!active.empty()) {
      std::vector<int> split_of(active.size());
      parallel_for_index(active.size(), [&](size_t a) {
        Link& l = links[active[a]];
        l.oracle = l.oracle_factor * max_channel(reflectance(h, l.receiver) * h.elements[l.source].radiosity);
        split_of[a] = element_to_split(h, l, eps);
      });
      std::vector<int> asking;
      for (size_t a = 0; a < active.size(); ++a)
        if (split_of[a] >= 0) asking.push_back(static_cast<int>(a));
      if (options_.max_leaves > 0)
        std::stable_sort(asking.begin(), asking.end(),
                         [&](int a, int b) { return links[active[a]].oracle > links[active[b]].oracle; });
      // Split serially, in link order or by the budget's order, so that ids do not depend on threads.
      std::vector<int> granted;
      for (int a : asking) {
        const int e = split_of[a];
        if (h.elements[e].is_leaf()) {
          if (options_.max_leaves > 0 && leaves + 3 > options_.max_leaves) continue;
          split(h, e);
          leaves += 3;
          if (leaf_limit > 0 && leaves > leaf_limit) return -1;
        }
        granted.push_back(a);
      }
      if (granted.empty()) break;
      refined += static_cast<int>(granted.size());

      // The children of each granted link that can interact, appended in the granted order.
      struct Children {
        std::array<std::pair<int, int>, 4> pairs;
        int count = 0;
      };
      std::vector<Children> children(granted.size());
      parallel_for_index(granted.size(), [&](size_t g) {
        const int e = split_of[granted[g]];
        const Link& l = links[active[granted[g]]];
        for (int c = h.elements[e].first_child; c < h.elements[e].first_child + 4; ++c) {
          const int r = e == l.receiver ? c : l.receiver, s = e == l.source ? c : l.source;
          if (can_interact(h.elements[r].surface, h.elements[s].surface))
            children[g].pairs[children[g].count++] = {r, s};
        }
      });
      std::vector<size_t> first(granted.size() + 1, links.size());
      for (size_t g = 0; g < granted.size(); ++g) first[g + 1] = first[g] + children[g].count;
      for (int a : granted) links[active[a]].receiver = replaced;
      links.resize(first.back());
      parallel_for_index(granted.size(), [&](size_t g) {
        for (int c = 0; c < children[g].count; ++c)
          links[first[g] + c] = make_link(h, children[g].pairs[c].first, children[g].pairs[c].second);
      });
      active.resize(first.back() - first.front());
      std::iota(active.begin(), active.end(), static_cast<int>(first.front()));
    }
    std::erase_if(links, [](const Link& l) { return l.receiver == replaced; });
    return refined;
  }

  // The uniform baseline: every patch split regularly to the element area that brings the leaf
  // count closest to `leaves` (a patch's count moves in steps of 4), every leaf gathering from
  // every patch (Cohen's substructuring), no oracle.
  std::vector<Link> uniform_links(Hierarchy& h, int leaves) const {
    auto depth_for = [&](double area, double largest) {
      int depth = 0;
      while (area > largest && area > min_split_area_ && depth < options_.max_depth) area /= 4, ++depth;
      return depth;
    };
    auto count_for = [&](double largest) {
      double count = 0;
      for (int p = 0; p < h.patch_count; ++p) count += std::pow(4.0, depth_for(h.elements[p].surface.area, largest));
      return count;
    };
    // The count falls as the largest allowed area grows: bisect on its logarithm.
    double low = std::log(total_area_ * 1e-12), high = std::log(total_area_), best = high;
    double best_error = std::fabs(count_for(std::exp(best)) - leaves);
    for (int step = 0; step < 60; ++step) {
      const double middle = 0.5 * (low + high), count = count_for(std::exp(middle));
      (count > leaves ? low : high) = middle;
      if (std::fabs(count - leaves) < best_error) best = middle, best_error = std::fabs(count - leaves);
    }
    const double largest = std::exp(best);
    for (int e = 0; e < static_cast<int>(h.elements.size()); ++e)
      if (h.elements[e].surface.area > largest && splittable(h.elements[e])) split(h, e);
    std::vector<std::pair<int, int>> pairs;
    for (int r = 0; r < static_cast<int>(h.elements.size()); ++r) {
      if (!h.elements[r].is_leaf()) continue;
      for (int s = 0; s < h.patch_count; ++s)
        if (can_interact(h.elements[r].surface, h.elements[s].surface)) pairs.emplace_back(r, s);
    }
    std::vector<Link> links(pairs.size());
    parallel_for_index(pairs.size(), [&](size_t k) { links[k] = make_link(h, pairs[k].first, pairs[k].second); });
    return links;
  }

  void complete_transport(const Hierarchy& h, std::vector<Link>& links) const {
    parallel_for_index(links.size(), [&](size_t k) { ensure_transport(h, links[k]); });
  }

 private:
  const Scene& scene_;
  const RayCaster& caster_;
  const SolveOptions& options_;
  std::unique_ptr<Oracle> oracle_;
  double total_area_, min_split_area_;
};

struct Iteration {
  int count = 0;
  double residual = 0;
  bool converged = false;
};

// Jacobi iteration of B = E + rho H: every element gathers along its links from what the
// sources send, then each patch's quadtree pushes irradiance down and pulls radiosity up.
class Gatherer {
 public:
  Gatherer(const Scene& scene, Hierarchy& h, const std::vector<Link>& links, const LinksByElement& by_receiver,
           const RowScales& rows)
      : scene_(scene), h_(h), links_(links), by_receiver_(by_receiver), rows_(rows), sent_(h.elements.size()) {
    for (size_t e = 0; e < h.elements.size(); ++e) sent_[e] = h.elements[e].radiosity;
  }

  Iteration solve(double tolerance, int max_iterations) {
    Iteration it;
    for (it.count = 1; it.count <= max_iterations; ++it.count) {
      gather();
      auto [change, largest] = tbb::parallel_reduce(
          tbb::blocked_range<int>(0, h_.patch_count), std::pair<double, double>{0, 0},
          [&](const tbb::blocked_range<int>& r, std::pair<double, double> acc) {
            std::vector<int> path;
            for (int root = r.begin(); root != r.end(); ++root) {
              auto [rc, rl] = push_pull(root, path);
              acc = {std::max(acc.first, rc), std::max(acc.second, rl)};
            }
            return acc;
          },
          [](std::pair<double, double> a, std::pair<double, double> b) {
            return std::pair<double, double>{std::max(a.first, b.first), std::max(a.second, b.second)};
          });
      it.residual = largest > 0 ? change / largest : 0;
      if (!(it.residual > tolerance)) {
        it.converged = std::isfinite(it.residual);
        return it;
      }
    }
    it.count = max_iterations;
    return it;
  }

  // Power absorbed by the leaves, from the irradiance they gathered (black patches count too).
  Rgb absorbed() const {
    Rgb sum;
    for (const Element& el : h_.elements) {
      if (!el.is_leaf()) continue;
      const Rgb& rho = scene_.material(scene_.patches[el.surface.patch]).reflectance;
      sum += (Rgb{1, 1, 1} - rho) * el.irradiance * el.surface.area;
    }
    return sum;
  }

 private:
  void gather() {
    parallel_for_index(h_.elements.size(), [&](size_t e) {
      Rgb sum;
      for (int k = by_receiver_.offset[e]; k < by_receiver_.offset[e + 1]; ++k) {
        const Link& l = links_[by_receiver_.order[k]];
        sum += sent_[l.source] * l.form_factor;
      }
      h_.elements[e].gathered = sum;
    });
  }

  // Pushes irradiance down and pulls radiosity up through the quadtree below e, with the
  // leaves' receiving and sending factors (rows.h); path holds e's ancestors. Returns (largest
  // change, largest B) of the leaves below e, as the max channel.
  std::pair<double, double> push_pull(int e, std::vector<int>& path) {
    Element& el = h_.elements[e];
    path.resize(el.level);
    if (el.is_leaf()) {
      el.irradiance = el.gathered * rows_.receiving(e, el.level);
      for (int level = 0; level < el.level; ++level)
        el.irradiance += h_.elements[path[level]].gathered * rows_.receiving(e, level);
      const Material& m = scene_.material(scene_.patches[el.surface.patch]);
      const Rgb b = m.emission + m.reflectance * el.irradiance;
      const Rgb d = b - el.radiosity;
      el.radiosity = b;
      sent_[e] = b * rows_.sending(e, el.level);
      for (int level = 0; level < el.level; ++level) {
        const int ancestor = path[level];
        sent_[ancestor] += b * (rows_.sending(e, level) * el.surface.area / h_.elements[ancestor].surface.area);
      }
      return {std::max({std::fabs(d.r), std::fabs(d.g), std::fabs(d.b)}), max_channel(b)};
    }
    el.irradiance = el.level > 0 ? h_.elements[el.parent].irradiance + el.gathered : el.gathered;
    sent_[e] = Rgb{};
    Rgb b;
    double change = 0, largest = 0, area = 0;
    const int first = el.first_child;
    for (int c = first; c < first + 4; ++c) area += h_.elements[c].surface.area;
    for (int c = first; c < first + 4; ++c) {
      path.resize(el.level);
      path.push_back(e);
      auto [cc, cl] = push_pull(c, path);
      b += h_.elements[c].radiosity * (h_.elements[c].surface.area / area);
      change = std::max(change, cc), largest = std::max(largest, cl);
    }
    h_.elements[e].radiosity = b;
    return {change, largest};
  }

  const Scene& scene_;
  Hierarchy& h_;
  const std::vector<Link>& links_;
  const LinksByElement& by_receiver_;
  const RowScales& rows_;
  std::vector<Rgb> sent_;  // per element, the radiosity its links carry: its leaves' B, weighted by sending factors
};

// Per-element fields and the scene's information measures (eqs. 6-8).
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

enum class Correction { none, full, patch_sources };

// Solves the linear system on the current links, with the leaves' row corrections (rows.h).
void solve_links(const Scene& scene, Solution& s, const SolveOptions& options, Correction correction) {
  const auto t = Clock::now();
  SolveStats& st = s.stats;
  const LinksByElement by_receiver = group_by_receiver(s.hierarchy, s.links);
  // Only the corrections read the links by source.
  const LinksByElement by_source =
      correction == Correction::none ? LinksByElement{} : group_by_source(s.hierarchy, s.links);
  const RowScales rows = correction == Correction::patch_sources
                             ? patch_source_scales(s.hierarchy, s.links, by_receiver, by_source)
                             : row_scales(s.hierarchy, s.links, by_receiver, by_source, correction == Correction::full,
                                          options.quadrature_tolerance);
  if (correction != Correction::none) st.correction_seconds = seconds_since(t);
  Gatherer gatherer(scene, s.hierarchy, s.links, by_receiver, rows);
  const Iteration it = gatherer.solve(options.tolerance, options.max_iterations);
  st.solve_seconds += seconds_since(t);
  st.iterations += it.count;
  st.residual = it.residual;
  st.converged = it.converged;
  st.clamped_rows = rows.clamped;
  st.rows_corrected = correction != Correction::none;
  st.absorbed = gatherer.absorbed();
  st.emitted = scene.emitted_power;
  st.escaped = st.emitted - st.absorbed;
}

void complete_stats(const Scene& scene, const RayCaster& caster, Solution& s, std::uint64_t rays_before, double eps) {
  SolveStats& st = s.stats;
  st.leaves = count_leaves(s.hierarchy);
  st.elements = static_cast<int>(s.hierarchy.elements.size());
  st.links = static_cast<int>(s.links.size());
  st.rays = caster.rays_cast() - rays_before;
  compute_fields(scene, s, eps);
}

// Refine / solve / refine with plain hierarchical radiosity, as the paper's oracles assume;
// the row corrections (rows.h), which do not change what is refined, are left to the end.
// With leaf_limit > 0, gives up (nullopt) as soon as the leaves exceed it.
std::optional<Solution> refine_and_solve(const Scene& scene, const RayCaster& caster, const SolveOptions& options,
                                         double eps, const Progress& progress, const PassObserver& on_pass = {},
                                         int leaf_limit = 0) {
  const auto rays_before = caster.rays_cast();
  Refiner refiner(scene, caster, options);
  Solution s;
  s.hierarchy = make_hierarchy(scene);
  SolveStats& st = s.stats;
  st.oracle = options.oracle;
  st.eps = eps;
  st.leaf_budget = options.max_leaves;

  if (options.oracle == "uniform") {
    s.links = refiner.uniform_links(s.hierarchy, options.target_elements > 0 ? options.target_elements : 1000);
  } else {
    s.links = refiner.initial_links(s.hierarchy);
  }
  for (int pass = 1; pass <= options.max_passes; ++pass) {
    const auto t = Clock::now();
    const int refined = refiner.oracle() ? refiner.refine(s.hierarchy, s.links, eps, leaf_limit) : 0;
    if (refined < 0) return std::nullopt;
    if (pass > 1 && refined == 0) break;
    refiner.complete_transport(s.hierarchy, s.links);
    st.refine_seconds += seconds_since(t);
    st.passes = pass;
    if (progress)
      progress("pass " + std::to_string(pass) + ": " + std::to_string(count_leaves(s.hierarchy)) + " leaves, " +
               std::to_string(s.links.size()) + " links; solving");
    solve_links(scene, s, options, Correction::none);
    if (on_pass) {
      complete_stats(scene, caster, s, rays_before, eps);
      on_pass(s);
    }
    if (!refiner.oracle()) break;
  }
  complete_stats(scene, caster, s, rays_before, eps);
  return s;
}

void finish(const Scene& scene, const RayCaster& caster, Solution& s, const SolveOptions& options,
            const Progress& progress) {
  if (options.correct_rows) {
    if (progress) progress("correcting rows and solving again");
    // The uniform baseline's receivers are leaves, its sources whole patches: its rows need no
    // correction, and its sending one has a shortcut (the full one would cost leaves x links).
    solve_links(scene, s, options, options.oracle == "uniform" ? Correction::patch_sources : Correction::full);
  }
  SolveStats& st = s.stats;
  const McEstimate iv = estimate_continuous_mi(scene, caster, options.information_samples, options.seed);
  st.continuous_mi = iv.value;
  st.continuous_mi_error = iv.standard_error;
  st.delta = st.continuous_mi - st.mutual_information;
}

}  // namespace

Solution solve(const Scene& scene, const RayCaster& caster, const SolveOptions& options, const Progress& progress,
               const PassObserver& on_pass) {
  if (options.oracle != "uniform" && options.oracle != "none") make_oracle(options.oracle);  // validates the name
  const bool search = options.target_elements > 0 && options.oracle != "uniform" && options.oracle != "none";
  if (!search) {
    if (options.oracle != "uniform" && options.oracle != "none" && !(options.eps > 0))
      throw std::invalid_argument("give --eps > 0 or --target-elements for oracle " + options.oracle);
    Solution s = *refine_and_solve(scene, caster, options, options.eps, progress, on_pass);
    finish(scene, caster, s, options, progress);
    if (on_pass) on_pass(s);
    return s;
  }

  // Leaves fall as epsilon grows, roughly as a power of it. Start where nothing is refined (the
  // largest oracle value on the initial links) and come down along the power law fitted to the
  // last two trials, at most a decade a step (a trial far below the target gives a poor fit,
  // and a smaller epsilon makes more links per leaf as well as more leaves); then interpolate
  // log(leaves) against log(epsilon) in the bracket. A trial gives up once its leaves pass
  // 1.2 x the target, so that overshooting costs little more than the target does.
  const auto start = Clock::now();
  const double target = options.target_elements;
  const int leaf_limit = static_cast<int>(1.2 * target);
  double eps = 0;
  {
    Refiner refiner(scene, caster, options);
    Hierarchy h = make_hierarchy(scene);
    for (Link& l : refiner.initial_links(h))
      eps = std::max(
          eps, l.oracle_factor * max_channel(refiner.reflectance(h, l.receiver) * h.elements[l.source].radiosity));
  }
  if (!(eps > 0))
    throw std::runtime_error("oracle " + options.oracle + " asks for no refinement anywhere in this scene");
  struct Trial {
    double eps, leaves;
  };
  std::optional<Trial> above, below, previous;  // leaves above and below the target; the trial before the last
  // Only the last trial is kept, so that the search needs the memory of one solve; the best is
  // solved again (deterministically) if it was not the last.
  std::optional<Solution> last;
  SolveOptions best_options = options;
  double best_error = INFINITY, best_eps = eps;
  auto keep = [&](std::optional<Solution> s, const SolveOptions& o, double error) {
    const bool better = s && error < best_error;
    if (better) best_error = error, best_eps = s->stats.eps, best_options = o;
    last = better ? std::move(s) : std::nullopt;
  };
  int searches = 0;
  for (; searches < 40; ++searches) {
    last.reset();
    std::optional<Solution> s = refine_and_solve(scene, caster, options, eps, {}, {}, leaf_limit);
    const double leaves = s ? s->stats.leaves : leaf_limit;  // at least, when it gave up
    const double error = std::fabs(leaves - target) / target;
    if (progress)
      progress("search " + std::to_string(searches + 1) + ": eps " + std::to_string(eps) + " gives " +
               (s ? std::to_string(s->stats.leaves) : "over " + std::to_string(leaf_limit)) + " leaves");
    keep(std::move(s), options, error);
    if (error <= 0.03) break;
    const Trial trial{eps, leaves};
    (leaves > target ? above : below) = trial;
    if (!above) {
      double decades = 1;
      if (previous && previous->leaves < leaves) {
        const double slope = std::log10(leaves / previous->leaves) / std::log10(previous->eps / eps);
        decades = std::clamp(std::log10(target / leaves) / slope, 0.05, 1.0);
      }
      previous = trial;
      eps /= std::pow(10, decades);
      continue;
    }
    if (!below) {
      eps *= 10;
      continue;
    }
    if (above->eps / below->eps > 0.999) {
      // The count jumps across the target (ties, a cascade of splits, or radiosity feeding back
      // between passes): refine with the target as a leaf budget, granted to the links that ask
      // most, at an epsilon low enough for the budget to bind.
      SolveOptions capped = options;
      capped.max_leaves = options.target_elements;
      for (double low = above->eps; best_error > 0.03 && searches < 40; low /= 2, ++searches) {
        last.reset();
        std::optional<Solution> c = refine_and_solve(scene, caster, capped, low, {});
        const int leaves = c->stats.leaves;
        if (progress)
          progress("search " + std::to_string(searches + 1) + ": eps " + std::to_string(low) + " with a budget gives " +
                   std::to_string(leaves) + " leaves");
        keep(std::move(c), capped, std::fabs(leaves - target) / target);
      }
      break;
    }
    const double t = (std::log(target) - std::log(below->leaves)) / (std::log(above->leaves) - std::log(below->leaves));
    const double f = std::clamp(t, 0.1, 0.9);  // keep a bisection's worst case
    eps = std::exp(std::log(below->eps) + f * (std::log(above->eps) - std::log(below->eps)));
  }
  // Replayed with the observer, if any, for its passes.
  Solution best =
      last && !on_pass ? std::move(*last) : *refine_and_solve(scene, caster, best_options, best_eps, {}, on_pass);
  best.stats.searches = searches + 1;
  best.stats.search_seconds = seconds_since(start);
  finish(scene, caster, best, options, progress);
  if (on_pass) on_pass(best);
  return best;
}

std::string describe(const SolveStats& s) {
  std::ostringstream o;
  o.precision(6);
  o << "oracle          " << s.oracle << "\n"
    << "epsilon         " << s.eps
    << (s.leaf_budget > 0 ? " with a budget of " + std::to_string(s.leaf_budget) + " leaves" : "") << "\n"
    << "leaves          " << s.leaves << " (" << s.elements << " elements)\n"
    << "links           " << s.links << "\n"
    << "rays            " << s.rays << "\n"
    << "passes          " << s.passes << " (" << s.iterations << " iterations, residual " << s.residual
    << (s.converged ? "" : ", NOT CONVERGED") << ")\n"
    << "refine time     " << s.refine_seconds << " s\n"
    << "solve time      " << s.solve_seconds << " s";
  if (s.rows_corrected) o << " (row corrections " << s.correction_seconds << " s)";
  o << "\n";
  if (s.searches > 0) o << "epsilon search  " << s.searches << " solves, " << s.search_seconds << " s\n";
  o << "emitted power   " << s.emitted.r << " " << s.emitted.g << " " << s.emitted.b << " W\n"
    << "absorbed power  " << s.absorbed.r << " " << s.absorbed.g << " " << s.absorbed.b << " W\n"
    << "escaped power   " << s.escaped.r << " " << s.escaped.g << " " << s.escaped.b << " W\n"
    << "clamped rows    " << s.clamped_rows << "\n"
    << "H_dv            " << s.entropy << " bits\n"
    << "I_dv            " << s.mutual_information << " bits\n"
    << "I_v             " << s.continuous_mi << " +- " << s.continuous_mi_error << " bits (scene estimate, eq. 8)\n"
    << "delta           " << s.delta << " bits (I_v - I_dv; the links' own delta_ij sum to " << s.link_delta << ")\n";
  return o.str();
}

}  // namespace hrad
