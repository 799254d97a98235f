// The six placement strategies of thesis 5.4.2 (Table 5.2), one layer at a
// time. Each layer adds plants to a PlantIndex that already holds the plants
// of earlier layers, so the spacing rule holds across layers; then tau
// deactivates each new plant with probability 1 - tau.
//
//   random       Poisson-disk (mu, sigma) over the whole lot
//   boundary     Poisson-disk in the band of width beta inside the lot edge
//   cluster      Poisson-disk in 1..pi circles of radius kappa around random
//                points of the lot (pi = 0 gives no cluster)
//   equidistant  plants every delta metres along the lot's medial axis
//   single       one plant at a random free point
//   regular      a lattice of cell omega turned by eta degrees, one plant per
//                cell centre, jittered by up to psi * omega / 2 per axis
// Plants never stand in a building or its envelope (free_space.h).
#pragma once

#include <vector>

#include "core/rng.h"
#include "geo/medial_axis.h"
#include "ppm/params.h"
#include "ppm/plant_index.h"
#include "ppm/site.h"

namespace gf::ppm {

struct LayerInput {
  const Lot& lot;
  const std::vector<const Building*>& buildings;
  const Envelope& envelope;
  const Params& params;  // the layer's parameters
  Strategy strategy = Strategy::random;
  int layer = 0;
  // Medial axis of each part of the lot, computed once per lot when an
  // equidistant layer needs it.
  const std::vector<geo::MedialBranch>* medial_axis = nullptr;
};

// Places one layer; returns the number of plants it kept.
std::size_t place_layer(const LayerInput& input, PlantIndex& index, Rng& rng);

// Medial axis branches of every part of a lot.
std::vector<geo::MedialBranch> lot_medial_axis(const Lot& lot);

}  // namespace gf::ppm
