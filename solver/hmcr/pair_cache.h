#pragma once
// The oracle factors g(i, j) of element pairs, kept so that a pair that many rays pass through
// is evaluated once. g depends on the two elements' geometry and the seed alone (never on the
// radiosities, which the oracle multiplies in afterwards), so an entry stays valid as long as
// both elements exist, and a forgotten one is recomputed to the same value: what the cache holds
// changes the time, never the result.
//
// Memory grows with the elements, not the interactions: a direct-mapped table of a few entries
// per element, where a new pair replaces the one it collides with.

#include <tbb/spin_mutex.h>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace hrad {

class PairCache {
 public:
  static constexpr std::size_t entries_per_element = 8;

  // Keeps the table at entries_per_element per element (a power of two); not thread-safe.
  void reserve_for(std::size_t elements) {
    std::size_t size = 1024;
    while (size < elements * entries_per_element) size *= 2;
    if (size <= entries_.size()) return;
    std::vector<Entry> old = std::move(entries_);
    entries_.assign(size, Entry{});
    for (const Entry& e : old)
      if (e.key != empty) entries_[slot(e.key)] = e;
  }

  std::optional<double> find(int receiver, int source) const {
    const std::uint64_t key = make_key(receiver, source);
    const std::size_t s = slot(key);
    tbb::spin_mutex::scoped_lock lock(locks_[s % locks_.size()]);
    if (entries_[s].key == key) return entries_[s].value;
    return std::nullopt;
  }

  void insert(int receiver, int source, double value) {
    const std::uint64_t key = make_key(receiver, source);
    const std::size_t s = slot(key);
    tbb::spin_mutex::scoped_lock lock(locks_[s % locks_.size()]);
    entries_[s] = {key, value};
  }

 private:
  static constexpr std::uint64_t empty = ~std::uint64_t{0};
  struct Entry {
    std::uint64_t key = empty;
    double value = 0;
  };
  static std::uint64_t make_key(int receiver, int source) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(receiver)) << 32 | static_cast<std::uint32_t>(source);
  }
  std::size_t slot(std::uint64_t key) const {
    key = (key ^ (key >> 29)) * 0xbf58476d1ce4e5b9ULL;  // spread neighbouring ids over the table
    return static_cast<std::size_t>(key ^ (key >> 32)) & (entries_.size() - 1);
  }

  std::vector<Entry> entries_;
  mutable std::array<tbb::spin_mutex, 256> locks_;
};

}  // namespace hrad
