// Zone presets (configs/zones.json): for every zone the layers (ordered
// strategies), parameters, envelope clearances and optionally the species
// allowed. Precedence, lowest first: built-in file, --config FILE (merged
// member by member), --set NAME=VALUE, then a lot's own properties.
//
// --set forms:
//   mu=3                      parameter in every zone and layer
//   residential.mu=3          parameter in one zone (all its layers)
//   envelope.walls=3          clearance in every zone (walls, doors, windows, lot_edge)
//   street.envelope.doors=8   clearance in one zone
//   strategy=random,boundary  layers of every zone (comma = layered)
//   other.strategy=cluster    layers of one zone
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ppm/params.h"

namespace gf::ppm {

inline constexpr std::array<const char*, 5> zone_names = {"residential", "commercial", "industrial", "street", "other"};
bool is_zone(const std::string& name);

struct ZoneSettings {
  std::vector<Layer> layers;
  Params params;
  Envelope envelope;
  std::vector<std::string> species;  // empty = the whole catalogue
};

struct Presets {
  std::map<std::string, ZoneSettings> zones;  // one per zone name
  const ZoneSettings& zone(const std::string& name) const { return zones.at(name); }
};

// Builds the presets; `user_where` and `builtin_where` name the sources for
// messages. Both documents are checked member by member before they are
// merged: an object of "defaults" and "zones" (known zone names), each with
// "layers", "ppm" (Table 5.1 names and ranges), "envelope" (walls, doors,
// windows, lot_edge: metres in [0, 100]) and "species" (a list of ids), and
// "about" anywhere. Throws InputError naming the file, zone and member for a
// wrong type, an unknown name or an out-of-range value, UsageError for a
// malformed --set (not NAME=VALUE, an unknown name, a value that is not a
// finite number in range).
Presets make_presets(const nlohmann::json& builtin, const nlohmann::json* user, const std::string& user_where,
                     const std::vector<std::string>& sets, const std::string& builtin_where = "configs/zones.json");

// Parses a strategy value as found in lots and presets: a name, a list of
// names, or a list of {"strategy": name, "ppm": {...}} objects.
std::vector<Layer> parse_layers(const nlohmann::json& value, const std::string& where);
// Parses a {"name": number} object of Table 5.1 parameters, range-checked.
ParamPatch parse_param_patch(const nlohmann::json& value, const std::string& where);

}  // namespace gf::ppm
