#include "ppm/species.h"

#include <cmath>
#include <cstdio>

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

namespace {

// A JSON value for a message, cut short.
std::string shown(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

// A number member of a species entry in (lo, hi]; `fallback` when absent.
double number_in(const nlohmann::json& j, const char* key, double lo, double hi, const std::string& where,
                 const double* fallback = nullptr) {
  if (!j.contains(key)) {
    if (fallback) return *fallback;
    throw InputError(where, std::string("\"") + key + "\" is missing");
  }
  const nlohmann::json& v = j[key];
  const double x = v.is_number() ? v.get<double>() : std::nan("");
  if (!(x > lo && x <= hi)) {
    char range[64];
    std::snprintf(range, sizeof range, "(%g, %g]", lo, hi);
    throw InputError(where, std::string("\"") + key + "\" must be a number in " + range + ", not " + shown(v));
  }
  return x;
}

std::string string_member(const nlohmann::json& j, const char* key, const std::string& where, bool required,
                          const std::string& fallback = "") {
  if (!j.contains(key)) {
    if (required) throw InputError(where, std::string("\"") + key + "\" is missing");
    return fallback;
  }
  if (!j[key].is_string())
    throw InputError(where, std::string("\"") + key + "\" must be a string, not " + shown(j[key]));
  return j[key].get<std::string>();
}

}  // namespace

SpeciesCatalogue parse_species(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object() || !doc.contains("species") || !doc["species"].is_array() || doc["species"].empty())
    throw InputError(where, "a species catalogue needs a non-empty \"species\" array");
  SpeciesCatalogue cat;
  for (std::size_t i = 0; i < doc["species"].size(); ++i) {
    const nlohmann::json& j = doc["species"][i];
    std::string w = where + ": species " + std::to_string(i);
    if (!j.is_object()) throw InputError(w, "a species must be an object");
    Species s;
    s.id = string_member(j, "id", w, true);
    if (s.id.empty()) throw InputError(w, "\"id\" is empty");
    w += " (id '" + s.id + "')";
    s.where = w;
    s.name = string_member(j, "name", w, false, s.id);
    s.common = string_member(j, "common", w, false);
    const std::string kind = string_member(j, "kind", w, true);
    if (kind != "tree" && kind != "shrub")
      throw InputError(w, "kind must be \"tree\" or \"shrub\", not '" + kind + "'");
    s.tree = kind == "tree";
    s.height_max = number_in(j, "height_max", 0.0, kMaxSpeciesHeight, w);
    s.crown_radius_max = number_in(j, "crown_radius_max", 0.0, kMaxSpeciesCrownRadius, w);
    s.k = number_in(j, "k", 0.0, 10.0, w);
    const double one = 1.0;
    s.p = number_in(j, "p", 0.0, 20.0, w, &one);
    if (j.contains("colour")) {
      const nlohmann::json& c = j["colour"];
      bool ok = c.is_array() && c.size() == 3;
      for (std::size_t k = 0; ok && k < 3; ++k)
        ok = c[k].is_number_integer() && c[k].get<long long>() >= 0 && c[k].get<long long>() <= 255;
      if (!ok) throw InputError(w, "\"colour\" must be [R, G, B] with whole numbers in [0, 255], not " + shown(c));
      for (std::size_t k = 0; k < 3; ++k) s.colour[k] = static_cast<int>(c[k].get<long long>());
    }
    if (cat.find(s.id) >= 0) throw InputError(w, "duplicate species id '" + s.id + "'");
    for (auto it = j.begin(); it != j.end(); ++it) {
      static const char* known[] = {"id", "name", "common", "kind", "height_max", "crown_radius_max",
                                    "k",  "p",    "colour"};
      bool is_known = false;
      for (const char* k : known) is_known = is_known || it.key() == k;
      if (!is_known) s.extra[it.key()] = it.value();
    }
    cat.species.push_back(std::move(s));
  }
  return cat;
}

SpeciesCatalogue load_species(const std::string& path) { return parse_species(io::read_json_file(path), path); }

}  // namespace gf::ppm
