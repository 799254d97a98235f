// SPDX-License-Identifier: GPL-3.0-or-later
// Eq. 3.9: the picked group wins the cut; see intent.h.
#include "gestalt/intent.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "gestalt/settings.h"

namespace gf::gestalt {

GroupingOptions grouping_options_of(const GroupsFile& file) {
  const nlohmann::json& p = file.raw.at("parameters");
  nlohmann::json config = {
      {"proximity", {{"k", p.value("k", 6)}, {"samples", p.value("proximity_samples", 256)}}},
      {"candidates",
       {{"t_p", p.value("t_p", 0.0)},
        {"t_s", p.value("t_s", 0.9)},
        {"t_l", p.value("t_l", 0.15)},
        {"t_angle", p.value("t_angle", 0.15)}}},
      {"visibility", {{"views", p.value("views", 64)}, {"rays_per_element", p.value("rays", 256)}}}};
  if (p.contains("energy")) {
    nlohmann::json e = p.at("energy");
    for (const char* key : {"smoothness_scale", "total", "sweeps"}) e.erase(key);
    config["energy"] = e;
  }
  GroupingOptions o;
  apply_grouping_config(config, "groups file", o.settings);
  if (file.parameters.has_camera) {
    o.settings.visibility.has_camera = true;
    for (int k = 0; k < 3; ++k) o.settings.visibility.camera_direction[k] = file.parameters.camera[k];
  }
  o.visibility = file.parameters.visibility;
  o.seed = file.raw.contains("generator") ? file.raw.at("generator").value("seed", std::uint64_t{1}) : 1;
  return o;
}

Favoured favour_candidate(const GroupingEnergy& energy, const LabelingResult& start, std::uint32_t candidate,
                          double weight) {
  if (candidate >= energy.candidates) throw InputError("", "there is no candidate " + std::to_string(candidate));
  GroupingEnergy e = energy;
  LabelingProblem& pb = e.problem;
  Favoured out;
  for (std::size_t s = 0; s < pb.sites; ++s) {
    double* own = pb.find_cost(s, candidate);
    if (!own || !std::isfinite(*own)) continue;  // not a member
    ++out.members;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = pb.row_begin[s]; i < pb.row_begin[s + 1]; ++i)
      if (pb.row_labels[i] != candidate && std::isfinite(pb.row_costs[i])) best = std::min(best, pb.row_costs[i]);
    if (std::isfinite(best)) *own = std::min(*own, weight * best);  // never dearer than it was
  }
  // A picked group pays no label cost (SPEC 3, after Takahashi et al. 2024:
  // a lower label cost for user-picked groups).
  if (candidate < pb.label_cost.size()) pb.label_cost[candidate] = 0;
  LabelingOptions lo;
  lo.initial = start.label;
  out.labeling = alpha_expansion(pb, lo);
  for (std::size_t s = 0; s < pb.sites; ++s)
    if (out.labeling.label[s] == candidate && std::isfinite(energy.problem.cost(s, candidate))) ++out.members_won;
  out.won = out.members > 0 && out.members_won == out.members;
  out.groups = final_groups(e, out.labeling.label);
  return out;
}

}  // namespace gf::gestalt
