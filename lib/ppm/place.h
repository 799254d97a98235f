// ppm-place's engine: from lots, buildings and presets to plants.
//
//   plan_lots     resolves every lot's layers, parameters (zone preset, then
//                 the lot's own values, then context smoothing, eq. 5.4),
//                 envelope and allowed species;
//   place_plants  runs each lot's layers in order into one PlantIndex (the
//                 spacing rule holds across layers), then assigns structure.
//
// Determinism: a lot's plants depend only on its geometry, the buildings
// near it, its (smoothed) parameters and the seed: the lot's random stream
// is derived from the seed and the lot id. Lots run in parallel (TBB); the
// result does not depend on the thread count. Then plants too close to a
// neighbouring lot's are dropped (resolve_across_lots), street lots first, then by lot id.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/progress.h"
#include "ppm/params.h"
#include "ppm/presets.h"
#include "ppm/site.h"
#include "ppm/species.h"

namespace gf::ppm {

struct LotPlan {
  std::vector<Layer> layers;  // layer patches are applied on top of `params`
  Params params;              // after context smoothing
  Envelope envelope;
  std::vector<int> species;  // allowed catalogue indices (empty = all)
};

struct Plant {
  geo::Vec2 position;
  double radius = 0.0;
  int layer = 0;
  Strategy strategy = Strategy::random;
  int species = 0;
  bool tree = true;
  double age = 0.0, height = 0.0, crown_radius = 0.0, pruning = 1.0;
};

// The most plants place_plants places unless told otherwise: about 30 s
// and 4 GB of output on two cores (estimate_plants).
inline constexpr double kDefaultMaxPlants = 1.0e6;

struct PlacementOptions {
  std::uint64_t seed = 1;
  bool context = true;                    // apply eq. 5.4 (lots with xi > 0)
  double max_plants = kDefaultMaxPlants;  // estimate_plants over all lots; more is an InputError
  bool spacing_across_lots = true;        // resolve_across_lots after placement
};

// Throws InputError for species ids that are not in the catalogue.
std::vector<LotPlan> plan_lots(const Site& site, const Presets& presets, const SpeciesCatalogue& catalogue,
                               const PlacementOptions& options);

// The parameters of one layer of a plan.
Params layer_params(const LotPlan& plan, std::size_t layer);

// An upper estimate of the samples the lot's layers place (before tau
// thins them), from its area alone: area / (pi mu^2) for random and
// equidistant layers, the band (perimeter x beta) or the cluster discs
// (pi x pi kappa^2) over pi mu^2 for boundary and cluster layers, the
// lattice cells over the lot's box for regular ones, 1 for single.
double estimate_plants(const Lot& lot, const LotPlan& plan);

// One vector of plants per lot, in lot order. Throws InputError naming the
// largest lot, before any work, when estimate_plants over all lots passes
// options.max_plants.
std::vector<std::vector<Plant>> place_plants(const Site& site, const std::vector<LotPlan>& plans,
                                             const SpeciesCatalogue& catalogue, const PlacementOptions& options,
                                             Progress& progress);

// The spacing rule |x - y| >= r(x) + r(y) between plants of different lots
// (within a lot it holds by construction): lots are visited in the order of
// their ids (file order on ties), each keeping its plants but those closer
// to a plant another lot kept before it. Sequential and by id, so the result
// depends neither on the thread count nor on the order of the lots in the
// file; a street lot (zone "street"), else the lot with the smaller id, wins a contested spot.
void resolve_across_lots(const Site& site, std::vector<std::vector<Plant>>& plants);

// Buildings whose envelope may reach into each lot (indices into site.buildings).
std::vector<std::vector<std::uint32_t>> buildings_near_lots(const Site& site, const std::vector<LotPlan>& plans);

// For every lot, the other lots whose boxes, each inflated by its lot's
// `reach` (metres), overlap its own inflated box (sorted indices).
std::vector<std::vector<std::uint32_t>> lots_near_lots(const Site& site, const std::vector<double>& reach);

}  // namespace gf::ppm
