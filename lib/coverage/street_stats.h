// Street-tree statistics: how many trees stand along the streets per 100 m
// and how far apart along the road, for comparing placed street trees with
// surveyed ones (OSM natural=tree near roads).
//
// A point is a street tree of the nearest street when it stands between
// `margin` inside the kerb and `margin` beyond the verge (kerb + verge) of
// its centre line. Along each side of each street the trees are ordered by
// their position along the road; the gaps between neighbours up to `max_gap`
// are the spacings (a longer gap is a stretch without trees, not a spacing).
#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/polygon.h"

namespace gf::coverage {

struct StreetLine {
  std::vector<geo::Vec2> line;
  double kerb = 4.0;  // carriageway half width, m
};

struct StreetStatsOptions {
  double verge = 3.0;     // m beyond the kerb
  double margin = 1.5;    // m of slack on both sides of the band
  double max_gap = 30.0;  // m: longer gaps are not spacings
};

struct StreetTreeStats {
  double street_length = 0.0;  // m of centre line
  std::size_t trees = 0;
  double per_100m = 0.0;                            // trees per 100 m of street (both sides)
  std::size_t gaps = 0;                             // spacings counted
  double spacing_median = 0.0, spacing_mean = 0.0;  // m; 0 without gaps
};

StreetTreeStats street_tree_stats(const std::vector<StreetLine>& streets, const std::vector<geo::Vec2>& points,
                                  const StreetStatsOptions& options = {});

nlohmann::json to_json(const StreetTreeStats& s);

}  // namespace gf::coverage
