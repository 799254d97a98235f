#include "coverage/synthetic.h"

#include <cmath>
#include <string>

#include <tbb/parallel_for.h>

#include "core/rng.h"
#include "coverage/lot_features.h"
#include "coverage/lot_raster.h"
#include "ppm/place.h"
#include "ppm/presets.h"
#include "ppm/species.h"
#include "ppm/strategies.h"

namespace gf::coverage {

using geo::Vec2;
using ppm::Param;
using ppm::Strategy;

namespace {

constexpr double kPi = 3.14159265358979323846;

// One zone is enough: every lot brings its own layer and full parameter set.
const ppm::Presets& synthetic_presets() {
  static const ppm::Presets presets = [] {
    ppm::Presets p;
    for (const char* zone : ppm::zone_names) p.zones[zone] = ppm::ZoneSettings{{ppm::Layer{}}, {}, {}, {}};
    return p;
  }();
  return presets;
}

// Structure does not reach the raster (sampling radii are rendered), so one species does.
const ppm::SpeciesCatalogue& synthetic_species() {
  static const ppm::SpeciesCatalogue catalogue = ppm::parse_species(
      nlohmann::json::parse(
          R"({"species": [{"id": "tree", "kind": "tree", "height_max": 20, "crown_radius_max": 5, "k": 0.05}]})"),
      "synthetic species");
  return catalogue;
}

geo::Ring turned(const std::vector<Vec2>& local, Vec2 centre, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  geo::Ring ring;
  for (const Vec2& p : local) ring.push_back({centre.x + c * p.x - s * p.y, centre.y + s * p.x + c * p.y});
  return ring;
}

}  // namespace

bool strategy_uses(Strategy strategy, std::size_t k) {
  if (k <= 2) return true;  // mu, sigma, tau
  if (k == 3) return strategy == Strategy::boundary;
  return strategy == Strategy::cluster;  // kappa, pi
}

SyntheticLot synthetic_lot(std::uint64_t seed, std::size_t index, const SyntheticOptions& options,
                           std::uint32_t attempt) {
  const std::uint64_t stream = derive_seed(seed, static_cast<std::uint64_t>(index));
  Rng rng(attempt == 0 ? stream : derive_seed(stream, static_cast<std::uint64_t>(attempt)));
  SyntheticLot out;

  // Shape in a local frame with the lower-left corner at the origin.
  const double a = rng.uniform(options.min_side, options.max_side), b = rng.uniform(options.min_side, options.max_side);
  const bool l_shape = rng.chance(0.4);
  std::vector<Vec2> local;
  double solid_a = a, solid_b = b;  // the part never cut away (where a building may stand)
  if (l_shape) {
    const double ca = a * rng.uniform(0.3, 0.7), cb = b * rng.uniform(0.3, 0.7);
    local = {{0, 0}, {a, 0}, {a, b - cb}, {a - ca, b - cb}, {a - ca, b}, {0, b}};
    solid_a = a - ca;
  } else {
    local = {{0, 0}, {a, 0}, {a, b}, {0, b}};
  }
  const double angle = rng.uniform(0.0, kPi);
  const Vec2 centre{1000.0 + rng.uniform(-50.0, 50.0), 1000.0 + rng.uniform(-50.0, 50.0)};
  for (Vec2& p : local) p = p - Vec2{a / 2, b / 2};

  ppm::Lot lot;
  lot.id = "synthetic-" + std::to_string(index);
  lot.where = lot.id;
  lot.zone = "other";
  lot.shape = {geo::Polygon{turned(local, centre, angle), {}}};

  if (rng.chance(0.5)) {
    // A building inside the solid part, 20-50 % of its sides, off the edges.
    const double bw = solid_a * rng.uniform(0.2, 0.5), bh = solid_b * rng.uniform(0.2, 0.5);
    const double x0 = rng.uniform(0.1 * solid_a, 0.9 * solid_a - bw),
                 y0 = rng.uniform(0.1 * solid_b, 0.9 * solid_b - bh);
    std::vector<Vec2> rect = {{x0, y0}, {x0 + bw, y0}, {x0 + bw, y0 + bh}, {x0, y0 + bh}};
    for (Vec2& p : rect) p = p - Vec2{a / 2, b / 2};
    ppm::Building building;
    building.id = lot.id + "-building";
    building.where = building.id;
    building.footprint = {geo::Polygon{turned(rect, centre, angle), {}}};
    building.box = geo::bounds(building.footprint);
    out.site.buildings.push_back(std::move(building));
  }

  out.strategy = static_cast<Strategy>(rng.below(ppm::strategy_count));
  ppm::Params& p = out.params;
  p[Param::mu] = rng.uniform(1.0, 6.0);
  p[Param::sigma] = rng.uniform(0.0, 1.0);
  p[Param::tau] = rng.uniform(0.2, 1.0);
  p[Param::beta] = rng.uniform(1.0, 5.0);
  p[Param::kappa] = rng.uniform(4.0, 20.0);
  p[Param::pi] = static_cast<double>(1 + rng.below(5));
  p[Param::omega] = rng.uniform(5.0, 25.0);
  p[Param::psi] = rng.uniform(0.0, 0.5);
  p[Param::eta] = rng.uniform(0.0, 180.0);
  p[Param::delta] = rng.uniform(2.0, 10.0);
  p[Param::xi] = 0.0;
  p[Param::alpha] = 30.0;
  p[Param::rho] = 1.0;
  p[Param::theta] = 1.0;
  p[Param::gamma] = 1.0;
  p[Param::lambda] = 1.0;

  lot.layers = std::vector<ppm::Layer>{ppm::Layer{out.strategy, {}}};
  for (Param q : ppm::all_params()) lot.patch[q] = p[q];
  lot.area = geo::area(lot.shape);
  lot.box = geo::bounds(lot.shape);
  lot.centre = geo::centroid(lot.shape);
  out.site.lots.push_back(std::move(lot));
  return out;
}

SyntheticPair synthetic_pair(std::uint64_t seed, std::size_t index, const SyntheticOptions& options) {
  ppm::PlacementOptions placement;
  placement.seed = derive_seed(seed, "placement");
  placement.context = false;
  Progress quiet;
  SyntheticLot s;
  std::vector<std::vector<ppm::Plant>> plants;
  for (std::uint32_t attempt = 0;; ++attempt) {
    s = synthetic_lot(seed, index, options, attempt);
    const std::vector<ppm::LotPlan> plans = ppm::plan_lots(s.site, synthetic_presets(), synthetic_species(), placement);
    plants = ppm::place_plants(s.site, plans, synthetic_species(), placement, quiet);
    if (plants[0].size() >= options.min_plants || attempt >= 1000) break;
  }
  const ppm::Lot& lot = s.site.lots[0];
  const LotRaster raster = render_plants(lot, plants[0], options.pixel, false);

  SyntheticPair pair;
  pair.strategy = s.strategy;
  for (std::size_t k = 0; k < model_params.size(); ++k) pair.target[k] = s.params[model_params[k]];
  pair.features = lot_features(lot, raster);
  pair.plants = plants[0].size();
  if (options.count_generated) {
    ppm::Site untouched = s.site;
    untouched.lots[0].patch[Param::tau] = 1.0;
    const std::vector<ppm::LotPlan> all =
        ppm::plan_lots(untouched, synthetic_presets(), synthetic_species(), placement);
    pair.generated =
        std::max(pair.plants, ppm::place_plants(untouched, all, synthetic_species(), placement, quiet)[0].size());
  }
  return pair;
}

std::vector<SyntheticPair> synthetic_pairs(std::uint64_t seed, std::size_t first, std::size_t count,
                                           const SyntheticOptions& options, Progress& progress) {
  std::vector<SyntheticPair> pairs(count);
  progress.begin("synthetic pairs", count);
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) {
    pairs[k] = synthetic_pair(seed, first + k, options);
    progress.advance();
  });
  progress.finish();
  return pairs;
}

}  // namespace gf::coverage
