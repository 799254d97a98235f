// Plants to grow, read from GeoJSON point features (as written by ppm-place)
// and checked against the lots and the species catalogue.
//
// A plant is a Point feature with an id (the feature's id, else
// properties.id), "lot_id" (a lot of the site), "species" (a catalogue id),
// "age" (years), optional "pruning" (gamma, default 1) and optional "height"
// (m, checked, not used). Its seed is derive_seed(options.seed, id).
//
// Bad plants (not a point, no id or a repeated one, unknown lot, outside
// its lot by more than kLotTolerance, unknown species, age outside
// (0, max_age] years, height outside [0, kMaxPlantHeight] m, pruning
// outside (0, 1], a non-numeric age, pruning or height) throw InputError
// naming the feature; with skip_invalid they are reported through
// `warn(where, what)` and skipped instead, followed by one warning with
// the number skipped.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "growth/grow.h"
#include "io/geojson.h"
#include "ppm/site.h"
#include "ppm/species.h"

namespace gf::growth {

inline constexpr double kMaxPlantHeight = 150.0;  // m
inline constexpr double kLotTolerance = 0.01;     // m: plant positions are rounded in the file

struct PlantInput {
  GrowthPlant plant;
  std::string lot_id;
  int species = -1;  // catalogue index
};

struct PlantsInputOptions {
  double max_age = 500.0;     // years (GrowthOptions::max_age)
  std::uint64_t seed = 1;     // each plant's seed is derived from it and the plant id
  bool skip_invalid = false;  // skip a bad plant with a warning instead of failing
};

// Reads and checks the plants; returns them grouped by lot index (one list
// per lot of `site`, in site order), each list in file order.
std::vector<std::vector<PlantInput>> read_plants(
    const std::vector<io::Feature>& features, const ppm::Site& site, const ppm::SpeciesCatalogue& catalogue,
    const PlantsInputOptions& options, const std::function<void(const std::string&, const std::string&)>& warn);

}  // namespace gf::growth
