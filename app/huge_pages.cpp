// Large blocks on transparent huge pages, for the whole process.
//
// The solvers' largest arrays (links, elements, the row corrections' factor per leaf and link)
// are read out of order, and on 4 KiB pages each first touch is a page fault and most reads a
// TLB miss. Debian's kernel gives huge pages only to memory advised for them
// (transparent_hugepage=madvise), and glibc advises none unless GLIBC_TUNABLES asks, which must
// be set before the process starts. So operator new advises every block of 4 MiB or more
// (measured in the README, Huge pages: TI at 20,000 leaves 9% faster, TP 11%).

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20;
constexpr std::size_t advised_from = std::size_t{4} << 20;

void advise_huge_pages(void* block, std::size_t size) {
  // The whole huge pages inside the block: the kernel maps only aligned ones as huge.
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(block) + huge_page - 1) & ~(huge_page - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(block) + size) & ~(huge_page - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice: failure is harmless
}

}  // namespace

void* operator new(std::size_t size) {
  for (;;) {
    if (void* block = std::malloc(size > 0 ? size : 1)) {
      if (size >= advised_from) advise_huge_pages(block, size);
      return block;
    }
    const std::new_handler handler = std::get_new_handler();  // as the standard's operator new
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void operator delete(void* block) noexcept { std::free(block); }
void operator delete(void* block, std::size_t) noexcept { std::free(block); }
