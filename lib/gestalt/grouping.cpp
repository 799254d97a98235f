// SPDX-License-Identifier: GPL-3.0-or-later
// gestalt-group's pipeline (gestalt/grouping.h). The order of the random
// draws is part of the output: descriptors, then the proximity graph, from
// one Rng(seed).
#include "gestalt/grouping.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "gestalt/visibility.h"

namespace gf::gestalt {

std::vector<std::vector<double>> visibility_in_groups(const mesh::Model& model,
                                                      const std::vector<CandidateGroup>& candidates,
                                                      const VisibilityOptions& options, Progress& progress) {
  // Members of one candidate do not block each other; the other candidates
  // of the layer block as any element does.
  const std::size_t n = model.elements.size();
  std::vector<std::vector<std::int32_t>> layers;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    std::size_t l = 0;
    for (; l < layers.size(); ++l)
      if (std::all_of(candidates[c].elements.begin(), candidates[c].elements.end(),
                      [&](std::uint32_t e) { return layers[l][e] < 0; }))
        break;
    if (l == layers.size()) layers.emplace_back(n, -1);
    for (std::uint32_t e : candidates[c].elements) layers[l][e] = static_cast<std::int32_t>(c);
  }
  std::vector<std::vector<double>> a(candidates.size());
  for (const auto& group_of : layers) {
    const std::vector<double> v = element_visibility(model, group_of, options, progress);
    for (std::size_t e = 0; e < n; ++e)
      if (group_of[e] >= 0) a[static_cast<std::size_t>(group_of[e])].push_back(v[e]);
  }
  return a;  // members in increasing id order = `elements` order
}

Grouping group_model(const mesh::Model& model, const GroupingOptions& options, Progress& progress) {
  const std::size_t n = model.elements.size();
  if (n < 2) throw InputError(model.source, "has " + std::to_string(n) + " element: nothing to group");
  Grouping g;
  g.settings = options.settings;
  g.visibility = options.visibility;
  g.seed = options.seed;

  const auto done = [&](const char* stage) {
    if (options.stage_done) options.stage_done(stage);
  };

  Rng rng(options.seed);
  progress.begin("descriptors", n);
  g.descriptors = mesh::describe_all(model, rng, {}, [&] { progress.advance(); });
  progress.finish();
  done("descriptors");
  g.edges = proximity_graph(model, g.descriptors, g.settings.proximity, rng);
  done("proximity graph");
  g.t_p = proximity_threshold(g.descriptors, g.settings.candidates);
  g.settings.candidates.t_p = g.t_p;
  VisibilityOptions& vo = g.settings.visibility;
  vo.seed = derive_seed(options.seed, "visibility");
  // A(p) alone first: its rays also say where each element is seen from,
  // which the similarity groups need (co-facing, candidates.h).
  if (g.visibility) {
    g.visibility_alone = element_visibility(model, std::vector<std::int32_t>(n, -1), vo, progress, &g.facing);
    done("element visibility");
  }
  g.candidates = candidate_groups(model, g.descriptors, g.edges, g.settings.candidates, g.facing);
  done("candidates");

  if (g.visibility) {
    g.visibility_in_group = visibility_in_groups(model, g.candidates, vo, progress);
    std::vector<std::vector<std::uint32_t>> lists;
    for (const auto& c : g.candidates) lists.push_back(c.elements);
    g.candidate_dominance = gestalt::group_dominance(model, lists, vo, progress);
  }
  done("visibility");

  std::vector<std::vector<Vec3>> points;
  points.reserve(n);
  for (const auto& e : model.elements) points.push_back(e.positions);
  g.settings.energy.smoothness_scale = g.t_p;
  g.settings.energy.evidence_from = g.settings.candidates.t_s;
  const EnergyInput ei{
      points, g.descriptors, g.edges, g.candidates, g.visibility_alone, g.visibility_in_group, g.candidate_dominance};
  g.energy = grouping_energy(ei, g.settings.energy);
  done("energy");
  g.labeling = alpha_expansion(g.energy.problem);
  done("alpha-expansion");
  g.groups = final_groups(g.energy, g.labeling.label);

  // A group that kept only some of its candidate's members is measured again.
  g.group_dominance.assign(g.groups.size(), 0.0);
  if (g.visibility) {
    std::vector<std::vector<std::uint32_t>> partial;
    std::vector<std::size_t> partial_index;
    for (std::size_t k = 0; k < g.groups.size(); ++k) {
      if (g.groups[k].elements == g.candidates[g.groups[k].candidate].elements)
        g.group_dominance[k] = g.candidate_dominance[g.groups[k].candidate];
      else
        partial.push_back(g.groups[k].elements), partial_index.push_back(k);
    }
    if (!partial.empty()) {
      const auto d = gestalt::group_dominance(model, partial, vo, progress);
      for (std::size_t i = 0; i < d.size(); ++i) g.group_dominance[partial_index[i]] = d[i];
    }
  }

  g.group_of.assign(n, -1);
  for (std::size_t k = 0; k < g.groups.size(); ++k)
    for (std::uint32_t e : g.groups[k].elements) g.group_of[e] = static_cast<std::int32_t>(k);
  // A(p) with p's final group: the value from that candidate's layer.
  g.element_visibility.assign(n, 0.0);
  for (std::size_t e = 0; e < n; ++e) {
    double a = g.visibility_alone.empty() ? 0.0 : g.visibility_alone[e];
    if (g.group_of[e] >= 0 && !g.visibility_in_group.empty()) {
      const std::uint32_t cand = g.groups[static_cast<std::size_t>(g.group_of[e])].candidate;
      const auto& members = g.candidates[cand].elements;
      const auto it = std::lower_bound(members.begin(), members.end(), static_cast<std::uint32_t>(e));
      a = g.visibility_in_group[cand][static_cast<std::size_t>(it - members.begin())];
    }
    g.element_visibility[e] = a;
  }
  done("final groups");
  return g;
}

}  // namespace gf::gestalt
