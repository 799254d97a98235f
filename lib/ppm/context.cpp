#include "ppm/context.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace gf::ppm {

std::vector<Params> smooth_context(const std::vector<geo::Vec2>& centres, const std::vector<Params>& params,
                                   const std::vector<std::string>& ids) {
  const std::size_t n = params.size();
  std::vector<Params> out = params;
  double max_xi = 0.0;
  for (const Params& p : params) max_xi = std::max(max_xi, p[Param::xi]);
  if (n == 0 || max_xi <= 0.0) return out;

  // Lots in id order, bucketed by centre in cells of the largest radius.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  const double cell = max_xi;
  auto key = [&](long i, long j) { return (static_cast<std::uint64_t>(i) << 32) ^ static_cast<std::uint32_t>(j); };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  for (std::size_t k : order)
    grid[key(static_cast<long>(std::floor(centres[k].x / cell)), static_cast<long>(std::floor(centres[k].y / cell)))]
        .push_back(k);

  constexpr double deg = 3.14159265358979323846 / 180.0;
  for (std::size_t l = 0; l < n; ++l) {
    const double xi = params[l][Param::xi];
    if (xi <= 0.0) continue;
    const double s2 = 2.0 * (0.5 * xi) * (0.5 * xi);
    const long ci = static_cast<long>(std::floor(centres[l].x / cell)),
               cj = static_cast<long>(std::floor(centres[l].y / cell));
    std::vector<std::size_t> near;
    for (long j = cj - 1; j <= cj + 1; ++j)
      for (long i = ci - 1; i <= ci + 1; ++i) {
        const auto it = grid.find(key(i, j));
        if (it == grid.end()) continue;
        for (std::size_t k : it->second)
          if (geo::distance_squared(centres[k], centres[l]) <= xi * xi) near.push_back(k);
      }
    std::sort(near.begin(), near.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
    Params sum{};
    double total = 0.0, ex = 0.0, ey = 0.0;
    for (std::size_t k : near) {
      const double w = std::exp(-geo::distance_squared(centres[k], centres[l]) / s2);
      total += w;
      for (Param p : all_params()) sum[p] += w * params[k][p];
      ex += w * std::cos(2.0 * params[k][Param::eta] * deg);
      ey += w * std::sin(2.0 * params[k][Param::eta] * deg);
    }
    for (Param p : all_params()) out[l][p] = sum[p] / total;
    out[l][Param::xi] = xi;
    double eta = 0.5 * std::atan2(ey, ex) / deg;
    if (eta < 0.0) eta += 180.0;
    out[l][Param::eta] = (std::abs(ex) + std::abs(ey) < 1e-12) ? params[l][Param::eta] : std::min(eta, 180.0);
  }
  return out;
}

}  // namespace gf::ppm
