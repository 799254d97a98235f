#include "ppm/place.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>

#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/rng.h"
#include "geo/box_grid.h"
#include "ppm/context.h"
#include "ppm/strategies.h"
#include "ppm/structure.h"

namespace gf::ppm {

std::vector<LotPlan> plan_lots(const Site& site, const Presets& presets, const SpeciesCatalogue& catalogue,
                               const PlacementOptions& options) {
  std::vector<LotPlan> plans(site.lots.size());
  std::vector<Params> raw(site.lots.size());
  for (std::size_t i = 0; i < site.lots.size(); ++i) {
    const Lot& lot = site.lots[i];
    const ZoneSettings& zone = presets.zone(lot.zone);
    LotPlan& plan = plans[i];
    plan.layers = lot.layers ? *lot.layers : zone.layers;
    plan.params = zone.params;
    lot.patch.apply_to(plan.params);
    raw[i] = plan.params;
    plan.envelope = zone.envelope;
    if (lot.edge_clearance) plan.envelope.lot_edge = *lot.edge_clearance;
    const std::vector<std::string>& ids = lot.species.empty() ? zone.species : lot.species;
    for (const std::string& id : ids) {
      const int s = catalogue.find(id);
      if (s < 0) throw InputError(lot.where, "unknown species '" + id + "' (not in the species catalogue)");
      plan.species.push_back(s);
    }
  }
  if (options.context) {
    std::vector<geo::Vec2> centres;
    std::vector<std::string> ids;
    for (const Lot& lot : site.lots) {
      centres.push_back(lot.centre);
      ids.push_back(lot.id);
    }
    const std::vector<Params> smoothed = smooth_context(centres, raw, ids);
    for (std::size_t i = 0; i < plans.size(); ++i) plans[i].params = smoothed[i];
  }
  return plans;
}

Params layer_params(const LotPlan& plan, std::size_t layer) {
  Params p = plan.params;
  plan.layers[layer].patch.apply_to(p);
  return p;
}

std::vector<std::vector<std::uint32_t>> buildings_near_lots(const Site& site, const std::vector<LotPlan>& plans) {
  std::vector<geo::Box> lots, buildings;
  lots.reserve(site.lots.size());
  for (std::size_t l = 0; l < site.lots.size(); ++l) {
    const Envelope& e = plans[l].envelope;
    lots.push_back(site.lots[l].box.inflated(std::max({e.walls, e.doors, e.windows})));
  }
  for (const Building& b : site.buildings) buildings.push_back(b.box);
  return geo::overlapping_boxes(lots, buildings);
}

std::vector<std::vector<std::uint32_t>> lots_near_lots(const Site& site, const std::vector<double>& reach) {
  std::vector<geo::Box> boxes;
  boxes.reserve(site.lots.size());
  for (std::size_t l = 0; l < site.lots.size(); ++l) boxes.push_back(site.lots[l].box.inflated(reach[l]));
  std::vector<std::vector<std::uint32_t>> near = geo::overlapping_boxes(boxes, boxes);
  for (std::size_t l = 0; l < near.size(); ++l)
    near[l].erase(std::remove(near[l].begin(), near[l].end(), static_cast<std::uint32_t>(l)), near[l].end());
  return near;
}

double estimate_plants(const Lot& lot, const LotPlan& plan) {
  constexpr double kPi = 3.14159265358979323846;
  const double area = lot.area;
  double perimeter = 0.0;
  geo::for_each_edge(lot.shape, [&](geo::Vec2 a, geo::Vec2 b) { perimeter += geo::distance(a, b); });
  const double diagonal = std::hypot(lot.box.width(), lot.box.height());
  double total = 0.0;
  for (std::size_t k = 0; k < plan.layers.size(); ++k) {
    const Params p = layer_params(plan, k);
    const double disc = kPi * std::max(p[Param::mu], 0.1) * std::max(p[Param::mu], 0.1);
    switch (plan.layers[k].strategy) {
      case Strategy::random:
        total += area / disc;
        break;
      case Strategy::boundary:
        total += std::min(area, perimeter * std::max(0.0, p[Param::beta])) / disc;
        break;
      case Strategy::cluster:
        total +=
            std::min(area, std::max(0.0, std::round(p[Param::pi])) * kPi * p[Param::kappa] * p[Param::kappa]) / disc;
        break;
      case Strategy::equidistant:
        total += area / disc;
        break;
      case Strategy::single:
        total += 1.0;
        break;
      case Strategy::regular:
        total += diagonal * diagonal / std::max(p[Param::omega] * p[Param::omega], 1e-6);
        break;
    }
  }
  return std::isfinite(total) ? total : std::numeric_limits<double>::infinity();
}

namespace {

std::vector<Plant> place_lot(const Lot& lot, const LotPlan& plan, const std::vector<const Building*>& buildings,
                             const SpeciesCatalogue& catalogue, std::uint64_t seed) {
  const std::uint64_t lot_seed = derive_seed(seed, lot.id);
  double cell = 0.5, reach = 0.0;
  bool needs_axis = false;
  for (std::size_t k = 0; k < plan.layers.size(); ++k) {
    const Params p = layer_params(plan, k);
    if (k == 0) cell = std::max(0.5, p[Param::mu]);
    reach = std::max(reach, p[Param::mu] + 3.0 * p[Param::sigma]);
    needs_axis = needs_axis || plan.layers[k].strategy == Strategy::equidistant;
  }
  std::vector<geo::MedialBranch> axis;
  if (needs_axis) axis = lot_medial_axis(lot);

  PlantIndex index(lot.box.inflated(reach), cell);
  std::vector<std::vector<PlantTraits>> traits(plan.layers.size());
  for (std::size_t k = 0; k < plan.layers.size(); ++k) {
    const Params p = layer_params(plan, k);
    Rng rng(derive_seed(lot_seed, k));
    const LayerInput input{
        lot, buildings, plan.envelope, p, plan.layers[k].strategy, static_cast<int>(k), needs_axis ? &axis : nullptr};
    place_layer(input, index, rng);
  }
  // Structure is drawn from streams of its own, so positions do not move
  // when only structural parameters change.
  std::vector<std::size_t> per_layer(plan.layers.size(), 0);
  for (const PlacedPlant& p : index.plants()) ++per_layer[static_cast<std::size_t>(p.layer)];
  for (std::size_t k = 0; k < plan.layers.size(); ++k) {
    Rng rng(derive_seed(lot_seed, "structure:" + std::to_string(k)));
    traits[k] = assign_structure(per_layer[k], layer_params(plan, k), plan.species, catalogue, rng);
  }
  std::vector<Plant> out;
  out.reserve(index.plants().size());
  std::vector<std::size_t> used(plan.layers.size(), 0);
  for (const PlacedPlant& p : index.plants()) {
    const std::size_t k = static_cast<std::size_t>(p.layer);
    const PlantTraits& t = traits[k][used[k]++];
    Plant plant;
    plant.position = p.position;
    plant.radius = p.radius;
    plant.layer = p.layer;
    plant.strategy = plan.layers[k].strategy;
    plant.species = t.species;
    plant.tree = t.tree;
    plant.age = t.age;
    plant.height = t.height;
    plant.crown_radius = t.crown_radius;
    plant.pruning = t.pruning;
    out.push_back(plant);
  }
  return out;
}

}  // namespace

std::vector<std::vector<Plant>> place_plants(const Site& site, const std::vector<LotPlan>& plans,
                                             const SpeciesCatalogue& catalogue, const PlacementOptions& options,
                                             Progress& progress) {
  // The work, estimated before any of it is done.
  double total = 0.0, most = -1.0;
  std::size_t largest = 0;
  for (std::size_t l = 0; l < site.lots.size(); ++l) {
    const double n = estimate_plants(site.lots[l], plans[l]);
    total += n;
    if (n > most) most = n, largest = l;
  }
  if (!(total <= options.max_plants)) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "about %.3g plants to place (%.3g in this lot, %zu lots in all): more than the limit of %.0f "
                  "(--max-plants)",
                  total, most, site.lots.size(), options.max_plants);
    throw InputError(
        site.lots[largest].where.empty() ? "lot '" + site.lots[largest].id + "'" : site.lots[largest].where, buf);
  }
  const std::vector<std::vector<std::uint32_t>> near = buildings_near_lots(site, plans);
  std::vector<std::vector<Plant>> out(site.lots.size());
  progress.begin("place", site.lots.size());
  tbb::parallel_for(std::size_t{0}, site.lots.size(), [&](std::size_t l) {
    std::vector<const Building*> buildings;
    for (std::uint32_t b : near[l]) buildings.push_back(&site.buildings[b]);
    out[l] = place_lot(site.lots[l], plans[l], buildings, catalogue, options.seed);
    progress.advance();
  });
  progress.finish();
  if (options.spacing_across_lots) resolve_across_lots(site, out);
  return out;
}

