#include "geo/box_grid.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace gf::geo {

std::vector<std::vector<std::uint32_t>> overlapping_boxes(const std::vector<Box>& queries,
                                                          const std::vector<Box>& items, double cell) {
  std::vector<std::vector<std::uint32_t>> out(queries.size());
  if (items.empty()) return out;
  constexpr double kMaxCells = 4096.0;
  auto key = [](long i, long j) { return (static_cast<std::uint64_t>(i) << 32) ^ static_cast<std::uint32_t>(j); };
  auto cells_of = [&](const Box& box) {
    return (std::floor(box.max.x / cell) - std::floor(box.min.x / cell) + 1.0) *
           (std::floor(box.max.y / cell) - std::floor(box.min.y / cell) + 1.0);
  };
  auto for_cells = [&](const Box& box, auto&& f) {
    for (long j = static_cast<long>(std::floor(box.min.y / cell)); j <= static_cast<long>(std::floor(box.max.y / cell));
         ++j)
      for (long i = static_cast<long>(std::floor(box.min.x / cell));
           i <= static_cast<long>(std::floor(box.max.x / cell)); ++i)
        f(key(i, j));
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  std::vector<std::uint32_t> wide;
  for (std::uint32_t b = 0; b < items.size(); ++b) {
    const Box& box = items[b];
    if (box.empty()) continue;
    if (!(cells_of(box) <= kMaxCells)) {
      wide.push_back(b);
      continue;
    }
    for_cells(box, [&](std::uint64_t k) { grid[k].push_back(b); });
  }
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Box& box = queries[q];
    if (box.empty()) continue;
    std::vector<std::uint32_t>& hits = out[q];
    if (!(cells_of(box) <= static_cast<double>(grid.size()))) {
      for (std::uint32_t b = 0; b < items.size(); ++b)
        if (!items[b].empty() && items[b].overlaps(box)) hits.push_back(b);
      continue;
    }
    for (std::uint32_t b : wide)
      if (items[b].overlaps(box)) hits.push_back(b);
    for_cells(box, [&](std::uint64_t k) {
      const auto it = grid.find(k);
      if (it == grid.end()) return;
      for (std::uint32_t b : it->second)
        if (items[b].overlaps(box)) hits.push_back(b);
    });
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
  }
  return out;
}

}  // namespace gf::geo
