// The method settings of gestalt-group in one place, and how a --config
// file and a --camera file change them.
//
// --config FILE: a JSON object; every key is optional, unknown keys and
// values out of range are errors (InputError naming the key):
//   {"proximity":  {"k": 6, "samples": 256},
//    "candidates": {"t_p": 0, "t_p_relative": 0.03, "t_p_element": 1.0, "t_s": 0.9,
//                   "t_l": 0.15, "t_angle": 0.15, "min_size": 2, "similarity_k": 8, "like_k": 8,
//                   "t_facing": 0.785398, "t_plane": 0.785398, "facing_min": 0.35, "max_gap": 1,
//                   "region_host": 0.5, "region_depth": 0.3, "region_size_octaves": 1.5,
//                   "region_size_step": 1.0,
//                   "region_angle": 0.35},
//    "similarity": {"d2": 0.5, "ratios": 0.3, "size": 0.2},
//    "energy":     {"singleton_cost": 0.5, "visibility_floor": 0.25,
//                   "proximity_dissimilarity": 0.5, "type_cost": [0.1, 0.05, 0.0],
//                   "smoothness": 0.2, "group_cost": 1.0, "singleton_label_cost": 0.1,
//                   "repetition_allowance": 1.0},
//    "visibility": {"views": 64, "resolution": 256, "rays_per_element": 256, "layer_depth": 0,
//                   "eye_height": 1.6}}
// The values shown are the defaults (candidates.h, energy.h, visibility.h
// say what each means). "similarity" sets the descriptor weights of both
// the similarity groups and the energy's similarity term.
//
// --camera FILE: {"position": [x, y, z], "target": [x, y, z]} or
// {"direction": [x, y, z]} (the way the camera looks), in the frame of the
// output's centroids (metres, z up). Group dominance is then measured from
// that one direction (thesis 3.7.3).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "gestalt/candidates.h"
#include "gestalt/energy.h"
#include "gestalt/proximity.h"
#include "gestalt/visibility.h"

namespace gf::gestalt {

struct GroupingSettings {
  ProximityOptions proximity;
  CandidateOptions candidates;
  EnergyOptions energy;
  VisibilityOptions visibility;
};

// Applies a --config document; `where` names it in errors.
void apply_grouping_config(const nlohmann::json& doc, const std::string& where, GroupingSettings& settings);

// Sets visibility.has_camera and camera_direction from a --camera document.
void apply_camera(const nlohmann::json& doc, const std::string& where, VisibilityOptions& visibility);

}  // namespace gf::gestalt
