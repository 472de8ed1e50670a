#pragma once
// The work items of a batch (batch.cpp, vehicle_batch.cpp; core-private): lanes grouped by
// what must be equal inside one SIMD pack (the observer orders, the vehicle's drive), each
// group cut into packs of kBatchLanes lanes. A remainder of fewer than kMinPackFill lanes, or
// every lane with force_scalar, runs as scalar rollouts: a pack costs about as much as a few
// scalar rollouts (the benchmark).

#include <algorithm>
#include <map>
#include <vector>

#include "dobtc/batch.hpp"

namespace dobtc::internal {

constexpr int kMinPackFill = 3;

/// groups: key -> the lane indices of that group, in order. Returns the items in group order,
/// each a list of lane indices (one index: a scalar rollout).
template <typename Key>
std::vector<std::vector<int>> WorkItems(const std::map<Key, std::vector<int>>& groups,
                                        bool force_scalar) {
  std::vector<std::vector<int>> items;
  for (const auto& [key, members] : groups) {
    (void)key;
    std::size_t pos = 0;
    while (pos < members.size()) {
      const std::size_t n = std::min<std::size_t>(kBatchLanes, members.size() - pos);
      if (force_scalar || static_cast<int>(n) < kMinPackFill) {
        for (std::size_t i = pos; i < pos + n; ++i) items.push_back({members[i]});
      } else {
        items.emplace_back(members.begin() + static_cast<long>(pos),
                           members.begin() + static_cast<long>(pos + n));
      }
      pos += n;
    }
  }
  return items;
}

/// One simpson-window ring of `entries` values per thread, allocated here, before the
/// parallel region that uses them (an exception inside one would end the process).
template <typename T>
std::vector<std::vector<T>> PerThreadRings(int threads, std::size_t entries) {
  return std::vector<std::vector<T>>(static_cast<std::size_t>(threads),
                                     std::vector<T>(entries));
}

}  // namespace dobtc::internal
