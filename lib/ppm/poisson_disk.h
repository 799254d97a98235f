// Variable-radii Poisson-disk sampling (Mitchell et al. 2012, as used in
// thesis 5.4.3): each sample y draws a radius r(y) ~ N(mu, sigma) and is
// accepted only if |y - x| >= r(x) + r(y) for every accepted x.
//
// Implementation: Bridson-style advancing front (for an active sample x, a
// candidate radius r(y) is drawn and tried at distance just over
// r(x) + r(y) in directions stepped by the golden angle) started from darts
// thrown cell by cell over the free space in a random order, so every
// connected piece of the free space is reached and the result is close to
// maximal.
#pragma once

#include "core/rng.h"
#include "ppm/free_space.h"
#include "ppm/plant_index.h"

namespace gf::ppm {

// N(mu, sigma) truncated to [lo, hi] by redrawing (at most a few times, then
// clamping); lo = max(0.1 m, 0.2 mu, mu - 3 sigma), hi = mu + 3 sigma.
struct RadiusDistribution {
  double mu = 1.0, sigma = 0.0, lo = 1.0, hi = 1.0;
  static RadiusDistribution of(double mu, double sigma);
  double draw(Rng& rng) const;
};

struct PoissonOptions {
  int attempts = 24;       // candidates around an active sample before it retires
  int darts_per_cell = 1;  // seeding darts per grid cell of the free space
  double annulus = 0.15;   // candidates at distance (r(x) + r(y)) * (1 + annulus * u)
};

// Adds samples of `layer` to `index` and returns how many were added.
std::size_t poisson_disk_variable_radii(const FreeSpace& space, PlantIndex& index, const RadiusDistribution& radius,
                                        int layer, Rng& rng, const PoissonOptions& options = {});

}  // namespace gf::ppm
