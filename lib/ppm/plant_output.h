// A placed plant as the GeoJSON Feature ppm-place writes (properties as in
// the README: id, lot_id, strategy, layer, species, kind, radius,
// crown_radius, height, age, pruning), written as text straight into a
// string (io/json_text.h): the bytes Json::dump() prints for it, without a
// document per plant.
#pragma once

#include <string>

#include "geo/projection.h"
#include "ppm/place.h"

namespace gf::ppm {

// Appends plant `n` of `lot` (its id is "LOT/n"), its position in the
// projection's output CRS rounded to `decimals`.
void append_plant_feature(std::string& out, const Lot& lot, std::size_t n, const Plant& p,
                          const SpeciesCatalogue& catalogue, const geo::Projection& projection, int decimals);

}  // namespace gf::ppm
