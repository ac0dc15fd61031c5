#include "sketch/budget.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "sketch/model_errors.hpp"

namespace sketch {

namespace {

std::size_t available_bytes() {
  std::FILE* f = std::fopen("/proc/meminfo", "r");
  if (!f) return 0;
  char line[256];
  unsigned long long kb = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) break;
  std::fclose(f);
  return static_cast<std::size_t>(kb) * 1024;
}

// "1.2 GB", "340 MB": what a user reads.
std::string bytes(double b) {
  if (b >= 1e15) return fmt::format("{:.1e} bytes", b);
  if (b >= 1e12) return fmt::format("{:.1f} TB", b / 1e12);
  if (b >= 1e9) return fmt::format("{:.1f} GB", b / 1e9);
  return fmt::format("{:.0f} MB", b / 1e6);
}

std::string count(double n) {
  if (n >= 1e12) return fmt::format("{:.1e}", n);
  if (n >= 1e9) return fmt::format("{:.1f} G", n / 1e9);
  if (n >= 1e6) return fmt::format("{:.1f} M", n / 1e6);
  return fmt::format("{:.0f} k", n / 1e3);
}

double nodes(double width, double height, double sls, double tec) {
  return (std::ceil(width / sls) + 3) * (std::ceil(height / tec) + 3);
}

}  // namespace

std::size_t memory_budget(std::size_t configured) {
  if (configured) return configured;
  // /proc/meminfo is read at most once a second (about 10 µs a read): every build asks
  // twice (its canvas, its grid), and the viewer's live previews build at frame rate.
  static std::atomic<std::int64_t> read_at{0};  // steady-clock ms, 0: never read
  static std::atomic<std::size_t> avail{0};
  const std::int64_t now = std::chrono::duration_cast<std::chrono::milliseconds>(
                               std::chrono::steady_clock::now().time_since_epoch()).count();
  if (const std::int64_t last = read_at.load(std::memory_order_relaxed); last == 0 || now - last >= 1000) {
    avail.store(available_bytes(), std::memory_order_relaxed);
    read_at.store(now, std::memory_order_relaxed);
  }
  const std::size_t a = avail.load(std::memory_order_relaxed);
  return a ? a / 5 * 4 : std::numeric_limits<std::size_t>::max();
}

double finest_sls(double width, double height, std::size_t budget) {
  // Nodes ≈ (w/s)(h/s) for the spacing s that fits: s = sqrt(w·h·B / budget), then up to
  // the next 0.01 px until the exact count (with its border nodes) fits.
  const double cells = static_cast<double>(budget) / kBytesPerGridNode;
  double s = std::max(0.01, std::ceil(std::sqrt(std::max(width, 1.0) * std::max(height, 1.0) / cells) * 100) / 100);
  while (nodes(width, height, s, s) * kBytesPerGridNode > static_cast<double>(budget) && s < 1e6) s += 0.01;
  return s;
}

namespace {

std::string budget_name(std::size_t configured) {
  return configured ? "the memory budget asked for" : "80 % of the memory available";
}

}  // namespace

void check_grid_budget(double width, double height, double sls, double tec, std::size_t configured) {
  const std::size_t budget = memory_budget(configured);
  const double n = nodes(width, height, sls, tec), need = n * kBytesPerGridNode;
  if (need <= static_cast<double>(budget)) return;
  throw ModelError(fmt::format(
      "SLS {:g} px (TEC {:g}) over this drawing ({:.0f} × {:.0f} px) is a grid of {} nodes needing about {}, more than "
      "{} ({}): SLS {:.2f} px is the finest that fits",
      sls, tec, width, height, count(n), bytes(need), budget_name(configured), bytes(static_cast<double>(budget)),
      finest_sls(width, height, budget)));
}

void check_canvas_budget(const CanvasSize& canvas, std::size_t configured) {
  const std::size_t budget = memory_budget(configured);
  const double px = double(canvas.width) * double(canvas.height), need = px * kBytesPerCanvasPixel;
  if (need <= static_cast<double>(budget)) return;
  const double scale = std::sqrt(static_cast<double>(budget) / need);
  throw ModelError(fmt::format("a canvas of {} × {} px needs about {} for its images, more than {} ({}): {} × {} px fits",
                               canvas.width, canvas.height, bytes(need), budget_name(configured),
                               bytes(static_cast<double>(budget)), static_cast<int>(canvas.width * scale),
                               static_cast<int>(canvas.height * scale)));
}

}  // namespace sketch
