#include "ppm/presets.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace gf::ppm {

using Json = nlohmann::json;

namespace {
// A JSON value for a message, cut short.
std::string shown(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

}  // namespace

bool is_zone(const std::string& name) {
  return std::find(zone_names.begin(), zone_names.end(), name) != zone_names.end();
}

ParamPatch parse_param_patch(const Json& value, const std::string& where) {
  if (!value.is_object()) throw InputError(where, "\"ppm\" must be an object of parameter values");
  ParamPatch patch;
  for (auto it = value.begin(); it != value.end(); ++it) {
    const auto p = param_from_name(it.key());
    if (!p) throw InputError(where, "unknown parameter '" + it.key() + "' (Table 5.1 names: mu, sigma, tau, ...)");
    if (!it.value().is_number()) throw InputError(where, "parameter " + it.key() + " must be a number");
    const double v = it.value().get<double>();
    if (const std::string problem = param_range_problem(*p, v); !problem.empty()) throw InputError(where, problem);
    patch[*p] = v;
  }
  return patch;
}

namespace {

constexpr double kMaxClearance = 100.0;  // m, any envelope clearance

Layer parse_one_layer(const Json& v, const std::string& where) {
  Layer layer;
  std::string name;
  if (v.is_string()) {
    name = v.get<std::string>();
  } else if (v.is_object() && v.contains("strategy") && v["strategy"].is_string()) {
    name = v["strategy"].get<std::string>();
    for (auto it = v.begin(); it != v.end(); ++it)
      if (it.key() != "strategy" && it.key() != "ppm" && it.key() != "about")
        throw InputError(where, "unknown member '" + it.key() + "' of a layer (strategy, ppm)");
    if (v.contains("ppm")) layer.patch = parse_param_patch(v["ppm"], where);
  } else {
    throw InputError(where, "a layer is a strategy name or an object {\"strategy\": name, \"ppm\": {...}}");
  }
  const auto s = strategy_from_name(name);
  if (!s)
    throw InputError(where,
                     "unknown strategy '" + name + "' (random, boundary, cluster, equidistant, single, regular)");
  layer.strategy = *s;
  return layer;
}

Envelope parse_envelope(const Json& v, Envelope env, const std::string& where) {
  if (!v.is_object()) throw InputError(where, "\"envelope\" must be an object");
  for (auto it = v.begin(); it != v.end(); ++it) {
    double* field = it.key() == "walls"      ? &env.walls
                    : it.key() == "doors"    ? &env.doors
                    : it.key() == "windows"  ? &env.windows
                    : it.key() == "lot_edge" ? &env.lot_edge
                                             : nullptr;
    if (!field)
      throw InputError(where, "unknown envelope clearance '" + it.key() + "' (walls, doors, windows, lot_edge)");
    const double d = it.value().is_number() ? it.value().get<double>() : -1.0;
    if (!(d >= 0.0 && d <= kMaxClearance))
      throw InputError(where,
                       "envelope." + it.key() + " must be a number of metres in [0, 100], not " + shown(it.value()));
    *field = d;
  }
  return env;
}

// Members of a zone (and of "defaults") in a presets document.
void check_zone_json(const Json& z, const std::string& where) {
  if (!z.is_object()) throw InputError(where, "must be an object (layers, ppm, envelope, species)");
  for (auto it = z.begin(); it != z.end(); ++it) {
    const std::string& k = it.key();
    if (k != "layers" && k != "ppm" && k != "envelope" && k != "species" && k != "about")
      throw InputError(where, "unknown member '" + k + "' (layers, ppm, envelope, species)");
  }
  if (z.contains("layers")) parse_layers(z["layers"], where);
  if (z.contains("ppm")) parse_param_patch(z["ppm"], where);
  if (z.contains("envelope")) parse_envelope(z["envelope"], Envelope{}, where);
  if (z.contains("species")) {
    const Json& s = z["species"];
    if (!s.is_array()) throw InputError(where, "\"species\" must be a list of species ids");
    for (const Json& id : s)
      if (!id.is_string()) throw InputError(where, "\"species\" must be a list of species ids, not " + shown(id));
  }
}

// The structure of a presets document (built-in or --config): an object of
// "defaults", "zones" (known zone names) and "about", each zone as above.
void check_presets_json(const Json& doc, const std::string& where) {
  if (!doc.is_object()) throw InputError(where, "a presets file must be a JSON object");
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key() != "defaults" && it.key() != "zones" && it.key() != "about")
      throw InputError(where, "unknown member '" + it.key() + "' (defaults, zones)");
  if (doc.contains("defaults")) check_zone_json(doc["defaults"], where + ": defaults");
  if (doc.contains("zones")) {
    const Json& zones = doc["zones"];
    if (!zones.is_object()) throw InputError(where, "\"zones\" must be an object of zone settings");
    for (auto it = zones.begin(); it != zones.end(); ++it) {
      if (!is_zone(it.key()))
        throw InputError(where, "unknown zone '" + it.key() + "' (residential, commercial, industrial, street, other)");
      check_zone_json(it.value(), where + ": zone " + it.key());
    }
  }
}

// Applies one --set to the merged JSON document.
void apply_set(Json& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size())
    throw UsageError("--set " + assignment, "expected NAME=VALUE");
  std::string name = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> zones;
  const auto dot = name.find('.');
  if (dot != std::string::npos && is_zone(name.substr(0, dot))) {
    zones.push_back(name.substr(0, dot));
    name = name.substr(dot + 1);
  } else {
    zones.assign(zone_names.begin(), zone_names.end());
  }
  auto zone_json = [&](const std::string& z) -> Json& { return doc["zones"][z]; };
  if (name == "strategy") {
    Json layers = Json::array();
    std::size_t start = 0;
    while (start <= value.size()) {
      const auto comma = value.find(',', start);
      layers.push_back(value.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    for (const std::string& z : zones) zone_json(z)["layers"] = layers;
    return;
  }
  char* end = nullptr;
  const double number = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0') throw UsageError("--set " + assignment, "'" + value + "' is not a number");
  if (!std::isfinite(number)) throw UsageError("--set " + assignment, "'" + value + "' is not a finite number");
  if (name.rfind("envelope.", 0) == 0) {
    const std::string what = name.substr(9);
    if (what != "walls" && what != "doors" && what != "windows" && what != "lot_edge")
      throw UsageError("--set " + assignment,
                       "unknown envelope clearance '" + what + "' (walls, doors, windows, lot_edge)");
    if (!(number >= 0.0 && number <= kMaxClearance))
      throw UsageError("--set " + assignment, name + " must be a number of metres in [0, 100]");
    for (const std::string& z : zones) zone_json(z)["envelope"][what] = number;
    return;
  }
  const auto p = param_from_name(name);
  if (!p) throw UsageError("--set " + assignment, "unknown setting '" + name + "'");
  if (const std::string problem = param_range_problem(*p, number); !problem.empty())
    throw UsageError("--set " + assignment, problem);
  for (const std::string& z : zones) {
    Json& zj = zone_json(z);
    zj["ppm"][name] = number;
    // A --set holds in every layer: drop layer-level values of the same name.
    if (zj.contains("layers") && zj["layers"].is_array())
      for (Json& l : zj["layers"])
        if (l.is_object() && l.contains("ppm") && l["ppm"].is_object()) l["ppm"].erase(name);
  }
}

}  // namespace

std::vector<Layer> parse_layers(const Json& value, const std::string& where) {
  std::vector<Layer> layers;
  if (value.is_array()) {
    if (value.empty()) throw InputError(where, "strategy list is empty");
    for (const Json& v : value) layers.push_back(parse_one_layer(v, where));
  } else {
    layers.push_back(parse_one_layer(value, where));
  }
  return layers;
}

Presets make_presets(const Json& builtin, const Json* user, const std::string& user_where,
                     const std::vector<std::string>& sets, const std::string& builtin_where) {
  check_presets_json(builtin, builtin_where);
  if (user) check_presets_json(*user, user_where);
  Json doc = builtin;
  if (user) doc.merge_patch(*user);
  // Zones inherit the defaults member by member before --set is applied.
  const Json defaults = doc.value("defaults", Json::object());
  if (!doc.contains("zones")) doc["zones"] = Json::object();
  for (const char* z : zone_names) {
    Json zone = defaults;
    if (doc["zones"].contains(z)) {
      zone.merge_patch(doc["zones"][z]);
      // A zone's layer list replaces the default one whole.
      if (doc["zones"][z].contains("layers")) zone["layers"] = doc["zones"][z]["layers"];
    }
    doc["zones"][z] = zone;
  }
  for (const std::string& s : sets) apply_set(doc, s);

  Presets presets;
  for (const char* z : zone_names) {
    const Json& zj = doc["zones"][z];
    const std::string where = (user ? user_where : builtin_where) + ": zone " + z;
    ZoneSettings settings;
    const ParamPatch patch = parse_param_patch(zj.value("ppm", Json::object()), where);
    for (Param p : all_params()) {
      if (!patch[p]) throw InputError(where, std::string("parameter ") + param_info(p).name + " has no value");
      settings.params[p] = *patch[p];
    }
    settings.layers = parse_layers(zj.value("layers", Json::array({"random"})), where);
    settings.envelope = parse_envelope(zj.value("envelope", Json::object()), Envelope{}, where);
    if (zj.contains("species")) {
      if (!zj["species"].is_array()) throw InputError(where, "\"species\" must be a list of species ids");
      for (const Json& s : zj["species"]) {
        if (!s.is_string()) throw InputError(where, "\"species\" must be a list of species ids, not " + shown(s));
        settings.species.push_back(s.get<std::string>());
      }
    }
    presets.zones[z] = std::move(settings);
  }
  return presets;
}

}  // namespace gf::ppm
