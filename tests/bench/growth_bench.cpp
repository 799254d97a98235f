// grow-trees benchmark (run by scripts/bench; not a test): internodes per
// second and time per tree for a mature tree in open ground and for a lot of
// 50 jointly grown plants (12 species) between two buildings.
#include <chrono>
#include <cstdio>

#include "core/paths.h"
#include "growth/grow.h"
#include "growth/growth_params.h"
#include "growth/shape_stats.h"

using namespace gf::growth;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

gf::geo::Polygon rect(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

}  // namespace

int main() {
  const gf::ppm::SpeciesCatalogue cat = gf::ppm::load_species(gf::config_file("species.json"));
  {
    const GrowthParams g = growth_params_for(cat, "tilia_cordata");
    const GrowthPlant p{"mature", "tilia_cordata", {0, 0}, 80.0, 1.0, 81};
    const auto t0 = std::chrono::steady_clock::now();
    const Skeleton big = grow_plant(p, g, {});
    const double s = seconds_since(t0);
    std::printf("mature tree   Tilia cordata, 80 years, open ground: %zu internodes kept, %zu made, %.3f s, "
                "%.0f internodes/s, height %.1f m\n",
                big.size() - 1, big.internodes_created, s, big.internodes_created / s, shape_stats(big).height);
  }
  {
    std::vector<GrowthPlant> plants;
    std::vector<GrowthParams> params;
    for (int i = 0; i < 50; ++i) {
      const auto& sp = cat.species[static_cast<std::size_t>(i) % cat.species.size()];
      plants.push_back({"p" + std::to_string(i), sp.id, {(i % 10) * 7.0, (i / 10) * 7.0},
                        sp.tree ? 30.0 + i % 20 : 10.0, i % 3 ? 1.0 : 0.8, static_cast<std::uint64_t>(100 + i)});
      params.push_back(growth_params_for(sp));
    }
    const std::vector<GrowthObstacle> buildings{{rect(-12, -12, -4, 30), 15.0}, {rect(20, 37, 45, 45), 24.0}};
    const auto t0 = std::chrono::steady_clock::now();
    const auto lot = grow_lot(plants, buildings, params, {});
    const double s = seconds_since(t0);
    std::size_t made = 0;
    for (const Skeleton& k : lot) made += k.internodes_created;
    std::printf("lot           50 plants, 2 buildings, grown jointly: %zu internodes, %.3f s, %.0f internodes/s, "
                "%.3f s per plant\n",
                made, s, made / s, s / 50.0);
  }
  return 0;
}
