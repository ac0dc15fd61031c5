// The programs' global operator new (huge_pages_new.cpp), linked into this test as into
// the programs: a block made before the process starts keeping its freed memory and
// deleted after (the threshold between glibc and the huge-page mappings changes then)
// goes back the way it was made, and a one-shot process's blocks of 2 MiB and more are
// huge pages: writing 8 MiB costs a handful of first-touch faults, not 2 048.
#include <gtest/gtest.h>

#include <sys/resource.h>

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
