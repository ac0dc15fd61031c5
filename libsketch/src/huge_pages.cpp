#include "sketch/huge_pages.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <vector>

namespace sketch {

namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;  // 2 MiB: one huge page
std::atomic<bool> keeping{false};
constexpr std::size_t kKeepBytes = std::size_t(256) << 20, kKeepMappings = 32;
constexpr int kTrimBytes = 256 << 20;  // glibc returns free heap beyond this to the system

std::size_t rounded(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

struct Mapping {
  void* p = nullptr;
  std::size_t bytes = 0;  // its length
};

// Freed mappings kept for the next build (keep_freed_memory), and the live ones that are
// longer than their owner asked for (a kept mapping reused for a smaller buffer), whose
// length deallocate cannot know from the size it is given.
struct Kept {
  std::mutex mutex;
  std::vector<Mapping> free, lent;
  std::size_t free_bytes = 0;
  Kept() { free.reserve(kKeepMappings), lent.reserve(kKeepMappings); }
};
Kept& kept() {
  static Kept* k = new Kept;  // never destroyed: buffers may be freed during exit
  return *k;
}

// A process that does not keep its freed memory for a next build (keep_freed_memory):
// the mappings its stages free are handed to its later stages instead of fresh ones, and
// never so that it holds more than the most it has had in use. A fresh mapping's pages
// are first-touch faults (0.8–1.6 ms/MB here, docs/performance.md), and a 4K build frees
// and maps again more than twice its peak. Freed mappings are merged with their
// neighbours and cut to the length asked for (the rest stays for the next).
struct Reuse {
  std::mutex mutex;
  std::vector<Mapping> free;  // by address
  std::size_t live = 0, free_bytes = 0, most_live = 0;
};
Reuse& reuse() {
  static Reuse* r = new Reuse;  // never destroyed: buffers may be freed during exit
  return *r;
}

// `length` (whole huge pages) at an address that is a multiple of 2 MiB: the kernel backs
// only aligned 2 MiB ranges with a huge page, so an unaligned mapping would take 4 KiB
// pages for up to 2 MiB of it (all of it, for one huge page's length), each a fault.
void* map(std::size_t length) {
  void* p = ::mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
  if (aligned > start) ::munmap(p, aligned - start);
  if (const std::uintptr_t end = start + length + kHugePage; end > aligned + length)
    ::munmap(reinterpret_cast<void*>(aligned + length), end - aligned - length);
  ::madvise(reinterpret_cast<void*>(aligned), length, MADV_HUGEPAGE);  // a hint: harmless where THP is off
  return reinterpret_cast<void*>(aligned);
}

}  // namespace

void* huge_page_allocate(std::size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes);
  return huge_page_map(bytes);
}

void huge_page_deallocate(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugePage) return ::operator delete(p);
  huge_page_unmap(p, bytes);
}

void* huge_page_map(std::size_t bytes) {
  const std::size_t need = rounded(std::max<std::size_t>(bytes, 1));
  if (keeping.load(std::memory_order_relaxed)) {
    Kept& k = kept();
    std::lock_guard lock(k.mutex);
    // The shortest kept mapping that is long enough.
    std::size_t best = k.free.size();
    for (std::size_t i = 0; i < k.free.size(); ++i)
      if (k.free[i].bytes >= need && (best == k.free.size() || k.free[i].bytes < k.free[best].bytes)) best = i;
    if (best < k.free.size() && (k.free[best].bytes == need || k.lent.size() < kKeepMappings)) {
      const Mapping m = k.free[best];
      k.free.erase(k.free.begin() + static_cast<std::ptrdiff_t>(best));
      k.free_bytes -= m.bytes;
      if (m.bytes != need) k.lent.push_back(m);
      return m.p;
    }
    return map(need);
  }
  {
    Reuse& r = reuse();
    std::lock_guard lock(r.mutex);
    std::size_t best = r.free.size();
    for (std::size_t i = 0; i < r.free.size(); ++i)
      if (r.free[i].bytes >= need && (best == r.free.size() || r.free[i].bytes < r.free[best].bytes)) best = i;
    r.live += need;
    if (best < r.free.size()) {
      Mapping& m = r.free[best];
      void* p = m.p;
      r.free_bytes -= need;
      if (m.bytes == need)
        r.free.erase(r.free.begin() + static_cast<std::ptrdiff_t>(best));
      else
        m.p = static_cast<char*>(m.p) + need, m.bytes -= need;
      r.most_live = std::max(r.most_live, r.live);
      return p;
    }
    // A fresh mapping: first what is kept goes back, as far as the process would hold more
    // than the most it has had in use.
    r.most_live = std::max(r.most_live, r.live);
    while (!r.free.empty() && r.live + r.free_bytes > r.most_live) {
      auto largest = std::max_element(r.free.begin(), r.free.end(),
                                      [](const Mapping& a, const Mapping& b) { return a.bytes < b.bytes; });
      ::munmap(largest->p, largest->bytes);
      r.free_bytes -= largest->bytes;
      r.free.erase(largest);
    }
    try {
      return map(need);
    } catch (const std::bad_alloc&) {
      r.live -= need;
      throw;
    }
  }
}

