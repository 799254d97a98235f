#include "ppm/presets.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"

namespace gf::ppm {

using Json = nlohmann::json;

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

Layer parse_one_layer(const Json& v, const std::string& where) {
  Layer layer;
  std::string name;
  if (v.is_string()) {
    name = v.get<std::string>();
  } else if (v.is_object() && v.contains("strategy") && v["strategy"].is_string()) {
    name = v["strategy"].get<std::string>();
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
    if (!it.value().is_number() || it.value().get<double>() < 0.0 || it.value().get<double>() > 100.0)
      throw InputError(where, "envelope." + it.key() + " must be a number of metres in [0, 100]");
    const double d = it.value().get<double>();
    if (it.key() == "walls") env.walls = d;
    else if (it.key() == "doors") env.doors = d;
    else if (it.key() == "windows") env.windows = d;
    else if (it.key() == "lot_edge") env.lot_edge = d;
    else throw InputError(where, "unknown envelope clearance '" + it.key() + "' (walls, doors, windows, lot_edge)");
  }
  return env;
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
  if (name.rfind("envelope.", 0) == 0) {
    for (const std::string& z : zones) zone_json(z)["envelope"][name.substr(9)] = number;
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
                     const std::vector<std::string>& sets) {
  Json doc = builtin;
  if (user) {
    if (!user->is_object()) throw InputError(user_where, "a config file must be a JSON object");
    for (auto it = user->begin(); it != user->end(); ++it)
      if (it.key() != "defaults" && it.key() != "zones" && it.key() != "about")
        throw InputError(user_where, "unknown member '" + it.key() + "' (defaults, zones)");
    if (user->contains("zones") && (*user)["zones"].is_object())
      for (auto it = (*user)["zones"].begin(); it != (*user)["zones"].end(); ++it)
        if (!is_zone(it.key())) throw InputError(user_where, "unknown zone '" + it.key() + "'");
    doc.merge_patch(*user);
  }
  // Zones inherit the defaults member by member before --set is applied.
  const Json defaults = doc.value("defaults", Json::object());
  for (const char* z : zone_names) {
    Json zone = defaults;
    if (doc.contains("zones") && doc["zones"].contains(z)) zone.merge_patch(doc["zones"][z]);
    // A zone's layer list replaces the default one whole.
    if (doc.contains("zones") && doc["zones"].contains(z) && doc["zones"][z].contains("layers"))
      zone["layers"] = doc["zones"][z]["layers"];
    doc["zones"][z] = zone;
  }
  for (const std::string& s : sets) apply_set(doc, s);

  Presets presets;
  for (const char* z : zone_names) {
    const Json& zj = doc["zones"][z];
    const std::string where = (user ? user_where : std::string("configs/zones.json")) + ": zone " + z;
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
      for (const Json& s : zj["species"]) settings.species.push_back(s.get<std::string>());
    }
    presets.zones[z] = std::move(settings);
  }
  return presets;
}

}  // namespace gf::ppm
