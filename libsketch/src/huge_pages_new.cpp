// The programs' global allocation functions (C++ [replacement.functions]): large blocks
// go through sketch::huge_page_map, as the mesh buffers do. This reaches OpenMesh's
// arrays and the shading's images too, whose first-touch page faults cost more than
// their construction on virtual machines (docs/performance.md). How large is set by the
// process (threshold, below). Each block carries a 16-byte header with its size and how
// it was made, for delete. Linked into the executables only, never into the library.
#include <cstdlib>
#include <new>

#include "sketch/huge_pages.hpp"

namespace {

constexpr std::size_t kKeepingThreshold = std::size_t(16) << 20, kOneShotThreshold = std::size_t(1) << 20,
                      kHeader = 16;

// A block this long goes through huge_page_map. 16 MiB in a process that keeps its
// freed memory for the next build (the viewer): glibc keeps and reuses the mid-sized
// blocks there, with no new page faults at all, while each mapping starts fresh. 1 MiB
// (half a huge page, mapped as a whole one) in one that builds once, where a 4 KiB fault
// costs ~10 µs on virtual machines: a 1 MiB block is 256 of them, a huge page one.
std::size_t threshold() noexcept { return sketch::keeping_freed_memory() ? kKeepingThreshold : kOneShotThreshold; }

void* allocate(std::size_t n) noexcept {
  const std::size_t total = n + kHeader;
  void* base = nullptr;
  const bool huge = total >= threshold();
  if (huge) {
    try {
      base = sketch::huge_page_map(total);
    } catch (const std::bad_alloc&) {
      return nullptr;
    }
  } else {
    base = std::malloc(total);
    if (!base) return nullptr;
  }
  // The header: the block's length, and how it was made (the threshold may change when
  // the process starts keeping its freed memory).
  static_cast<std::size_t*>(base)[0] = total;
  static_cast<std::size_t*>(base)[1] = huge ? 1 : 0;
  return static_cast<char*>(base) + kHeader;
}

void release(void* p) noexcept {
  if (!p) return;
  char* base = static_cast<char*>(p) - kHeader;
  const std::size_t total = reinterpret_cast<std::size_t*>(base)[0];
  if (reinterpret_cast<std::size_t*>(base)[1] != 0)
    sketch::huge_page_unmap(base, total);
  else
    std::free(base);
}

}  // namespace

void* operator new(std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }
