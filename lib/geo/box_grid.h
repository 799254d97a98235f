// Which boxes overlap which: a uniform grid of 100 m cells over the items'
// boxes, for the neighbour queries of city-sized inputs (buildings near
// lots, lots near lots).
#pragma once

#include <cstdint>
#include <vector>

#include "geo/polygon.h"

namespace gf::geo {

// For every query box, the indices of the item boxes that overlap it,
// sorted. An item wider than 64 x 64 cells goes to a list every query tests
// directly, and a query wider than the grid tests every item, so that no box
// of hostile size makes the work grow with its area. Empty and non-finite
// boxes overlap nothing.
std::vector<std::vector<std::uint32_t>> overlapping_boxes(const std::vector<Box>& queries,
                                                          const std::vector<Box>& items, double cell = 100.0);

}  // namespace gf::geo
