#include "growth/plants_input.h"

#include <map>
#include <set>
#include <utility>

#include "core/error.h"
#include "core/rng.h"

namespace gf::growth {

namespace {

using io::Json;

// A JSON value for a message, cut short.
std::string shown(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

double number_or(const Json& props, const char* key, double fallback, const std::string& where) {
  if (!props.contains(key) || props[key].is_null()) return fallback;
  if (!props[key].is_number())
    throw InputError(where, std::string("'") + key + "' must be a number, not " + shown(props[key]));
  return props[key].get<double>();
}

std::string string_of(const Json& props, const char* key, const std::string& where) {
  if (!props.contains(key) || props[key].is_null()) return "";
  if (!props[key].is_string())
    throw InputError(where, std::string("'") + key + "' must be a string, not " + shown(props[key]));
  return props[key].get<std::string>();
}

}  // namespace

std::vector<std::vector<PlantInput>> read_plants(
    const std::vector<io::Feature>& features, const ppm::Site& site, const ppm::SpeciesCatalogue& catalogue,
    const PlantsInputOptions& options, const std::function<void(const std::string&, const std::string&)>& warn) {
  std::map<std::string, std::size_t> lot_index;
  for (std::size_t l = 0; l < site.lots.size(); ++l) lot_index[site.lots[l].id] = l;
  std::vector<std::vector<PlantInput>> out(site.lots.size());
  std::set<std::string> ids;
  std::size_t skipped = 0;
  for (const io::Feature& f : features) {
    try {
      if (f.kind != io::GeometryKind::point || f.points.size() != 1)
        throw InputError(f.where, "a plant must be a Point");
      PlantInput p;
      p.plant.id = f.id.empty() ? string_of(f.properties, "id", f.where) : f.id;
      if (p.plant.id.empty()) throw InputError(f.where, "plant has no id");
      if (!ids.insert(p.plant.id).second) throw InputError(f.where, "plant id '" + p.plant.id + "' is repeated");
      p.lot_id = string_of(f.properties, "lot_id", f.where);
      const auto lot = lot_index.find(p.lot_id);
      if (lot == lot_index.end()) throw InputError(f.where, "plant's lot_id '" + p.lot_id + "' is not a lot");
      p.plant.position = f.points[0];
      const ppm::Lot& l = site.lots[lot->second];
      if (!geo::contains(l.shape, p.plant.position) &&
          geo::distance_to_boundary(l.shape, p.plant.position) > kLotTolerance)
        throw InputError(f.where, "plant lies outside its lot '" + l.id + "'");
      p.plant.species = string_of(f.properties, "species", f.where);
      p.species = catalogue.find(p.plant.species);
      if (p.species < 0) throw InputError(f.where, "unknown species '" + p.plant.species + "'");
      p.plant.age = number_or(f.properties, "age", -1.0, f.where);
      if (!(p.plant.age > 0.0 && p.plant.age <= options.max_age))
        throw InputError(f.where, "age must be in (0, " + std::to_string(int(options.max_age)) + "] years");
      p.plant.pruning = number_or(f.properties, "pruning", 1.0, f.where);
      if (!(p.plant.pruning > 0.0 && p.plant.pruning <= 1.0)) throw InputError(f.where, "pruning must be in (0, 1]");
      const double height = number_or(f.properties, "height", 0.0, f.where);
      if (!(height >= 0.0 && height <= kMaxPlantHeight)) throw InputError(f.where, "height must be in [0, 150] m");
      p.plant.seed = derive_seed(options.seed, p.plant.id);
      out[lot->second].push_back(std::move(p));
    } catch (const InputError& e) {
      if (!options.skip_invalid) throw;
      warn(e.where(), std::string(e.what()) + "; skipped");
      ++skipped;
    }
  }
  if (skipped) warn("", std::to_string(skipped) + " plants skipped");
  return out;
}

}  // namespace gf::growth
