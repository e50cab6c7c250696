#include "solver/hmcr/hmcr.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <tuple>

#include "solver/fields.h"
#include "solver/hmcr/pair_cache.h"
#include "solver/oracle.h"
#include "solver/parallel.h"
#include "solver/random.h"
#include "solver/ray_caster.h"
#include "solver/sampling.h"

namespace hrad {

RaySchedule ray_schedule(std::uint64_t rays) {
  RaySchedule s;
  s.first_incremental = std::max<std::uint64_t>(1, rays / 8);
  s.incremental_budget = rays * 3 / 8;
  s.regular_size = std::max<std::uint64_t>(1, rays / 8);
  return s;
}

namespace {

// Rays are traced, descended and deposited in chunks, so that their memory stays bounded
// whatever the budget.
constexpr std::size_t chunk_rays = 1 << 16;

double channel_sum(const Rgb& c) { return c.r + c.g + c.b; }

// Sources of one iteration: each leaf's share of the rays by systematic sampling of the
// cumulative power (a leaf gets the floor or the ceiling of its expected count), the leaf's
// rays numbered first_ray[k] .. first_ray[k + 1].
struct Sources {
  std::vector<int> leaf;
  std::vector<std::uint64_t> first_ray;
  std::vector<Rgb> power_per_ray;  // W, per channel
  double total = 0;                // sum over leaves of A * channel sum of what they shoot
};

// One ray's state through tracing and descent.
struct RayState {
  Vec3 origin, hit;
  Rgb power;
  int source_leaf = -1;
  int hit_patch = -1;              // -1: the ray left the scene or met a back
  int receiver = -1, source = -1;  // the current pair: elements, or cluster nodes (cluster.h)
  int waiting = -1;                // element the descent waits to see split
  double asking = 0;               // the oracle value of the pair that asked for that split
};

struct Accumulators {
  Rgb received, received_sq;  // this iteration's deposits: sum of densities Phi / A, and of their squares
  Rgb total;                  // leaves: the current estimate of B
  Rgb unshot;                 // leaves: what the next incremental iteration shoots
  Rgb last;                   // leaves: the last iterate of B, what the next regular iteration shoots
  Rgb regular_sum;            // leaves: sum over regular iterations of N_k B_k
  Rgb irradiance_sum;         // leaves: sum over regular iterations of N_k H_k
  Rgb variance_sum;           // leaves: sum over regular iterations of N_k^2 Var(B_k)
};

class HierarchicalMonteCarlo {
 public:
  HierarchicalMonteCarlo(const Scene& scene, const RayCaster& caster, const SolveOptions& options, double eps,
                         int leaf_limit)
      : scene_(scene),
        caster_(caster),
        options_(options),
        eps_(eps),
        leaf_limit_(leaf_limit),
        min_split_area_(options.min_area * scene.total_area) {
    if (options.oracle != "uniform" && options.oracle != "none") oracle_ = make_oracle(options.oracle, options.samples);
    s_.hierarchy = make_hierarchy(scene);
    if (options.oracle == "uniform")
      split_uniformly(s_.hierarchy, options.target_elements > 0 ? options.target_elements : 1000, min_split_area_,
                      options.max_depth);
    // Clusters stand above the patches only where an oracle decides where pairs are accepted.
    if (options.clustering && oracle_) {
      s_.clusters = build_cluster_tree(scene);
      pull_cluster_radiosity(s_.clusters, s_.hierarchy);
    }
    clustering_ = !s_.clusters.clusters.empty();
    leaves_ = count_leaves(s_.hierarchy);
    acc_.resize(s_.hierarchy.elements.size());
    for (std::size_t e = 0; e < acc_.size(); ++e) {
      acc_[e].total = acc_[e].unshot = acc_[e].last = s_.hierarchy.elements[e].radiosity;  // E
    }
    cache_.reserve_for(acc_.size() + s_.clusters.clusters.size());
  }

