// What this machine charges for memory the process has never touched: a 256 MB anonymous
// mapping written once, a byte a page — in 4 KiB pages, then advised as transparent huge
// pages (madvise(MADV_HUGEPAGE), as sketch/huge_pages.hpp does) — against writing the same
// mapping again. Not a Google Benchmark: a page is fresh only once, so each figure is one
// pass, all four in the same second. Run it twice: the second run's first mapping may
// take pages the first run just gave back, which a virtual machine's host may or may not
// have reclaimed in between (docs/performance.md, "A canvas's size").
#include <sys/mman.h>

#include <chrono>
#include <cstdio>
#include <cstring>

int main() {
  constexpr std::size_t kBytes = std::size_t(256) << 20, kPage = 4096;
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  for (const bool huge : {false, true}) {
    auto* p = static_cast<char*>(mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
    if (p == MAP_FAILED) {
      std::perror("mmap");
      return 1;
    }
    if (huge) madvise(p, kBytes, MADV_HUGEPAGE);
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < kBytes; i += kPage) static_cast<volatile char*>(p)[i] = 1;
    const auto t1 = Clock::now();
    std::memset(p, 2, kBytes);
    const auto t2 = Clock::now();
    std::printf("%-22s first touch %7.1f ms (%.2f ms/MB), written again %6.1f ms (%.3f ms/MB)\n",
                huge ? "transparent huge pages" : "4 KiB pages", ms(t0, t1), ms(t0, t1) / 256, ms(t1, t2),
                ms(t1, t2) / 256);
    munmap(p, kBytes);
  }
  return 0;
}
