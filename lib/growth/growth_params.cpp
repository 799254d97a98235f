#include "growth/growth_params.h"

#include <cmath>

#include "core/error.h"

namespace gf::growth {

namespace {

double chapman_richards(double max, double k, double p, double age) {
  if (age <= 0.0) return 0.0;
  return max * std::pow(1.0 - std::exp(-k * age), p);
}

struct RealParam {
  const char* name;
  double GrowthParams::*field;
  double lo, hi;
};
struct IntParam {
  const char* name;
  int GrowthParams::*field;
  int lo, hi;
};

const RealParam kReal[] = {
    {"internode_length", &GrowthParams::internode_length, 0.02, 2.0},
    {"branch_angle", &GrowthParams::branch_angle, 1.0, 120.0},
    {"divergence_angle", &GrowthParams::divergence_angle, 0.0, 360.0},
    {"jitter", &GrowthParams::jitter, 0.0, 45.0},
    {"perception_radius", &GrowthParams::perception_radius, 1.0, 20.0},
    {"perception_angle", &GrowthParams::perception_angle, 10.0, 180.0},
    {"occupancy_radius", &GrowthParams::occupancy_radius, 0.2, 10.0},
    {"marker_density", &GrowthParams::marker_density, 0.1, 2000.0},
    {"apical_lambda", &GrowthParams::apical_lambda, 0.0, 1.0},
    {"bh_alpha", &GrowthParams::bh_alpha, 0.1, 20.0},
    {"shadow_a", &GrowthParams::shadow_a, 0.0, 10.0},
    {"shadow_b", &GrowthParams::shadow_b, 1.0, 10.0},
    {"default_weight", &GrowthParams::default_weight, 0.0, 10.0},
    {"marker_weight", &GrowthParams::marker_weight, 0.0, 10.0},
    {"phototropism", &GrowthParams::phototropism, 0.0, 10.0},
    {"gravitropism", &GrowthParams::gravitropism, -10.0, 10.0},
    {"shed_threshold", &GrowthParams::shed_threshold, 0.0, 1.0},
    {"pipe_exponent", &GrowthParams::pipe_exponent, 1.0, 4.0},
    {"tip_radius", &GrowthParams::tip_radius, 0.0005, 0.2},
    {"crown_base", &GrowthParams::crown_base, 0.0, 0.9},
    {"cycles_per_year", &GrowthParams::cycles_per_year, 0.05, 4.0},
};
const IntParam kInt[] = {
    {"buds_per_node", &GrowthParams::buds_per_node, 1, 4},
    {"stems", &GrowthParams::stems, 1, 5},
    {"max_shoot_internodes", &GrowthParams::max_shoot_internodes, 1, 10},
    {"shadow_depth", &GrowthParams::shadow_depth, 1, 16},
};

}  // namespace

double GrowthParams::height_at(double age) const { return chapman_richards(height_max, k, p, age); }
double GrowthParams::crown_radius_at(double age) const { return chapman_richards(crown_radius_max, k, p, age); }

GrowthParams default_tree_params() { return GrowthParams{}; }

GrowthParams default_shrub_params() {
  GrowthParams g;
  g.tree = false;
  g.internode_length = 0.15;
  g.branch_angle = 40.0;
  g.buds_per_node = 2;
  g.stems = 4;
  g.apical_lambda = 0.5;
  g.marker_density = 150.0;
  g.shadow_a = 0.1;
  g.gravitropism = 0.05;
  g.tip_radius = 0.004;
  g.envelope = EnvelopeShape::half_ellipsoid;
  g.crown_base = 0.0;
  return g;
}

GrowthParams growth_params_for(const ppm::Species& species) {
  GrowthParams g = species.tree ? default_tree_params() : default_shrub_params();
  g.species = species.id;
  g.tree = species.tree;
  g.height_max = species.height_max;
  g.crown_radius_max = species.crown_radius_max;
  g.k = species.k;
  g.p = species.p;
  const std::string where = (species.where.empty() ? "species '" + species.id + "'" : species.where) + ": growth";
  if (!species.extra.is_object() || !species.extra.contains("growth")) return g;
  const nlohmann::json& j = species.extra["growth"];
  if (!j.is_object()) throw InputError(where, "\"growth\" must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const nlohmann::json& v = it.value();
    bool known = false;
    for (const RealParam& r : kReal) {
      if (key != r.name) continue;
      known = true;
      if (!v.is_number())
        throw InputError(where, "parameter '" + key + "' must be a number, not " + v.dump().substr(0, 40));
      const double x = v.get<double>();
      if (!(x >= r.lo && x <= r.hi))
        throw InputError(where, "parameter '" + key + "' = " + std::to_string(x) + " is outside [" +
                                    std::to_string(r.lo) + ", " + std::to_string(r.hi) + "]");
      g.*r.field = x;
    }
    for (const IntParam& r : kInt) {
      if (key != r.name) continue;
      known = true;
      if (!v.is_number_integer()) throw InputError(where, "parameter '" + key + "' must be a whole number");
      const long long x = v.get<long long>();
      if (x < r.lo || x > r.hi)
        throw InputError(where, "parameter '" + key + "' = " + std::to_string(x) + " is outside [" +
                                    std::to_string(r.lo) + ", " + std::to_string(r.hi) + "]");
      g.*r.field = static_cast<int>(x);
    }
    if (key == "envelope") {
      known = true;
      const std::string s = v.is_string() ? v.get<std::string>() : "";
      if (s == "ellipsoid")
        g.envelope = EnvelopeShape::ellipsoid;
      else if (s == "half_ellipsoid")
        g.envelope = EnvelopeShape::half_ellipsoid;
      else if (s == "cone")
        g.envelope = EnvelopeShape::cone;
      else
        throw InputError(where, "parameter 'envelope' must be \"ellipsoid\", \"half_ellipsoid\" or \"cone\"");
    }
    if (!known) throw InputError(where, "unknown parameter '" + key + "'");
  }
  if (g.occupancy_radius >= g.perception_radius)
    throw InputError(where, "parameter 'occupancy_radius' must be smaller than 'perception_radius'");
  return g;
}

GrowthParams growth_params_for(const ppm::SpeciesCatalogue& catalogue, const std::string& species_id) {
  const int i = catalogue.find(species_id);
  if (i < 0) throw InputError("species '" + species_id + "'", "unknown species (not in the catalogue)");
  return growth_params_for(catalogue.species[static_cast<std::size_t>(i)]);
}

}  // namespace gf::growth