  std::optional<Solution> run(const Progress& progress, const PassObserver& on_pass) {
    const auto start = Clock::now();
    const auto rays_before = caster_.rays_cast();
    SolveStats& st = s_.stats;
    st.method = "hmcr";
    st.oracle = options_.oracle;
    st.eps = eps_;
    st.leaf_budget = options_.max_leaves;
    st.emitted = scene_.emitted_power;

    const RaySchedule schedule = ray_schedule(options_.rays);
    const double emitted = shooting_power(true);
    std::uint64_t spent = 0;
    int iteration = 0;
    // Incremental: rays in proportion to the unshot power, so every ray carries about as much.
    while (spent < schedule.incremental_budget) {
      const double unshot = iteration == 0 ? emitted : shooting_power(true);
      if (iteration > 0 && unshot < schedule.unshot_fraction * emitted) break;
      const auto n = std::min<std::uint64_t>(std::llround(schedule.first_incremental * unshot / emitted),
                                             schedule.incremental_budget - spent);
      if (n < 16) break;
      if (!iterate(++iteration, n, true)) return std::nullopt;
      spent += n;
      ++st.incremental_iterations;
      report(progress, on_pass, iteration, spent, rays_before);
    }
    // Regular: the total power, the results averaged with weights N_k.
    const std::uint64_t remaining = options_.rays - spent;
    const auto regular = std::max<std::uint64_t>(1, (remaining + schedule.regular_size / 2) / schedule.regular_size);
    for (std::uint64_t k = 0; k < regular && spent < options_.rays; ++k) {
      const std::uint64_t n = k + 1 == regular ? options_.rays - spent : remaining / regular;
      if (k + 1 == regular) record_pairs_ = true;
      if (!iterate(++iteration, n, false)) return std::nullopt;
      spent += n;
      ++st.regular_iterations;
      report(progress, on_pass, iteration, spent, rays_before);
    }
    st.iterations = iteration;
    st.passes = iteration;
    st.radiosity_rays = spent;
    st.converged = true;  // a fixed budget, not a tolerance
    finish(rays_before);
    st.solve_seconds = seconds_since(start) - st.refine_seconds;
    return std::move(s_);
  }

  // The largest oracle value over the pairs of patches that `count` rays from the emitters join.
  double largest_top_level_oracle(std::uint64_t count) {
    const Sources sources = choose_sources(true, count, 0);
    std::vector<RayState> rays = trace(sources, 0, 0, count);
    std::vector<double> value(rays.size(), 0);
    parallel_for_index(rays.size(), [&](std::size_t k) {
      const RayState& ray = rays[k];
      if (ray.hit_patch >= 0)
        value[k] = oracle_value(ray.hit_patch, s_.hierarchy.elements[ray.source_leaf].surface.patch);
    });
    return value.empty() ? 0 : *std::max_element(value.begin(), value.end());
  }

 private:
  const Rgb& reflectance(int e) const {
    return scene_.material(scene_.patches[s_.hierarchy.elements[e].surface.patch]).reflectance;
  }
  const Rgb& node_reflectance(int node) const {
    return is_cluster(node) ? s_.clusters.clusters[cluster_index(node)].reflectance : reflectance(node);
  }
  const Rgb& emission(int e) const {
    return scene_.material(scene_.patches[s_.hierarchy.elements[e].surface.patch]).emission;
  }
  bool splittable(const Element& e) const { return e.surface.area > min_split_area_ && e.level < options_.max_depth; }

  double shooting_power(bool incremental) const {
    double sum = 0;
    for (std::size_t e = 0; e < acc_.size(); ++e)
      if (s_.hierarchy.elements[e].is_leaf())
        sum += s_.hierarchy.elements[e].surface.area * channel_sum(incremental ? acc_[e].unshot : acc_[e].last);
    return sum;
  }

  // The oracle's value on a pair of nodes: its cached geometric factor times rho_i B_j.
  double oracle_value(int receiver, int source) {
    double g;
    if (auto cached = cache_.find(receiver, source)) {
      g = *cached;
    } else if (is_cluster(receiver) || is_cluster(source)) {
      int lines = 0;
      g = cluster_oracle_factor(*oracle_, s_.clusters, s_.hierarchy, receiver, source, scene_.total_area,
                                options_.transport_samples, options_.seed, caster_, &lines);
      cache_.insert(receiver, source, g);
      oracle_lines_ += static_cast<std::uint64_t>(lines);
      ++pairs_evaluated_;
    } else {
      const Surface& r = s_.hierarchy.elements[receiver].surface;
      const Surface& s = s_.hierarchy.elements[source].surface;
      const OracleSampling sampling = oracle_->sampling();
      LinkSamples samples;
      if (sampling.points > 0)
        samples = sample_link_looking_again(r, receiver, s, source, sampling.points, sampling.lines_per_point,
                                            options_.seed, caster_);
      g = oracle_->geometric_factor(element_oracle_input(r, s, scene_.total_area, samples));
      cache_.insert(receiver, source, g);
      oracle_lines_ += static_cast<std::uint64_t>(samples.rays);
      ++pairs_evaluated_;
    }
    return g * max_channel(node_reflectance(receiver) * node_radiosity(s_.clusters, s_.hierarchy, source));
  }

