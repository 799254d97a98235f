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

  double height_at(double age) const;
  double crown_radius_at(double age) const;
};

struct SpeciesCatalogue {
  std::vector<Species> species;
  int find(const std::string& id) const;  // index or -1
};

// Parses a catalogue; `where` names the file in messages. Requires at least
// one species, unique ids, kind "tree" or "shrub", positive sizes.
SpeciesCatalogue parse_species(const nlohmann::json& doc, const std::string& where);
SpeciesCatalogue load_species(const std::string& path);

}  // namespace gf::ppm
