#pragma once
// What a solve may use, and how it stops when asked to. Both are checked where the work grows
// and in every long loop, so that a run stops within a second and leaves nothing half-made:
// each throws, and what the solver was building unwinds with the stack.

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace hrad {

// A request to stop from outside the solver (Ctrl-C, a signal), read where stopping is safe.
struct StopRequested : std::runtime_error {
  StopRequested() : std::runtime_error("stopped on request") {}
};

class StopToken {
 public:
  StopToken() = default;
  explicit StopToken(const std::atomic<bool>* flag) : flag_(flag) {}
  bool requested() const { return flag_ && flag_->load(std::memory_order_relaxed); }
  void check() const {
    if (requested()) throw StopRequested();
  }

 private:
  const std::atomic<bool>* flag_ = nullptr;
};

// A refinement that would pass the memory budget or the element limit. hmcr's epsilon search
// takes it for "too fine" and tries a coarser epsilon; a solve fails with it.
struct LimitExceeded : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A link-HR solution's memory, at most 1 KiB per leaf and 256 B per link (measured for every
// oracle and the office: the README's memory table), the row corrections' own arrays apart.
inline constexpr std::size_t bytes_per_leaf = 1024, bytes_per_link = 256;
inline std::size_t estimated_bytes(std::size_t leaves, std::size_t links) {
  return leaves * bytes_per_leaf + links * bytes_per_link;
}

struct Limits {
  std::size_t max_bytes = 0;     // > 0: the memory budget of a solve
  std::size_t max_elements = 0;  // > 0: no solve makes more elements than this
  StopToken stop;

  // Throws LimitExceeded when a solution of this size, plus `extra` bytes, passes a limit.
  void check(std::size_t elements, std::size_t leaves, std::size_t links, std::size_t extra = 0) const {
    stop.check();
    if (max_elements > 0 && elements > max_elements)
      throw LimitExceeded("the refinement passed " + std::to_string(max_elements) +
                          " elements (--max-elements): raise --eps, lower --target-elements, or raise the limit");
    const std::size_t need = estimated_bytes(leaves, links) + extra;
    if (max_bytes > 0 && need > max_bytes)
      throw LimitExceeded("the refinement would need about " + size_text(need) + ", more than the budget of " +
                          size_text(max_bytes) + " (--max-memory): raise --eps, lower --target-elements or --rays, " +
                          "or raise --max-memory");
  }

 private:
  static std::string size_text(std::size_t bytes) {
    const bool gib = bytes >= (1ull << 30);
    const double value = static_cast<double>(bytes) / (gib ? 1ull << 30 : 1ull << 20);
    std::string s = std::to_string(value);
    return s.substr(0, s.find('.') + 2) + (gib ? " GiB" : " MiB");
  }
};

}  // namespace hrad
