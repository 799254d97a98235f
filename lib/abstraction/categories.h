// Building categories (thesis ch. 4) and what an abstraction keeps of each
// (4.5): an abstraction of a building with shops that merged the big
// ground-floor windows with the small upper ones would no longer read as
// one. The rules live in configs/building-categories.json:
//
//   keep                  part classes (balcony, roof, dormer, ground_floor)
//                         no operation may touch: they leave every group
//   split_ground_floor    no group holds parts of the ground floor and of an
//                         upper floor: groups are cut in two at the floor line
//   windows_apart_from_doors  no group holds ground-floor windows and doors
//   ground_upper_window_ratio / window_to_wall_ratio
//                         tolerances: after the abstraction the feature
//                         stays within +-tolerance (relative) of its value
//                         before; operations are undone, the last first,
//                         until it does
//   merge_two_floors      windows of two floors may merge (no constraint)
//
// Part classes come from element labels (case-insensitive substrings).
// Floors come from window z-bands: window centroids sorted by height, a new
// band where the gap exceeds max(0.8 m, half the median window height); the
// ground floor is the lowest band when it starts within 3 m of the model's
// lowest point, and its line lies halfway between it and the next band.
//
// features(): the facade features of Table 4.3 (4.2.2) a label set shows:
// footprint (2D hull of all vertices), height, floors, floor height, windows,
// windows per facade (window planes by unsigned normal within 20 degrees),
// mean window area (each window's extent in its own plane), window-to-wall
// ratio (window area / (window + wall area)), entrances (doors), balconies,
// ground/upper window-area ratio, whether the ground floor differs (that
// ratio outside [0.8, 1.25]) and the roof type (flat: every roof part within
// 10 degrees of horizontal).
//
// Bad input (InputError): an unreadable or malformed rules file, an unknown
// category, and a model whose labels show no window.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "abstraction/abstract.h"
#include "mesh/model.h"

namespace gf::abstraction {

struct CategoryRule {
  std::string code, name;
  std::vector<std::string> keep;
  bool split_ground_floor = false, windows_apart_from_doors = false, merge_two_floors = false;
  double ground_upper_window_ratio = 0, window_to_wall_ratio = 0;  // tolerances, 0 = none
};

struct CategoryRules {
  std::map<std::string, std::vector<std::string>> classes;  // class -> label substrings
  std::map<std::string, CategoryRule> categories;           // by code
};

CategoryRules parse_category_rules(const nlohmann::json& doc, const std::string& where);

// The class of a label ("window", ..., or "" for none), first match in the
// order window, door, balcony, dormer, roof, wall.
std::string part_class(const CategoryRules& rules, const std::string& label);

struct Floors {
  std::vector<double> bands;  // centre heights of the window bands, bottom up
  bool has_ground = false;
  double ground_line = 0;  // z below which a part is on the ground floor (has_ground)
};
Floors floors_of(const mesh::Model& model, const CategoryRules& rules);

struct Features {
  double footprint = 0, height = 0, floor_height = 0, mean_window_area = 0, window_to_wall = 0, ground_upper_ratio = 0;
  int floors = 0, windows = 0, entrances = 0, balconies = 0;
  std::vector<int> windows_per_facade;  // largest first
  bool ground_floor_different = false;
  std::string roof;  // "flat", "pitched", "none"
  nlohmann::json to_json() const;
};
Features features(const mesh::Model& model, const CategoryRules& rules);

// The groups as the category allows them to be touched (keep, split and
// apart rules), for abstract_model. Groups left with fewer than two members
// go; a split group's parts keep its lattice (cells restricted) and are
// named "<name>.ground" / "<name>.upper".
std::vector<Group> constrain_groups(const mesh::Model& model, const std::vector<Group>& groups,
                                    const CategoryRules& rules, const CategoryRule& rule,
                                    std::vector<std::string>& notes);

// abstract_model under the rule's tolerances: while a tolerated feature
// leaves its band, the last operation that changed windows is undone (its
// group left out) and the model abstracted again. `notes` says what was undone.
// `reference`: the features the tolerances hold to (lod-chain: level 0's, so
// levels do not drift); null = the model's own before the abstraction.
AbstractResult abstract_in_category(const mesh::Model& model, std::vector<Group> groups, const AbstractOptions& options,
                                    const CategoryRules& rules, const CategoryRule& rule,
                                    std::vector<std::string>& notes, const Features* reference = nullptr);

}  // namespace gf::abstraction
