// Why a group won (gestalt-group --report, --explain): for each final group
// of a grouping, the terms of eq. 3.8 it stands on, read back from the
// energy that was cut (energy.h):
// - h: its label cost; D: its members' data costs (visibility-weighted, as
//   the cut saw them); V: the Potts weights of the proximity edges inside it
//   (paid if it were split) and across its border (paid now);
// - tau-bar, its dominance;
// - per member, the runner-up label: the cheapest other label that member
//   may take (another candidate holding it, or its singleton), with its D;
// - dissolve: the energy change if every member took its singleton label
//   instead (the rest unchanged). A group the cut keeps has dissolve >= 0 up
//   to the 2-approximation of alpha-expansion; its parts say where the
//   saving comes from (data, smoothness, label costs).
// Deterministic; numbers rounded to 6 decimals.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "gestalt/grouping.h"
#include "mesh/model.h"

namespace gf::gestalt {

// {"energy": {...}, "groups": [one object per final group, by index]}.
nlohmann::json explain_groups(const mesh::Model& model, const Grouping& grouping);

// One group's entry of explain_groups as lines a person reads.
std::string explain_text(const nlohmann::json& group);

}  // namespace gf::gestalt
