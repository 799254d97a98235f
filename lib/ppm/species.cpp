#include "ppm/species.h"

#include <cmath>

#include "core/error.h"
#include "io/geojson.h"

namespace gf::ppm {

namespace {
double chapman_richards(double max, double k, double p, double age) {
  if (age <= 0.0) return 0.0;
  return max * std::pow(1.0 - std::exp(-k * age), p);
}
}  // namespace

double Species::height_at(double age) const { return chapman_richards(height_max, k, p, age); }
double Species::crown_radius_at(double age) const { return chapman_richards(crown_radius_max, k, p, age); }

int SpeciesCatalogue::find(const std::string& id) const {
  for (std::size_t i = 0; i < species.size(); ++i)
    if (species[i].id == id) return static_cast<int>(i);
  return -1;
}

SpeciesCatalogue parse_species(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object() || !doc.contains("species") || !doc["species"].is_array() || doc["species"].empty())
    throw InputError(where, "a species catalogue needs a non-empty \"species\" array");
  SpeciesCatalogue cat;
  for (std::size_t i = 0; i < doc["species"].size(); ++i) {
    const nlohmann::json& j = doc["species"][i];
    const std::string w = where + ": species " + std::to_string(i);
    try {
      Species s;
      s.id = j.at("id").get<std::string>();
      s.name = j.value("name", s.id);
      s.common = j.value("common", "");
      const std::string kind = j.at("kind").get<std::string>();
      if (kind != "tree" && kind != "shrub") throw InputError(w, "kind must be \"tree\" or \"shrub\", not '" + kind + "'");
      s.tree = kind == "tree";
      s.height_max = j.at("height_max").get<double>();
      s.crown_radius_max = j.at("crown_radius_max").get<double>();
      s.k = j.at("k").get<double>();
      s.p = j.value("p", 1.0);
      if (j.contains("colour")) s.colour = j["colour"].get<std::array<int, 3>>();
      if (!(s.height_max > 0 && s.crown_radius_max > 0 && s.k > 0 && s.p > 0))
        throw InputError(w, "height_max, crown_radius_max, k and p must be positive");
      if (cat.find(s.id) >= 0) throw InputError(w, "duplicate species id '" + s.id + "'");
      for (auto it = j.begin(); it != j.end(); ++it) {
        static const char* known[] = {"id", "name", "common", "kind", "height_max", "crown_radius_max", "k", "p", "colour"};
        bool is_known = false;
        for (const char* k : known) is_known = is_known || it.key() == k;
        if (!is_known) s.extra[it.key()] = it.value();
      }
      cat.species.push_back(std::move(s));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(w, std::string("malformed species entry: ") + e.what());
    }
  }
  return cat;
}

SpeciesCatalogue load_species(const std::string& path) { return parse_species(io::read_json_file(path), path); }

}  // namespace gf::ppm
