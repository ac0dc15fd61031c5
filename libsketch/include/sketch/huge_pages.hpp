// Large buffers ask the kernel for transparent huge pages (madvise(MADV_HUGEPAGE)): a
// million-triangle mesh is ~28 MB written once, and on machines where a first-touch page
// fault is expensive (virtual machines) the 4 KiB faults cost more than building the
// mesh (docs/performance.md). The one mechanism: the mesh buffers use it through
// HugePageAllocator, and the programs' global operator new (huge_pages_new.cpp) sends
// its largest blocks through it too, which reaches OpenMesh's arrays.
#pragma once

#include <cstddef>

namespace sketch {

// Blocks of 2 MiB (one huge page) and more are mapped in whole huge pages, on a 2 MiB
// boundary, and advised; smaller ones are ordinary allocations. Deallocate with the size
// given to allocate.
void* huge_page_allocate(std::size_t bytes);
void huge_page_deallocate(void* p, std::size_t bytes) noexcept;
// Whatever the length: whole huge pages (the programs' operator new, which decides what
// goes here and records it with the block). Unmap with the length given to map.
void* huge_page_map(std::size_t bytes);
void huge_page_unmap(void* p, std::size_t bytes) noexcept;

// In a process that does not keep its freed memory (below), the mappings freed are handed
// to the next buffers, cut to their length and merged with their freed neighbours, instead
// of fresh mappings (first-touch faults again): a one-shot 4K build maps 2.7 times its
// peak otherwise. What is kept never makes the process hold more than the most it has had
// in use at once: a fresh mapping first gives back what is kept beyond that.
struct HugePageUse {
  std::size_t in_use = 0, kept = 0, most_in_use = 0;  // bytes of mappings
};
HugePageUse huge_page_use() noexcept;

// For a long-running process that rebuilds models again and again (the viewer): glibc
// keeps freed blocks of up to 32 MiB in its heap for the next build instead of unmapping
// them (each fresh mapping is first-touch page faults again: a third of a full-resolution
// build here), and returns memory to the system only beyond 256 MiB free. The huge-page
// mappings are kept the same way: up to 32 of them and 256 MiB, reused for a buffer as
// long or up to half as long. The peak stays what it was; nothing grows with the number
// of builds.
void keep_freed_memory() noexcept;
// Whether keep_freed_memory has been called.
bool keeping_freed_memory() noexcept;

// After keep_freed_memory (else nothing): at least `bytes` of free heap written once and
// kept, so the next buffers that outgrow what the process's builds have freed take
// memory already in place instead of first-touch page faults in the middle of an update
// — the heap prefaulting real-time Linux programs do at start. Written in 4 MiB blocks
// (below the heap's mapping threshold), then freed back to the heap's top; at most three
// quarters of the 256 MiB of free heap glibc is told to keep.
void prefault_heap(std::size_t bytes) noexcept;

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)
  T* allocate(std::size_t n) { return static_cast<T*>(huge_page_allocate(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { huge_page_deallocate(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

}  // namespace sketch
