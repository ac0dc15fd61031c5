// Items 0 … n − 1 grouped by key, each key's in order (a counting sort): key k's items are
// ids[start[k]] … ids[start[k + 1] − 1]. keys_of(i, key) calls key(k) for each key of i.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sketch {

template <class KeysOf>
void group_by(std::size_t items, std::size_t keys, KeysOf keys_of, std::vector<std::uint32_t>& start,
              std::vector<std::uint32_t>& ids) {
  start.assign(keys + 1, 0);
  for (std::size_t i = 0; i < items; ++i) keys_of(i, [&](std::size_t k) { ++start[k + 1]; });
  for (std::size_t k = 0; k < keys; ++k) start[k + 1] += start[k];
  ids.resize(start[keys]);
  std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < items; ++i) keys_of(i, [&](std::size_t k) { ids[next[k]++] = static_cast<std::uint32_t>(i); });
}

}  // namespace sketch
