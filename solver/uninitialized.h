#pragma once
// Large arrays made without values and filled in parallel, so that their pages are first
// touched on every thread, not all on one by the constructor. On a virtual machine a page the
// process has not touched before can cost far more to map than to write: zeroing TI's
// row-correction factors at 20,000 leaves took 0.22 s of one thread, and 0.02 s where the
// process had freed as much just before.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace hrad {

// std::allocator, but value-less construction leaves trivial types as they are.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <typename T>
using UninitializedVector = std::vector<T, DefaultInitAllocator<T>>;

// `count` copies of `value`, written in parallel.
template <typename T>
void assign_in_parallel(UninitializedVector<T>& v, std::size_t count, const T& value) {
  v.clear();
  v.resize(count);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, count, std::size_t{1} << 18),
      [&](const tbb::blocked_range<std::size_t>& r) { std::fill(v.begin() + r.begin(), v.begin() + r.end(), value); });
}

}  // namespace hrad
