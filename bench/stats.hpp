// What the benchmarks report of a set of timings.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace sketch::bench {

// The p-quantile (0 ≤ p ≤ 1) by nearest rank; 0 for no values.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size() - 1) + 0.5))];
}

}  // namespace sketch::bench
