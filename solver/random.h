#pragma once
// Counter-based random numbers: every value is a hash of (key, index), so a result depends on
// the seed and the work item (element, link, sample), never on thread scheduling.

#include <cstdint>
#include <utility>
#include <vector>

namespace hrad {

// SplitMix64's finalizer: a bijective 64-bit mix with full avalanche.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A key for one work item: hash the seed with up to three identifiers.
constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0) {
  std::uint64_t k = mix64(seed ^ 0x9e3779b97f4a7c15ULL);
  k = mix64(k ^ (a + 0x632be59bd9b4e019ULL));
  k = mix64(k ^ (b + 0x8cb92ba72f3d8dd7ULL));
  return mix64(k ^ (c + 0xd1b54a32d192ed03ULL));
}

class RandomStream {
 public:
  explicit constexpr RandomStream(std::uint64_t key) : key_(key) {}

  constexpr std::uint64_t next_bits() { return mix64(key_ + 0x9e3779b97f4a7c15ULL * ++counter_); }
  // Uniform in [0, 1), 53 bits.
  constexpr double next() { return static_cast<double>(next_bits() >> 11) * 0x1.0p-53; }
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() * n); }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

// n points of a Latin hypercube in [0,1)^2: one per row stratum and one per column stratum,
// both in random order (so that two sets drawn in turn are not paired by stratum). Stratifies
// any n, where a jittered grid needs a square.
inline void latin_hypercube(int n, RandomStream& rng, std::vector<std::pair<double, double>>& points) {
  // The strata's permutations are made in place, in the caller's buffer: the row corrections
  // draw hundreds of thousands of small sets.
  points.resize(n);
  for (int i = 0; i < n; ++i) points[i] = {i, i};
  for (int i = n - 1; i > 0; --i) std::swap(points[i].first, points[rng.below(i + 1)].first);
  for (int i = n - 1; i > 0; --i) std::swap(points[i].second, points[rng.below(i + 1)].second);
  for (auto& [row, column] : points) row = (row + rng.next()) / n, column = (column + rng.next()) / n;
}
inline std::vector<std::pair<double, double>> latin_hypercube(int n, RandomStream& rng) {
  std::vector<std::pair<double, double>> points;
  latin_hypercube(n, rng, points);
  return points;
}

}  // namespace hrad
