// grow-trees benchmark (run by scripts/bench; not a test): internodes per
// second and time per tree for a mature tree in open ground and for a lot of
// 50 jointly grown plants (12 species) between two buildings.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <utility>
#include <vector>

#include "core/paths.h"
#include "growth/grow.h"
#include "growth/growth_params.h"
#include "growth/shape_stats.h"

using namespace gf::growth;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs f `runs` times; the best and the median wall time (a shared 2-core
// machine is noisy: the best is the machine's speed, the median its mood).
template <class F>
std::pair<double, double> best_and_median(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  return {t.front(), t[t.size() / 2]};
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
    Skeleton big;
    const auto [s, median] = best_and_median(5, [&] { big = grow_plant(p, g, {}); });
    std::printf(
        "mature tree   Tilia cordata, 80 years, open ground: %zu internodes kept, %zu made, %.3f s (median of 5 "
        "runs %.3f s), %.0f internodes/s, height %.1f m\n",
        big.size() - 1, big.internodes_created, s, median, big.internodes_created / s, shape_stats(big).height);
  }
  {
    // The same tree at a finer grain (internodes of 0.25 m instead of 0.4 m,
    // four times the markers): a crown of many more internodes.
    GrowthParams g = growth_params_for(cat, "tilia_cordata");
    g.internode_length = 0.25;
    g.marker_density *= 4.0;
    const GrowthPlant p{"fine", "tilia_cordata", {0, 0}, 80.0, 1.0, 81};
    Skeleton big;
    const auto [s, median] = best_and_median(5, [&] { big = grow_plant(p, g, {}); });
    std::printf(
        "fine tree     Tilia cordata, 80 years, 0.25 m internodes: %zu internodes kept, %zu made, %.3f s "
        "(median %.3f s), %.0f internodes/s, height %.1f m\n",
        big.size() - 1, big.internodes_created, s, median, big.internodes_created / s, shape_stats(big).height);
  }
  {
    std::vector<GrowthPlant> plants;
    std::vector<GrowthParams> params;
    for (int i = 0; i < 50; ++i) {
      const auto& sp = cat.species[static_cast<std::size_t>(i) % cat.species.size()];
      plants.push_back({"p" + std::to_string(i),
                        sp.id,
                        {(i % 10) * 7.0, (i / 10) * 7.0},
                        sp.tree ? 30.0 + i % 20 : 10.0,
                        i % 3 ? 1.0 : 0.8,
                        static_cast<std::uint64_t>(100 + i)});
      params.push_back(growth_params_for(sp));
    }
    const std::vector<GrowthObstacle> buildings{{rect(-12, -12, -4, 30), 15.0}, {rect(20, 37, 45, 45), 24.0}};
    std::vector<Skeleton> lot;
    const auto [s, median] = best_and_median(5, [&] { lot = grow_lot(plants, buildings, params, {}); });
    std::size_t made = 0;
    for (const Skeleton& k : lot) made += k.internodes_created;
    std::printf(
        "lot           50 plants, 2 buildings, grown jointly: %zu internodes, %.3f s (median of 5 runs %.3f s), "
        "%.0f internodes/s, %.3f s per plant\n",
        made, s, median, made / s, s / 50.0);
  }
  return 0;
}