void resolve_across_lots(const Site& site, std::vector<std::vector<Plant>>& plants) {
  double r_max = 0;
  for (const auto& lot : plants)
    for (const Plant& p : lot) r_max = std::max(r_max, p.radius);
  if (!(r_max > 0)) return;
  // Plants lie within their lot's box: a lot whose box comes nowhere near
  // another's (closer than 2 r_max) has nothing to give way to and nothing
  // to take, and is left out of the work.
  const std::vector<std::vector<std::uint32_t>> near =
      lots_near_lots(site, std::vector<double>(site.lots.size(), r_max));
  // Who keeps a contested spot: street lots first (street trees are
  // planted to a plan; the gardens beside them give way), then by id, then
  // file order.
  std::vector<std::size_t> order;
  for (std::size_t l = 0; l < plants.size(); ++l)
    if (!near[l].empty() && !plants[l].empty()) order.push_back(l);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Lot &la = site.lots[a], &lb = site.lots[b];
    const bool sa = la.zone == "street", sb = lb.zone == "street";
    return sa != sb ? sa : la.id < lb.id;
  });
  const double cell = 2 * r_max;
  auto key = [&](double x, double y) {
    return std::pair<long long, long long>{static_cast<long long>(std::floor(x / cell)),
                                           static_cast<long long>(std::floor(y / cell))};
  };
  std::map<std::pair<long long, long long>, std::vector<std::pair<std::size_t, std::size_t>>>
      kept;  // cell -> (lot, plant)
  for (const std::size_t l : order) {
    std::vector<Plant> stays;
    for (std::size_t i = 0; i < plants[l].size(); ++i) {
      const Plant& p = plants[l][i];
      const auto [cx, cy] = key(p.position.x, p.position.y);
      bool clash = false;
      for (long long dx = -1; dx <= 1 && !clash; ++dx)
        for (long long dy = -1; dy <= 1 && !clash; ++dy) {
          const auto it = kept.find({cx + dx, cy + dy});
          if (it == kept.end()) continue;
          for (const auto& [other, j] : it->second) {
            if (other == l) continue;
            const Plant& q = plants[other][j];
            if (std::hypot(p.position.x - q.position.x, p.position.y - q.position.y) < p.radius + q.radius) {
              clash = true;
              break;
            }
          }
        }
      if (clash) continue;
      kept[{cx, cy}].emplace_back(l, stays.size());
      stays.push_back(p);
    }
    plants[l] = std::move(stays);
  }
}

}  // namespace gf::ppm
