// The programs' global operator new (huge_pages_new.cpp), linked into this test as into
// the programs: a block made before the process starts keeping its freed memory and
// deleted after (the threshold between glibc and the huge-page mappings changes then)
// goes back the way it was made, and a one-shot process's blocks of 2 MiB and more are
// huge pages: writing 8 MiB costs a handful of first-touch faults, not 2 048 — and the
// mappings it frees serve its next buffers.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <string>

#include "sketch/huge_pages.hpp"

namespace {

long minor_faults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

// Whether the kernel hands out transparent huge pages to a region that asks for them.
bool huge_pages_on_request() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return s.find("[always]") != std::string::npos || s.find("[madvise]") != std::string::npos;
}

}  // namespace

// Runs first (gtest keeps the order of the file): the process does not keep freed memory yet.
TEST(HugePagesNew, AOneShotProcessMapsLargeBlocksAsHugePages) {
  ASSERT_FALSE(sketch::keeping_freed_memory());
  if (!huge_pages_on_request()) GTEST_SKIP() << "transparent huge pages are off on this kernel";
  constexpr std::size_t kBytes = std::size_t(8) << 20;
  // Written page by page: 2 048 faults in 4 KiB pages, 4 or 5 in huge ones.
  auto* fresh = static_cast<char*>(::operator new(kBytes));
  const long start = minor_faults();
  for (std::size_t i = 0; i < kBytes; i += 4096) static_cast<volatile char*>(fresh)[i] = 1;
  const long taken = minor_faults() - start;
  ::operator delete(fresh);
  EXPECT_LT(taken, long(kBytes / 4096 / 8)) << "first-touch faults writing an 8 MiB block";
}

// A one-shot process hands what its stages free to the next buffers: a freed mapping is
// cut for a shorter one (its pages already written: no first-touch faults), what is left
// serves the next, and pieces freed beside each other join again for a longer one. What
// is kept never makes the process hold more than the most it had in use: a buffer longer
// than anything kept is a fresh mapping, and the kept ones go back first.
TEST(HugePagesNew, AOneShotProcessHandsFreedMappingsToItsNextBuffers) {
  ASSERT_FALSE(sketch::keeping_freed_memory());
  constexpr std::size_t MiB = std::size_t(1) << 20;
  auto held = [] {
    const sketch::HugePageUse u = sketch::huge_page_use();
    return u.in_use + u.kept <= u.most_in_use;
  };
  const sketch::HugePageUse start = sketch::huge_page_use();
  auto* a = static_cast<char*>(sketch::huge_page_allocate(12 * MiB));
  std::memset(a, 1, 12 * MiB);
  EXPECT_EQ(sketch::huge_page_use().in_use, start.in_use + 12 * MiB);
  EXPECT_TRUE(held());  // (the 8 MiB the test before freed went back if they would exceed it)
  sketch::huge_page_deallocate(a, 12 * MiB);
  EXPECT_GE(sketch::huge_page_use().kept, 12 * MiB);
  EXPECT_TRUE(held());

  auto* b = static_cast<char*>(sketch::huge_page_allocate(8 * MiB - 100));  // 8 MiB of it
  ASSERT_EQ(b, a) << "the freed mapping is handed out again";
  const long before = minor_faults();
  for (std::size_t i = 0; i < 8 * MiB - 100; i += 4096) static_cast<volatile char*>(b)[i] = 2;
  EXPECT_LT(minor_faults() - before, 8) << "its pages were written before: no first-touch faults";
  auto* c = static_cast<char*>(sketch::huge_page_allocate(4 * MiB));
  EXPECT_EQ(c, a + 8 * MiB) << "the rest of it serves the next";
  EXPECT_EQ(c[0], 1);
  sketch::huge_page_deallocate(c, 4 * MiB);
  sketch::huge_page_deallocate(b, 8 * MiB - 100);
  auto* d = static_cast<char*>(sketch::huge_page_allocate(12 * MiB));
  EXPECT_EQ(d, a) << "the two pieces joined again";
  sketch::huge_page_deallocate(d, 12 * MiB);

  // Longer than all that is kept: a fresh mapping, and the 12 MiB kept go back, so the
  // process holds 14 MiB, not 26.
  const sketch::HugePageUse now = sketch::huge_page_use();
  ASSERT_GE(now.kept, 12 * MiB);
  auto* e = static_cast<char*>(sketch::huge_page_allocate(14 * MiB));
  std::memset(e, 3, 14 * MiB);
  const sketch::HugePageUse fresh = sketch::huge_page_use();
  EXPECT_EQ(fresh.in_use, now.in_use + 14 * MiB);
  EXPECT_LE(fresh.in_use + fresh.kept, std::max(now.most_in_use, fresh.in_use));
  EXPECT_LT(fresh.kept, now.kept) << "what was kept went back";
  sketch::huge_page_deallocate(e, 14 * MiB);
  EXPECT_TRUE(held());
}

TEST(HugePagesNew, BlocksMadeBeforeKeepingAreFreedAfterIt) {
  constexpr std::size_t kBig = std::size_t(4) << 20;  // huge pages before, glibc's after
  auto* before = new unsigned char[kBig];
  std::memset(before, 7, kBig);
  auto* small_before = new unsigned char[1000];
  sketch::keep_freed_memory();
  ASSERT_TRUE(sketch::keeping_freed_memory());
  auto* after = new unsigned char[kBig];
  std::memset(after, 9, kBig);
  EXPECT_EQ(before[kBig - 1], 7);
  delete[] before;  // a huge-page mapping: unmapped (or kept) whole, never free()d
  delete[] small_before;
  EXPECT_EQ(after[kBig - 1], 9);
  delete[] after;
  // And again, so the kept mapping is handed out and given back once more.
  auto* again = new unsigned char[kBig];
  std::memset(again, 3, kBig);
  EXPECT_EQ(again[0], 3);
  delete[] again;
}
