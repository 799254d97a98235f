#include "coverage/street_stats.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>

#include "io/geojson.h"

namespace gf::coverage {

using geo::Vec2;

namespace {

struct Segment {
  Vec2 a, b;
  std::size_t street;
  double start;  // arc length of `a` along its street
};

}  // namespace

StreetTreeStats street_tree_stats(const std::vector<StreetLine>& streets, const std::vector<Vec2>& points,
                                  const StreetStatsOptions& o) {
  StreetTreeStats out;
  std::vector<Segment> segments;
  for (std::size_t s = 0; s < streets.size(); ++s) {
    double along = 0.0;
    for (std::size_t i = 0; i + 1 < streets[s].line.size(); ++i) {
      const Vec2 a = streets[s].line[i], b = streets[s].line[i + 1];
      const double l = geo::distance(a, b);
      if (l <= 0.0) continue;
      segments.push_back({a, b, s, along});
      along += l;
    }
    out.street_length += along;
  }
  // Segments by grid cell, for the nearest street of each point.
  double reach = 0.0;
  for (const StreetLine& s : streets) reach = std::max(reach, s.kerb + o.verge + o.margin);
  const double cell = std::max(10.0, reach);
  auto key = [&](double x, double y) {
    return (static_cast<long long>(std::floor(x / cell)) << 32) ^
           (static_cast<long long>(std::floor(y / cell)) & 0xffffffffLL);
  };
  std::unordered_map<long long, std::vector<std::uint32_t>> grid;
  for (std::uint32_t k = 0; k < segments.size(); ++k) {
    const Segment& g = segments[k];
    const double len = geo::distance(g.a, g.b);
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * cell))));
    std::vector<long long> keys;
    for (int i = 0; i <= steps; ++i) {
      const Vec2 p = g.a + (g.b - g.a) * (static_cast<double>(i) / steps);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) keys.push_back(key(p.x + dx * cell, p.y + dy * cell));
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (long long c : keys) grid[c].push_back(k);
  }
  // Each street tree's position along its street's side.
  std::map<std::pair<std::size_t, int>, std::vector<double>> sides;
  for (const Vec2 p : points) {
    const auto it = grid.find(key(p.x, p.y));
    if (it == grid.end()) continue;
    double best = 1e300;
    const Segment* nearest = nullptr;
    for (std::uint32_t k : it->second) {
      const double d = geo::distance_to_segment(p, segments[k].a, segments[k].b);
      if (d < best) {  // ties: the first segment (cells list segments in order)
        best = d;
        nearest = &segments[k];
      }
    }
    if (!nearest) continue;
    const double kerb = streets[nearest->street].kerb;
    if (best < kerb - o.margin || best > kerb + o.verge + o.margin) continue;
    const Vec2 ab = nearest->b - nearest->a;
    const double t = std::clamp(geo::dot(p - nearest->a, ab) / geo::dot(ab, ab), 0.0, 1.0);
    const int side = geo::cross(ab, p - nearest->a) >= 0 ? 1 : -1;
    sides[{nearest->street, side}].push_back(nearest->start + t * geo::length(ab));
    ++out.trees;
  }
  std::vector<double> gaps;
  for (auto& [side, s] : sides) {
    std::sort(s.begin(), s.end());
    for (std::size_t i = 1; i < s.size(); ++i)
      if (s[i] - s[i - 1] <= o.max_gap) gaps.push_back(s[i] - s[i - 1]);
  }
  if (out.street_length > 0) out.per_100m = 100.0 * static_cast<double>(out.trees) / out.street_length;
  out.gaps = gaps.size();
  if (!gaps.empty()) {
    std::sort(gaps.begin(), gaps.end());
    const std::size_t n = gaps.size();
    out.spacing_median = n % 2 ? gaps[n / 2] : 0.5 * (gaps[n / 2 - 1] + gaps[n / 2]);
    double sum = 0.0;
    for (double g : gaps) sum += g;
    out.spacing_mean = sum / static_cast<double>(n);
  }
  return out;
}

nlohmann::json to_json(const StreetTreeStats& s) {
  return {{"street_length_m", io::round_to(s.street_length, 1)},
          {"trees", s.trees},
          {"per_100m", io::round_to(s.per_100m, 3)},
          {"gaps", s.gaps},
          {"spacing_median_m", io::round_to(s.spacing_median, 3)},
          {"spacing_mean_m", io::round_to(s.spacing_mean, 3)}};
}

}  // namespace gf::coverage
