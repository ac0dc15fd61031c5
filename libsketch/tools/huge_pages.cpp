// The programs' global allocation functions (C++ [replacement.functions]): blocks of
// 16 MiB and more are mapped with transparent huge pages, as the mesh buffers are
// (sketch/indexed_mesh.hpp). This reaches OpenMesh's arrays too, whose first-touch page
// faults cost more than their construction on virtual machines (docs/performance.md).
// Linked into the executables only, never into the library. Each block carries a 16-byte
// header with its size, so delete knows how it was made.
#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace {

// Only really large blocks: mid-sized ones are better served by glibc, which keeps and
// reuses them (no new page faults at all), while each mapping here starts fresh.
constexpr std::size_t kHuge = std::size_t(2) << 20, kThreshold = std::size_t(16) << 20, kHeader = 16;

void* allocate(std::size_t n) {
  const std::size_t total = n + kHeader;
  void* base;
  if (total >= kThreshold) {
    const std::size_t rounded = (total + kHuge - 1) / kHuge * kHuge;
    base = ::mmap(nullptr, rounded, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (base == MAP_FAILED) return nullptr;
    ::madvise(base, rounded, MADV_HUGEPAGE);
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
    ::munmap(base, (total + kHuge - 1) / kHuge * kHuge);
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
