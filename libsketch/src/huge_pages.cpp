#include "sketch/huge_pages.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <new>

namespace sketch {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;  // 2 MiB: one huge page
std::size_t rounded(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }
}  // namespace

void* huge_page_allocate(std::size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes);
  void* p = ::mmap(nullptr, rounded(bytes), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  ::madvise(p, rounded(bytes), MADV_HUGEPAGE);  // a hint: harmless where THP is off
  return p;
}

void keep_freed_memory() noexcept {
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

void huge_page_deallocate(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugePage) return ::operator delete(p);
  ::munmap(p, rounded(bytes));
}

}  // namespace sketch