  Sources choose_sources(bool incremental, std::uint64_t rays, int iteration) const {
    Sources src;
    const Hierarchy& h = s_.hierarchy;
    std::vector<double> cumulative;
    for (std::size_t e = 0; e < acc_.size(); ++e) {
      if (!h.elements[e].is_leaf()) continue;
      const Rgb& shoot = incremental ? acc_[e].unshot : acc_[e].last;
      const double p = h.elements[e].surface.area * channel_sum(shoot);
      if (!(p > 0)) continue;
      src.leaf.push_back(static_cast<int>(e));
      cumulative.push_back(src.total += p);
    }
    RandomStream rng(stream_key(options_.seed, 0x5eed, static_cast<std::uint64_t>(iteration)));
    const double offset = options_.stratified ? rng.next() : 0;
    src.first_ray.assign(src.leaf.size() + 1, 0);
    if (options_.stratified) {
      // Systematic sampling: ray k takes the leaf whose cumulative interval holds (k + offset) / N.
      for (std::size_t k = 0; k < src.leaf.size(); ++k)
        src.first_ray[k + 1] = std::min<std::uint64_t>(
            rays, static_cast<std::uint64_t>(std::max(0.0, std::ceil(cumulative[k] / src.total * rays - offset))));
      src.first_ray.back() = rays;
    } else {
      // Independent choices, counted per leaf.
      std::vector<std::uint64_t> count(src.leaf.size(), 0);
      for (std::uint64_t r = 0; r < rays; ++r) {
        const double t = rng.next() * src.total;
        ++count[std::min(
            src.leaf.size() - 1,
            static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), t) - cumulative.begin()))];
      }
      for (std::size_t k = 0; k < src.leaf.size(); ++k) src.first_ray[k + 1] = src.first_ray[k] + count[k];
    }
    src.power_per_ray.resize(src.leaf.size());
    for (std::size_t k = 0; k < src.leaf.size(); ++k) {
      const Rgb& shoot = incremental ? acc_[src.leaf[k]].unshot : acc_[src.leaf[k]].last;
      src.power_per_ray[k] = shoot * (src.total / static_cast<double>(rays) / channel_sum(shoot));
    }
    return src;
  }

  // Rays first .. last of the iteration, traced: origin, hit and the pair of patches they join.
  std::vector<RayState> trace(const Sources& src, int iteration, std::uint64_t first, std::uint64_t last) const {
    std::vector<RayState> rays(last - first);
    const Hierarchy& h = s_.hierarchy;
    const auto k_first = static_cast<std::size_t>(std::upper_bound(src.first_ray.begin(), src.first_ray.end(), first) -
                                                  src.first_ray.begin() - 1);
    const auto k_last = static_cast<std::size_t>(std::lower_bound(src.first_ray.begin(), src.first_ray.end(), last) -
                                                 src.first_ray.begin());
    parallel_for_index(k_last - k_first, [&](std::size_t i) {
      const std::size_t k = k_first + i;
      const int leaf = src.leaf[k];
      const Surface& surface = h.elements[leaf].surface;
      const AreaMap map = make_area_map(surface.shape);
      const std::uint64_t n = src.first_ray[k + 1] - src.first_ray[k];
      RandomStream rng(
          stream_key(options_.seed, static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(leaf)));
      // A randomly shifted rank-1 lattice in [0,1)^4 per leaf: each coordinate alone is
      // stratified into the leaf's n rays (Cranley-Patterson rotation keeps it unbiased).
      const double shift[4] = {rng.next(), rng.next(), rng.next(), rng.next()};
      const std::uint64_t generator = lattice_generator(n);
      for (std::uint64_t j = std::max(first, src.first_ray[k]); j < std::min(last, src.first_ray[k + 1]); ++j) {
        const std::uint64_t m = j - src.first_ray[k];
        double u[4];
        if (options_.stratified) {
          std::uint64_t g = 1;
          for (int d = 0; d < 4; ++d, g = (g * generator) % n) {
            const double x = static_cast<double>((m * g) % n) / static_cast<double>(n) + shift[d];
            u[d] = x - std::floor(x);
          }
        } else {
          RandomStream ray_rng(stream_key(options_.seed, static_cast<std::uint64_t>(iteration), j, 1));
          for (double& x : u) x = ray_rng.next();
        }
        RayState& ray = rays[j - first];
        ray.source_leaf = leaf;
        ray.origin = sample_point(map, u[0], u[1]);
        ray.power = src.power_per_ray[k];
        const Vec3 direction = cosine_direction(surface.normal, u[2], u[3]);
        const std::optional<Hit> hit = caster_.closest_hit(ray.origin, direction);
        if (!hit || dot(direction, scene_.patches[hit->patch].normal) >= 0) continue;  // escaped, or met a back
        ray.hit = hit->point;
        ray.hit_patch = hit->patch;
        // With clusters every pair starts from the root's with itself.
        ray.receiver = clustering_ ? s_.clusters.root() : hit->patch;
        ray.source = clustering_ ? s_.clusters.root() : surface.patch;
      }
    });
    return rays;
  }

  // A generator coprime to n near n / golden ratio, so that the lattice's points spread.
  static std::uint64_t lattice_generator(std::uint64_t n) {
    if (n <= 2) return 1;
    auto g = static_cast<std::uint64_t>(static_cast<double>(n) * 0.6180339887498949);
    while (std::gcd(g, n) != 1) ++g;
    return g;
  }

  // Descends one ray's pair as far as the hierarchy allows: returns when the oracle accepts the
  // pair (waiting = -1) or a leaf must first be split (waiting = that leaf).
  void descend(RayState& ray) {
    ray.waiting = -1;
    if (ray.hit_patch < 0 || !oracle_) {
      if (ray.hit_patch >= 0 && options_.oracle == "uniform") {
        while (!s_.hierarchy.elements[ray.receiver].is_leaf())
          ray.receiver = child_containing(s_.hierarchy, ray.receiver, ray.hit);
        ray.source = ray.source_leaf;
      }
      return;
    }
    const Hierarchy& h = s_.hierarchy;
    for (;;) {
      if (is_cluster(ray.receiver) || is_cluster(ray.source)) {
        if (!descend_through_clusters(ray)) return;
        continue;
      }
      const double value = oracle_value(ray.receiver, ray.source);
      if (value < eps_) return;
      const Element& r = h.elements[ray.receiver];
      const Element& s = h.elements[ray.source];
      const bool receiver_first = r.surface.area >= s.surface.area;
      int e = -1;
      if (splittable(receiver_first ? r : s))
        e = receiver_first ? ray.receiver : ray.source;
      else if (splittable(receiver_first ? s : r))
        e = receiver_first ? ray.source : ray.receiver;
      if (e < 0) return;
      if (h.elements[e].is_leaf()) {
        ray.waiting = e;
        ray.asking = value;
        return;
      }
      if (e == ray.receiver)
        ray.receiver = child_containing(h, e, ray.hit);
      else
        ray.source = child_containing(h, e, ray.origin);
    }
  }

  // One step of the descent of a pair with a cluster end, as link HR refines a link with one
  // (Refiner::refine_clusters): ends too close for a link split their larger cluster without
  // an oracle; otherwise, where the oracle asks, the larger end is split, element or cluster.
  // False when the pair is accepted or must wait for an element's split.
  bool descend_through_clusters(RayState& ray) {
    const ClusterTree& t = s_.clusters;
    const Hierarchy& h = s_.hierarchy;
    const double r = node_radius(t, h, ray.receiver), s = node_radius(t, h, ray.source);
    int end = -1;
    double value = 0;
    if (!well_separated(t, h, ray.receiver, ray.source)) {
      end = end_to_separate(t, h, ray.receiver, ray.source);
    } else {
      value = oracle_value(ray.receiver, ray.source);
      if (value < eps_) return false;
      const int larger = r >= s ? ray.receiver : ray.source, smaller = r >= s ? ray.source : ray.receiver;
      for (int candidate : {larger, smaller})
        if (is_cluster(candidate) || splittable(h.elements[candidate])) {
          end = candidate;
          break;
        }
      if (end == -1) return false;
    }
    const bool receiving = end == ray.receiver;
    int& node = receiving ? ray.receiver : ray.source;
    if (is_cluster(end)) {
      node = child_holding(t, end, receiving ? ray.hit_patch : h.elements[ray.source_leaf].surface.patch);
    } else if (h.elements[end].is_leaf()) {
      ray.waiting = end;
      ray.asking = value;
      return false;
    } else {
      node = child_containing(h, end, receiving ? ray.hit : ray.origin);
    }
    return true;
  }

  void split_element(int e) {
    split(s_.hierarchy, e);
    const Accumulators parent = acc_[e];
    for (int c = 0; c < 4; ++c) {
      Accumulators child = parent;
      child.received = child.received_sq = Rgb{};
      acc_.push_back(child);
    }
    leaves_ += 3;
  }

  // Shoots n rays; false if the leaves passed the limit.
  bool iterate(int iteration, std::uint64_t n, bool incremental) {
    const Sources sources = choose_sources(incremental, n, iteration);
    ray_power_ = sources.total / static_cast<double>(n) / 3;
    for (Accumulators& a : acc_) a.received = a.received_sq = Rgb{};
    if (record_pairs_) pairs_.clear();
    for (std::uint64_t first = 0; first < n; first += chunk_rays) {
      const std::uint64_t last = std::min(n, first + chunk_rays);
      options_.limits.stop.check();
      std::vector<RayState> rays = trace(sources, iteration, first, last);
      const auto t = Clock::now();
      std::vector<std::size_t> active(rays.size());
      std::iota(active.begin(), active.end(), std::size_t{0});
      while (!active.empty()) {
        parallel_for_index(active.size(), [&](std::size_t a) { descend(rays[active[a]]); });
        std::erase_if(active, [&](std::size_t k) { return rays[k].waiting < 0; });
        // Split in ray order (or, under a leaf budget, the rays that ask most first), so that
        // element ids do not depend on threads; a ray refused by the budget stops where it is.
        if (options_.max_leaves > 0)
          std::stable_sort(active.begin(), active.end(),
                           [&](std::size_t a, std::size_t b) { return rays[a].asking > rays[b].asking; });
        for (std::size_t k : active) {
          const int e = rays[k].waiting;
          if (!s_.hierarchy.elements[e].is_leaf()) continue;
          if (options_.max_leaves > 0 && leaves_ + 3 > options_.max_leaves) {
            rays[k].waiting = -1;
            continue;
          }
          split_element(e);
          if (leaf_limit_ > 0 && leaves_ > leaf_limit_) return false;
        }
        options_.limits.check(s_.hierarchy.elements.size(), leaves_, 0);
        std::erase_if(active, [&](std::size_t k) { return rays[k].waiting < 0; });
        std::sort(active.begin(), active.end());
      }
      cache_.reserve_for(acc_.size() + s_.clusters.clusters.size());
      s_.stats.refine_seconds += seconds_since(t);
      // A ray accepted at a cluster gives its power to the patch it hit, the coarsest element
      // that holds its end. Spread over the cluster's patches by their orientation to the ray
      // (RenderPark's oriented clustering), it lit what they hide from each other: in a room
      // furnished with boxes, the boxes read 1.8% dark (hmcr_test.cpp).
      const bool to_leaf = options_.deposit == "leaf";
      parallel_for_index(rays.size(), [&](std::size_t k) {
        RayState& ray = rays[k];
        if (ray.hit_patch < 0) return;
        if (is_cluster(ray.receiver)) ray.receiver = ray.hit_patch;
        while (to_leaf && !s_.hierarchy.elements[ray.receiver].is_leaf())
          ray.receiver = child_containing(s_.hierarchy, ray.receiver, ray.hit);
      });
      for (const RayState& ray : rays) {
        if (ray.hit_patch < 0) continue;
        const double area = s_.hierarchy.elements[ray.receiver].surface.area;
        const Rgb density = ray.power * (1 / area);
        acc_[ray.receiver].received += density;
        acc_[ray.receiver].received_sq += density * density;
        if (record_pairs_) pairs_.emplace_back(ray.receiver, ray.source);
      }
    }
    push_pull(incremental, static_cast<double>(n));
    if (clustering_) pull_cluster_radiosity(s_.clusters, s_.hierarchy);
    return true;
  }

  // Irradiance down to the leaves, their new radiosity, and area averages up.
  void push_pull(bool incremental, double rays) {
    if (!incremental) regular_weight_ += rays;
    parallel_for_index(static_cast<std::size_t>(s_.hierarchy.patch_count),
                       [&](std::size_t p) { push_pull(static_cast<int>(p), Rgb{}, Rgb{}, incremental, rays); });
  }

  void push_pull(int e, Rgb above, Rgb above_sq, bool incremental, double rays) {
    Element& el = s_.hierarchy.elements[e];
    Accumulators& a = acc_[e];
    const Rgb h = above + a.received, q = above_sq + a.received_sq;
    if (el.is_leaf()) {
      const Rgb& rho = reflectance(e);
      if (incremental) {
        a.unshot = rho * h;
        a.total += a.unshot;
        a.last = a.total;
        el.irradiance += h;  // until the regular iterations begin
      } else {
        // Each iteration shoots the last iterate, not the average: a start that is off (the
        // incremental phase's, or a coarser mesh's) then fades geometrically, by rho per iteration.
        a.last = emission(e) + rho * h;
        a.regular_sum += a.last * rays;
        a.irradiance_sum += h * rays;
        // The variance of this iteration's H from its rays' scores, at least that of one ray's
        // hit: a leaf that few rays reach is not reported as exact.
        const Rgb variance = q - h * h * (1 / rays);
        const double one_hit = std::pow(ray_power_ / el.surface.area, 2);
        a.variance_sum +=
            rho * rho *
            Rgb{std::max(one_hit, variance.r), std::max(one_hit, variance.g), std::max(one_hit, variance.b)} *
            (rays * rays);
        a.total = a.regular_sum * (1 / regular_weight_);
        el.irradiance = a.irradiance_sum * (1 / regular_weight_);
      }
      el.radiosity = a.total;
      return;
    }
    Rgb b;
    const int first = el.first_child;
    for (int c = first; c < first + 4; ++c) {
      push_pull(c, h, q, incremental, rays);
      b += s_.hierarchy.elements[c].radiosity * s_.hierarchy.elements[c].surface.area;
    }
    el.radiosity = b * (1 / el.surface.area);
    a.total = el.radiosity;
  }

  void report(const Progress& progress, const PassObserver& on_pass, int iteration, std::uint64_t spent,
              std::uint64_t rays_before) {
    if (progress) {
      constexpr int width = 30;
      const int done = static_cast<int>(width * static_cast<double>(spent) / static_cast<double>(options_.rays));
      progress("hmcr " + options_.oracle + " [" + std::string(done, '#') + std::string(width - done, '.') + "] " +
               std::to_string(spent) + "/" + std::to_string(options_.rays) + " rays, iteration " +
               std::to_string(iteration) + (s_.stats.regular_iterations > 0 ? " (regular)" : " (incremental)") + ", " +
               std::to_string(leaves_) + " leaves");
    }
    if (on_pass) {
      s_.stats.passes = iteration;
      s_.stats.radiosity_rays = spent;
      Solution snapshot = s_;
      finish_into(snapshot, rays_before);
      on_pass(snapshot);
    }
  }

  void finish(std::uint64_t rays_before) { finish_into(s_, rays_before); }

  // Standard errors, the accepted pairs as links with their information, fields and counts.
  void finish_into(Solution& s, std::uint64_t rays_before) {
    Hierarchy& h = s.hierarchy;
    SolveStats& st = s.stats;
    s.radiosity_stderr.assign(h.elements.size(), Rgb{});
    for (std::size_t e = h.elements.size(); e-- > 0;) {  // children follow their parents
      const Element& el = h.elements[e];
      if (el.is_leaf()) {
        if (regular_weight_ > 0) {
          const Rgb v = acc_[e].variance_sum * (1 / (regular_weight_ * regular_weight_));
          s.radiosity_stderr[e] = {std::sqrt(v.r), std::sqrt(v.g), std::sqrt(v.b)};
        }
        continue;
      }
      Rgb v;  // the children's errors taken as independent
      for (int c = el.first_child; c < el.first_child + 4; ++c) {
        const double w = h.elements[c].surface.area / el.surface.area;
        v += s.radiosity_stderr[c] * s.radiosity_stderr[c] * (w * w);
      }
      s.radiosity_stderr[e] = {std::sqrt(v.r), std::sqrt(v.g), std::sqrt(v.b)};
    }
    st.absorbed = Rgb{};
    for (std::size_t e = 0; e < h.elements.size(); ++e) {
      const Element& el = h.elements[e];
      if (el.is_leaf())
        st.absorbed += (Rgb{1, 1, 1} - reflectance(static_cast<int>(e))) * el.irradiance * el.surface.area;
    }
    st.escaped = st.emitted - st.absorbed;

    std::sort(pairs_.begin(), pairs_.end());
    pairs_.erase(std::unique(pairs_.begin(), pairs_.end()), pairs_.end());
    std::vector<std::pair<int, int>> element_pairs, cluster_pairs;
    for (const auto& pair : pairs_)
      (is_cluster(pair.first) || is_cluster(pair.second) ? cluster_pairs : element_pairs).push_back(pair);
    s.cluster_links.assign(cluster_pairs.size(), ClusterLink{});
    parallel_for_index(cluster_pairs.size(), [&](std::size_t k) {
      Link& l = s.cluster_links[k].link;
      std::tie(l.receiver, l.source) = cluster_pairs[k];
      set_cluster_transport(s.cluster_links[k], s.clusters, h, options_.cluster_samples, options_.seed, caster_,
                            scene_.total_area, options_.quadrature_tolerance);
      l.oracle = oracle_value(l.receiver, l.source);
    });
    s.links.assign(element_pairs.size(), Link{});
    parallel_for_index(element_pairs.size(), [&](std::size_t k) {
      Link& l = s.links[k];
      std::tie(l.receiver, l.source) = element_pairs[k];
      const Surface& r = h.elements[l.receiver].surface;
      const Surface& src = h.elements[l.source].surface;
      const LinkSamples samples =
          sample_link(r, l.receiver, src, l.source, options_.transport_samples, 1, options_.seed, caster_);
      set_transport(l, samples, r, src, scene_.total_area, options_.form_factor, options_.quadrature_tolerance);
      if (oracle_) l.oracle = oracle_value(l.receiver, l.source);
    });
    st.leaves = leaves_;
    st.elements = static_cast<int>(h.elements.size());
    st.clusters = static_cast<int>(s.clusters.clusters.size());
    st.cluster_links = static_cast<int>(s.cluster_links.size());
    st.links = static_cast<int>(s.links.size()) + st.cluster_links;
    st.oracle_lines = oracle_lines_;
    st.pairs_evaluated = pairs_evaluated_;
    // The information of the pairs with a cluster end reaches the leaves below them as link HR's
    // does, each leaf by its own inner integral to the other end (no lines: the fields only).
    const ClusterLeafLight light = s.cluster_links.empty()
                                       ? ClusterLeafLight{}
                                       : cluster_leaf_light(s.clusters, h, s.cluster_links, caster_,
                                                            options_.quadrature_tolerance, 0, options_.seed);
    st.rays = caster_.rays_cast() - rays_before;
    compute_fields(scene_, s, eps_, light);
  }

  const Scene& scene_;
  const RayCaster& caster_;
  const SolveOptions& options_;
  const double eps_;
  const int leaf_limit_;
  const double min_split_area_;
  std::unique_ptr<Oracle> oracle_;
  Solution s_;
  std::vector<Accumulators> acc_;  // per element
  PairCache cache_;
  int leaves_ = 0;
  bool clustering_ = false;    // pairs start from the root cluster's with itself
  double regular_weight_ = 0;  // sum of the regular iterations' ray counts
  double ray_power_ = 0;       // this iteration's mean power per ray and channel, W
  bool record_pairs_ = false;  // in the last iteration: (deposit receiver, accepted source) become the links
  std::vector<std::pair<int, int>> pairs_;
  std::atomic<std::uint64_t> oracle_lines_{0}, pairs_evaluated_{0};
};

}  // namespace

std::optional<Solution> solve_hmcr(const Scene& scene, const RayCaster& caster, const SolveOptions& options, double eps,
                                   const Progress& progress, const PassObserver& on_pass, int leaf_limit) {
  HierarchicalMonteCarlo solver(scene, caster, options, eps, leaf_limit);
  return solver.run(progress, on_pass);
}

double largest_sampled_oracle(const Scene& scene, const RayCaster& caster, const SolveOptions& options) {
  HierarchicalMonteCarlo solver(scene, caster, options, INFINITY, 0);
  return solver.largest_top_level_oracle(16384);
}

}  // namespace hrad
