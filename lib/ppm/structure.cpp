#include "ppm/structure.h"

#include <algorithm>
#include <cmath>

namespace gf::ppm {

std::vector<PlantTraits> assign_structure(std::size_t count, const Params& params, const std::vector<int>& allowed_in,
                                          const SpeciesCatalogue& catalogue, Rng& rng) {
  std::vector<int> allowed = allowed_in;
  if (allowed.empty())
    for (std::size_t i = 0; i < catalogue.species.size(); ++i) allowed.push_back(static_cast<int>(i));
  for (std::size_t n = allowed.size(); n > 1; --n) std::swap(allowed[n - 1], allowed[rng.below(n)]);

  const std::size_t lambda = static_cast<std::size_t>(std::max(1L, std::lround(params[Param::lambda])));
  std::vector<int> pool[2];  // [0] shrubs, [1] trees
  for (std::size_t k = 0; k < std::min(lambda, allowed.size()); ++k)
    pool[catalogue.species[allowed[k]].tree ? 1 : 0].push_back(allowed[k]);
  for (int kind = 0; kind < 2; ++kind)
    if (pool[kind].empty())
      for (int s : allowed)
        if ((catalogue.species[s].tree ? 1 : 0) == kind) {
          pool[kind].push_back(s);
          break;
        }

  const double rho = params[Param::rho], theta = params[Param::theta];
  const double alpha = params[Param::alpha], gamma = params[Param::gamma];
  std::vector<PlantTraits> out(count);
  for (PlantTraits& t : out) {
    int kind = rng.chance(rho) ? 1 : 0;
    if (pool[kind].empty()) kind = 1 - kind;
    const std::vector<int>& kp = pool[kind];
    const bool dominant = rng.chance(theta);
    const std::size_t pick = rng.below(kp.size());
    t.species = dominant ? kp.front() : kp[pick];
    t.tree = catalogue.species[t.species].tree;
    t.age = std::round(alpha * (0.5 + 0.5 * rng.uniform()) * 10.0) / 10.0;
    const Species& s = catalogue.species[t.species];
    t.pruning = gamma;
    t.height = s.height_at(t.age) * gamma;
    t.crown_radius = s.crown_radius_at(t.age) * gamma;
  }
  return out;
}

}  // namespace gf::ppm
