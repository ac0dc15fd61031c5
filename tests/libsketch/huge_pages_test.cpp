// Huge-page buffers (sketch/huge_pages.hpp): a long-running process keeps freed mappings
// and hands them out again, pages and all, so a rebuild pays no first-touch faults.
#include "sketch/huge_pages.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cstdlib>
#include <cstring>

using namespace sketch;

// A length no other buffer of this process is likely to have, so the kept mapping that
// fits best is this test's own.
TEST(HugePages, KeptMappingsAreReusedWholeAndUnmappedWhole) {
  keep_freed_memory();
  const std::size_t big = (std::size_t(40) << 20) + 1;  // 42 MiB mapped
  auto* a = static_cast<unsigned char*>(huge_page_allocate(big));
  std::memset(a, 1, big);
  huge_page_deallocate(a, big);

  auto* b = static_cast<unsigned char*>(huge_page_allocate(big));
  EXPECT_EQ(b, a) << "the freed mapping is handed out again";
  EXPECT_EQ(b[big - 1], 1) << "with its pages (not fresh zero pages)";
  huge_page_deallocate(b, big);

  const std::size_t shorter = std::size_t(37) << 20;  // 38 MiB: the 42 MiB one is the best fit
  auto* c = static_cast<unsigned char*>(huge_page_allocate(shorter));
  EXPECT_EQ(c, a) << "a shorter buffer takes the kept mapping";
  huge_page_deallocate(c, shorter);  // given back at its own length, 42 MiB

  auto* d = static_cast<unsigned char*>(huge_page_allocate(big));
  EXPECT_EQ(d, a) << "so a full-length buffer finds it again";
  std::memset(d, 2, big);  // all of it still mapped
  EXPECT_EQ(d[big - 1], 2);
  huge_page_deallocate(d, big);

  // Small blocks are ordinary allocations.
  void* small = huge_page_allocate(1000);
  ASSERT_NE(small, nullptr);
  huge_page_deallocate(small, 1000);
}

// After prefault_heap, a buffer of the heap that outgrows everything the process freed
// before takes pages already written: writing it all costs (almost) no first-touch page
// fault, where a fresh one costs one per 4 KiB page (4 096 here). The sanitizers' own
// allocator has no such heap: there prefault_heap does nothing.
TEST(HugePages, PrefaultedHeapTakesNewBuffersWithoutPageFaults) {
#ifdef SKETCH_SANITIZED
  GTEST_SKIP() << "the sanitizer's allocator";
#endif
  keep_freed_memory();
  auto faults = [] {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_minflt;
  };
  constexpr std::size_t kBuffer = std::size_t(16) << 20;  // below the heap's mapping threshold
  prefault_heap(std::size_t(64) << 20);
  auto* p = static_cast<char*>(std::malloc(kBuffer));
  ASSERT_NE(p, nullptr);
  const long before = faults();
  for (std::size_t i = 0; i < kBuffer; i += 4096) static_cast<volatile char*>(p)[i] = 1;  // (a memset before free is elided)
  const long taken = faults() - before;
  std::free(p);
  EXPECT_LT(taken, long(kBuffer / 4096 / 20)) << "page faults writing a 16 MiB buffer";
}
