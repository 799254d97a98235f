// The species catalogue (configs/species.json): trees and shrubs with their
// size at age. Sizes follow a Chapman-Richards curve,
//   size(age) = max * (1 - exp(-k * age))^p,
// for height and crown radius, metres, age in years.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gf::ppm {

struct Species {
  std::string id;      // "tilia_cordata"
  std::string name;    // "Tilia cordata"
  std::string common;  // "small-leaved lime"
  bool tree = true;    // tree or shrub
  double height_max = 20.0;
  double crown_radius_max = 5.0;
  double k = 0.05;
  double p = 1.0;
  std::array<int, 3> colour{0, 128, 0};  // RGB, for previews
  nlohmann::json extra;                  // any further members (growth parameters)
  std::string where;                     // "file: species 3 (id 'x')", for messages

  double height_at(double age) const;
  double crown_radius_at(double age) const;
};

struct SpeciesCatalogue {
  std::vector<Species> species;
  int find(const std::string& id) const;  // index or -1
};

// Largest sizes a species may give, metres.
inline constexpr double kMaxSpeciesHeight = 150.0;
inline constexpr double kMaxSpeciesCrownRadius = 50.0;

// Parses a catalogue; `where` names the file in messages. Requires at least
// one species, unique non-empty string ids, kind "tree" or "shrub",
// height_max in (0, 150], crown_radius_max in (0, 50], k in (0, 10], p in
// (0, 20] (default 1), colour [R, G, B] of whole numbers in [0, 255];
// InputError naming the file, the species and the member otherwise.
SpeciesCatalogue parse_species(const nlohmann::json& doc, const std::string& where);
SpeciesCatalogue load_species(const std::string& path);

}  // namespace gf::ppm
