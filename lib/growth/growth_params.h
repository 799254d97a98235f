// Growth parameters of a species for the self-organising tree model
// (growth/grow.h; Palubicki et al. 2009, Runions et al. 2007).
//
// Lengths in metres, angles in degrees. Radii of perception and occupancy are
// multiples of the internode length. The marker volume (the crown envelope)
// has the species' height and crown radius at the plant's age
// (ppm::Species::height_at / crown_radius_at); its lower edge sits at
// crown_base * height.
#pragma once

#include <string>

#include "ppm/species.h"

namespace gf::growth {

enum class EnvelopeShape { ellipsoid, half_ellipsoid, cone };

struct GrowthParams {
  std::string species;  // species id, for messages and the skeleton
  bool tree = true;
  // Size at age, copied from the catalogue (Chapman-Richards curve).
  double height_max = 20.0, crown_radius_max = 5.0, k = 0.05, p = 1.0;

  // Modules.
  double internode_length = 0.4;    // m
  double branch_angle = 45.0;       // lateral bud angle from the parent axis
  double divergence_angle = 137.5;  // phyllotaxis: azimuth step between successive nodes
  int buds_per_node = 1;            // lateral buds per node (1 alternate, 2 opposite, 3-4 whorl)
  int stems = 1;                    // shoots from the base (shrubs)
  double jitter = 5.0;              // random perturbation of bud directions, degrees

  // Space colonisation (Runions et al. 2007).
  double perception_radius = 4.0;  // x internode length
  double perception_angle = 90.0;  // half-angle of the perception cone
  double occupancy_radius = 1.2;   // x internode length (kill distance of markers)
  double marker_density = 40.0;    // markers per cubic metre of envelope

  // Resource allocation, Borchert-Honda (Palubicki eq. 3-4): v_main = alpha Q at
  // the base, split lambda : (1 - lambda) between main axis and laterals.
  double apical_lambda = 0.55;
  double bh_alpha = 3.0;
  int max_shoot_internodes = 3;  // cap on floor(v) per bud and cycle

  // Shadow propagation (Palubicki 4.1): a bud adds a * b^-q to the voxels of
  // the pyramid q = 1..q_max layers below it.
  double shadow_a = 0.15;
  double shadow_b = 2.0;
  int shadow_depth = 6;

  // Direction of a new internode: the bud's default direction, the mean
  // marker direction, the light gradient and gravity (up positive, down
  // negative: weeping), blended by these weights.
  double default_weight = 1.0;
  double marker_weight = 1.0;
  double phototropism = 0.3;
  double gravitropism = 0.1;  // lateral axes; the trunk always bends upwards

  // Shedding: lateral branches whose mean light per node falls below this.
  double shed_threshold = 0.08;

  // Pipe model: r_parent^e = sum r_child^e, tips have tip_radius.
  double pipe_exponent = 2.5;
  double tip_radius = 0.008;  // m

  // Crown envelope (marker volume).
  EnvelopeShape envelope = EnvelopeShape::ellipsoid;
  double crown_base = 0.3;  // fraction of the height below the crown

  double cycles_per_year = 1.0;

  double height_at(double age) const;
  double crown_radius_at(double age) const;
};

// Defaults for trees and for shrubs (before species overrides).
GrowthParams default_tree_params();
GrowthParams default_shrub_params();

// The species' defaults overridden by its optional "growth" object
// (Species::extra["growth"]). Throws InputError naming the species and the
// parameter for an unknown member, a wrong type or a value out of range.
GrowthParams growth_params_for(const ppm::Species& species);
// Looks the species up by id; throws InputError for an unknown species.
GrowthParams growth_params_for(const ppm::SpeciesCatalogue& catalogue, const std::string& species_id);

}  // namespace gf::growth