void huge_page_unmap(void* p, std::size_t bytes) noexcept {
  std::size_t length = rounded(std::max<std::size_t>(bytes, 1));
  if (keeping.load(std::memory_order_relaxed)) {
    Kept& k = kept();
    std::lock_guard lock(k.mutex);
    for (std::size_t i = 0; i < k.lent.size(); ++i)
      if (k.lent[i].p == p) {
        length = k.lent[i].bytes;
        k.lent.erase(k.lent.begin() + static_cast<std::ptrdiff_t>(i));
        break;
      }
    if (length <= kKeepBytes) {
      // The oldest go first when the kept ones would exceed the limits.
      while (!k.free.empty() && (k.free_bytes + length > kKeepBytes || k.free.size() >= kKeepMappings)) {
        ::munmap(k.free.front().p, k.free.front().bytes);
        k.free_bytes -= k.free.front().bytes;
        k.free.erase(k.free.begin());
      }
      k.free.push_back({p, length});
      k.free_bytes += length;
      return;
    }
    ::munmap(p, length);
    return;
  }
  {
    Reuse& r = reuse();
    std::lock_guard lock(r.mutex);
    r.live -= length;
    // Kept by address, merged with a kept neighbour on either side.
    auto it = std::lower_bound(r.free.begin(), r.free.end(), p,
                               [](const Mapping& m, void* q) { return std::less<void*>()(m.p, q); });
    it = r.free.insert(it, {p, length});
    r.free_bytes += length;
    if (it + 1 != r.free.end() && static_cast<char*>(it->p) + it->bytes == (it + 1)->p)
      it->bytes += (it + 1)->bytes, r.free.erase(it + 1);
    if (it != r.free.begin() && static_cast<char*>((it - 1)->p) + (it - 1)->bytes == it->p)
      (it - 1)->bytes += it->bytes, r.free.erase(it);
  }
}

void keep_freed_memory() noexcept {
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);
  ::mallopt(M_TRIM_THRESHOLD, kTrimBytes);
  // One heap for every thread: a build's helper threads are new each time, and with an
  // arena of their own they would find none of the blocks the last build freed.
  ::mallopt(M_ARENA_MAX, 1);
  keeping.store(true, std::memory_order_relaxed);
  Reuse& r = reuse();  // what the process freed before goes back: the kept mappings take over
  std::lock_guard lock(r.mutex);
  for (const Mapping& m : r.free) ::munmap(m.p, m.bytes);
  r.free.clear(), r.free_bytes = 0;
}

bool keeping_freed_memory() noexcept { return keeping.load(std::memory_order_relaxed); }

HugePageUse huge_page_use() noexcept {
  Reuse& r = reuse();
  std::lock_guard lock(r.mutex);
  return {r.live, r.free_bytes, r.most_live};
}

void prefault_heap(std::size_t bytes) noexcept {
  if (!keeping.load(std::memory_order_relaxed)) return;  // freed memory would go back at once
#ifdef SKETCH_SANITIZED
  return;  // the sanitizer's allocator keeps freed blocks in a quarantine, not in this heap
#endif
  constexpr std::size_t kBlock = std::size_t(4) << 20, kPage = 4096;
  // Well below the trim threshold: a free top of the heap beyond it goes back whole.
  bytes = std::min(bytes, std::size_t(kTrimBytes) / 4 * 3);
  std::vector<char*> blocks;
  blocks.reserve(bytes / kBlock + 1);
  for (std::size_t done = 0; done < bytes; done += kBlock) {
    auto* b = static_cast<char*>(std::malloc(kBlock));
    if (!b) break;
    for (std::size_t i = 0; i < kBlock; i += kPage) static_cast<volatile char*>(b)[i] = 0;
    blocks.push_back(b);
  }
  for (auto it = blocks.rbegin(); it != blocks.rend(); ++it) std::free(*it);
}

}  // namespace sketch
