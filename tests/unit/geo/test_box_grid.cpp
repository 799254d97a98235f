// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of geo/box_grid: overlapping_boxes against the all-pairs test,
// with boxes of every size (tiny, city-wide, empty, infinite).
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "geo/box_grid.h"

namespace {

using gf::geo::Box;

TEST(BoxGrid, MatchesAllPairs) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Box> items, queries;
  auto random_box = [&](double size) {
    const double x = -3000 + 6000 * u(rng), y = -3000 + 6000 * u(rng);
    return Box{{x, y}, {x + size * u(rng), y + size * u(rng)}};
  };
  for (int i = 0; i < 2000; ++i) items.push_back(random_box(i % 100 == 0 ? 20000.0 : 80.0));
  for (int i = 0; i < 500; ++i) queries.push_back(random_box(i % 50 == 0 ? 9000.0 : 300.0));
  items.push_back(Box{});  // empty
  const double inf = std::numeric_limits<double>::infinity();
  queries.push_back(Box{});
  queries.push_back(Box{{-inf, -inf}, {inf, inf}});
  const auto hits = gf::geo::overlapping_boxes(queries, items);
  ASSERT_EQ(hits.size(), queries.size());
  std::size_t total = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    std::vector<std::uint32_t> want;
    for (std::uint32_t b = 0; b < items.size(); ++b)
      if (!items[b].empty() && items[b].overlaps(queries[q])) want.push_back(b);
    ASSERT_EQ(hits[q], want) << "query " << q;
    total += want.size();
  }
  EXPECT_TRUE(hits[queries.size() - 2].empty());
  EXPECT_EQ(hits.back().size(), items.size() - 1);  // everything but the empty box
  EXPECT_GT(total, queries.size());                 // the test means something
}

}  // namespace
