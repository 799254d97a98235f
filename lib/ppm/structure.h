// Structural parameters (thesis 5.4.4): which species, tree or shrub, how
// old, how pruned. For a lot's layer with parameters rho, theta, lambda,
// alpha, gamma:
//   - the lot's species pool is lambda species drawn from the allowed ones;
//   - each plant is a tree with probability rho, else a shrub;
//   - with probability theta it takes the pool's dominant species of its kind
//     (the first one drawn), else a uniformly chosen species of its kind;
//   - its age is uniform in [alpha / 2, alpha] years (0.1-year steps);
//   - height and crown radius are the species' sizes at that age, scaled by
//     the pruning factor gamma (the crown after pruning).
// A kind missing from the pool takes the first allowed species of that kind;
// when the catalogue has none of that kind, the plant takes the other kind.
#pragma once

#include <vector>

#include "core/rng.h"
#include "ppm/params.h"
#include "ppm/species.h"

namespace gf::ppm {

struct PlantTraits {
  int species = 0;  // index into the catalogue
  bool tree = true;
  double age = 0.0;
  double height = 0.0;
  double crown_radius = 0.0;
  double pruning = 1.0;
};

// `allowed` are catalogue indices (all of them when empty).
std::vector<PlantTraits> assign_structure(std::size_t count, const Params& params, const std::vector<int>& allowed,
                                          const SpeciesCatalogue& catalogue, Rng& rng);

}  // namespace gf::ppm
