// Developmental growth of the plants of one lot (thesis 5.4.6): a
// self-organising tree model after Palubicki et al. 2009 with space
// colonisation by attraction markers (Runions et al. 2007).
//
// All plants of a lot grow together: they share one set of markers (sampled
// in each plant's crown envelope, removed inside buildings), so that
// neighbours compete for space, and one voxel light grid (shadow propagation),
// in which buds and buildings cast shadow. Per cycle: buds perceive markers,
// get light Q, Q is gathered towards the base and the resource v distributed
// back with Borchert-Honda apical control, each bud grows floor(v)
// internodes along its marker direction blended with photo- and
// gravitropism; badly lit branches are shed. Pruning (5.4.4): a plant with
// pruning gamma < 1 is cut to its envelope scaled by gamma and regrows inside.
//
// Frame: local metres (x east, y north), z up from the ground at 0.
// Determinism: every plant draws from its own seed; a plant's skeleton depends
// only on its seed, its parameters and the plants and buildings near it, and
// is byte-identical for the same input. grow_lot is serial: run lots in
// parallel at the caller.
//
// Bad input: work beyond the limits of GrowthOptions (estimate_growth below),
// plant and parameter counts that differ, an age outside
// (0, max_age], a pruning gamma outside (0, 1], a position that is not finite,
// an obstacle with a non-finite or negative height: InputError naming the
// plant or obstacle. An obstacle whose footprint has fewer than 3 vertices,
// non-finite vertices or no area is skipped (documented, not an error).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geo/polygon.h"
#include "growth/growth_params.h"
#include "growth/skeleton.h"

namespace gf::growth {

struct GrowthPlant {
  std::string id;        // "lot/7"
  std::string species;   // species id
  geo::Vec2 position;    // trunk base, local metres
  double age = 20.0;     // years; sets the crown size and the number of cycles
  double pruning = 1.0;  // gamma in (0, 1]; 1 leaves the plant as grown
  std::uint64_t seed = 0;
};

struct GrowthObstacle {
  geo::Polygon footprint;  // outer ring and holes, local metres
  double height = 10.0;    // metres above the ground
};

// Work limits of a lot: see estimate_growth.
inline constexpr double kDefaultMaxMarkerCycles = 5.0e8;
inline constexpr double kDefaultMaxVoxels = 1.0e8;
inline constexpr double kMinWorkCycles = 20.0;

struct GrowthOptions {
  double voxel = 0.5;                   // edge of the light grid's voxels, m
  int max_cycles = 100;                 // cap on the cycles of one plant
  int regrowth_cycles = 4;              // cycles after a pruning cut
  double max_age = 500.0;               // years; older plants are an input error
  std::size_t max_internodes = 200000;  // per plant: growth stops beyond
  std::size_t max_markers = 400000;     // per plant: the density is lowered beyond
  double obstacle_shadow = 0.6;         // shadow right next to a building (1 = dark)
  int obstacle_shadow_depth = 16;       // voxels below a building edge its shadow reaches
  // Work limits of one lot (estimate_growth); grow_lot refuses a lot beyond.
  double max_marker_cycles = kDefaultMaxMarkerCycles;
  double max_voxels = kDefaultMaxVoxels;
};

// The work of growing one lot, estimated before any of it is done, from
// the plants' ages and species alone. Markers: what every plant samples in
// its crown envelope (density x volume, capped per plant; again for a pruned
// plant's regrowth). Time and memory go with the markers times the growth
// cycles (counted as at least kMinWorkCycles, which also bounds the markers
// held at once): 1e8 marker cycles take about 10 s on two cores and 4 GB at
// most. Voxels: the light grid over the plants' reach (9 bytes each). The
// defaults pass a street block of old trees with a wide margin (the lots of
// the tests and the demo stay under a fifth of them) and stop, e.g., 5,000
// plants piled on one position.
struct GrowthWork {
  double markers = 0.0;
  double marker_cycles = 0.0;
  double cycles = 0.0;  // the most of any plant
  double voxels = 0.0;
};
GrowthWork estimate_growth(const std::vector<GrowthPlant>& plants, const std::vector<GrowthParams>& per_plant_params,
                           const GrowthOptions& options);
// "" when `work` is within the options' limits, else a message with the
// numbers and the limit passed (for InputError).
std::string growth_work_problem(const GrowthWork& work, const GrowthOptions& options);

// Grows all plants of one lot jointly; per_plant_params[i] belongs to plants[i]
// (growth_params_for(species) of its species). Returns one skeleton per plant,
// in input order.
std::vector<Skeleton> grow_lot(const std::vector<GrowthPlant>& plants, const std::vector<GrowthObstacle>& obstacles,
                               const std::vector<GrowthParams>& per_plant_params, const GrowthOptions& options);

// One plant in open ground.
Skeleton grow_plant(const GrowthPlant& plant, const GrowthParams& params, const GrowthOptions& options);

// The crown envelope (marker volume) of a plant: the species' size at `age`,
// scaled by `scale` about the trunk base. `contains` tests a point relative to
// the trunk base.
struct CrownEnvelope {
  EnvelopeShape shape = EnvelopeShape::ellipsoid;
  double height = 0.0;  // top of the crown above the ground
  double base = 0.0;    // lower edge of the crown above the ground
  double radius = 0.0;  // horizontal semi-axis
  bool contains(Vec3 relative, double tolerance = 0.0) const;
  double volume() const;
};
CrownEnvelope crown_envelope(const GrowthParams& params, double age, double scale = 1.0);

}  // namespace gf::growth
