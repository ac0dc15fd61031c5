// The programs' global allocation functions (C++ [replacement.functions]): blocks of
// 16 MiB and more go through sketch::huge_page_allocate, as the mesh buffers do. This
// reaches OpenMesh's arrays too, whose first-touch page faults cost more than their
// construction on virtual machines (docs/performance.md). Only really large blocks:
// mid-sized ones are better served by glibc, which keeps and reuses them (no new page
// faults at all), while each mapping starts fresh. Each block carries a 16-byte header
// with its size, so delete knows how it was made. Linked into the executables only,
// never into the library.
#include <cstdlib>
#include <new>

#include "sketch/huge_pages.hpp"

namespace {

constexpr std::size_t kThreshold = std::size_t(16) << 20, kHeader = 16;

void* allocate(std::size_t n) noexcept {
  const std::size_t total = n + kHeader;
  void* base = nullptr;
  if (total >= kThreshold) {
    try {
      base = sketch::huge_page_allocate(total);
    } catch (const std::bad_alloc&) {
      return nullptr;
    }
  } else {
    base = std::malloc(total);
    if (!base) return nullptr;
  }
  *static_cast<std::size_t*>(base) = total;
  return static_cast<char*>(base) + kHeader;
}

void release(void* p) noexcept {
  if (!p) return;
  char* base = static_cast<char*>(p) - kHeader;
  const std::size_t total = *reinterpret_cast<std::size_t*>(base);
  if (total >= kThreshold)
    sketch::huge_page_deallocate(base, total);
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
