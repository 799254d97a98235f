#include "ppm/poisson_disk.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gf::ppm {

RadiusDistribution RadiusDistribution::of(double mu, double sigma) {
  RadiusDistribution d;
  d.mu = mu;
  d.sigma = std::max(0.0, sigma);
  d.lo = std::max({0.1, 0.2 * mu, mu - 3.0 * d.sigma});
  d.hi = std::max(d.lo, mu + 3.0 * d.sigma);
  return d;
}

double RadiusDistribution::draw(Rng& rng) const {
  if (sigma <= 0.0) return std::clamp(mu, lo, hi);
  for (int i = 0; i < 8; ++i) {
    const double r = rng.normal(mu, sigma);
    if (r >= lo && r <= hi) return r;
  }
  return std::clamp(mu, lo, hi);
}

std::size_t poisson_disk_variable_radii(const FreeSpace& space, PlantIndex& index, const RadiusDistribution& radius,
                                        int layer, Rng& rng, const PoissonOptions& options) {
  const std::size_t before = index.plants().size();
  std::vector<std::uint32_t> active;

  auto try_add = [&](geo::Vec2 p, double r) {
    if (!space.is_free(p) || index.conflicts(p, r)) return false;
    active.push_back(static_cast<std::uint32_t>(index.plants().size()));
    index.insert({p, r, layer});
    return true;
  };

  // The golden angle spreads any number of attempts evenly round the circle.
  const double step_cos = std::cos(2.399963229728653), step_sin = std::sin(2.399963229728653);
  auto advance_front = [&] {
    while (!active.empty()) {
      const std::size_t slot = rng.below(active.size());
      const PlacedPlant x = index.plants()[active[slot]];
      // One radius for the candidate sample, tried in `attempts` directions
      // stepping round the circle from a random start (no trigonometry per
      // candidate, and no bias toward small radii from redrawing them).
      const double r = radius.draw(rng);
      const double a = 6.283185307179586 * rng.uniform();
      geo::Vec2 dir{std::cos(a), std::sin(a)};
      bool found = false;
      for (int k = 0; k < options.attempts && !found; ++k) {
        const double d = (x.radius + r) * (1.0 + options.annulus * rng.uniform());
        found = try_add({x.position.x + d * dir.x, x.position.y + d * dir.y}, r);
        dir = {dir.x * step_cos - dir.y * step_sin, dir.x * step_sin + dir.y * step_cos};
      }
      if (!found) {
        active[slot] = active.back();
        active.pop_back();
      }
    }
  };

  // Seed cell by cell in a random order so that separate pieces of the free
  // space (a lot cut in two by a building) all get plants.
  std::vector<std::uint32_t> cells;
  for (int j = 0; j < space.rows(); ++j)
    for (int i = 0; i < space.columns(); ++i)
      if (space.cell_may_be_free(i, j)) cells.push_back(static_cast<std::uint32_t>(j) * space.columns() + i);
  for (std::size_t n = cells.size(); n > 1; --n) std::swap(cells[n - 1], cells[rng.below(n)]);

  const double cell = space.cell_size();
  for (std::uint32_t c : cells) {
    const geo::Vec2 o = space.cell_origin(static_cast<int>(c % space.columns()), static_cast<int>(c / space.columns()));
    for (int k = 0; k < options.darts_per_cell; ++k) {
      const geo::Vec2 p{o.x + cell * rng.uniform(), o.y + cell * rng.uniform()};
      if (try_add(p, radius.draw(rng))) advance_front();
    }
  }
  return index.plants().size() - before;
}

}  // namespace gf::ppm
