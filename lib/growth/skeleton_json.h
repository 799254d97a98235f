// Grown skeletons as JSON, for tools that want the branching structure
// rather than meshes:
//   {"frame": {...as given...}, "plants": [
//     {"id": "lot/0", "species": "tilia_cordata", "base": [x, y, z],
//      "nodes": [[x, y, z], ...], "parents": [-1, 0, ...],
//      "radii": [...], "leaves": [0, 1, ...]}, ...]}
// Positions are metres in the lots' frame (x east, y north, z up), rounded
// to millimetres, radii to 0.1 mm; plants in the order given; keys sorted,
// so the text is byte-stable.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "growth/skeleton.h"

namespace gf::growth {

nlohmann::json skeleton_to_json(const Skeleton& skeleton);
// The whole document; `frame` (e.g. the origin and CRS) is copied in as is.
std::string skeletons_to_json(const std::vector<const Skeleton*>& skeletons, const nlohmann::json& frame);

}  // namespace gf::growth
