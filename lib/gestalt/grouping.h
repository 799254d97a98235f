// The whole grouping pipeline of gestalt-group (thesis ch. 3) as one call,
// so that other tools can re-run it in memory: descriptors, the proximity
// graph G, candidate groups, visibility A(p), A(p, g) and dominance tau-bar,
// the energy of eq. 3.8 and its alpha-expansion, the final groups.
//
// Input: a model of at least two elements (metres, z up). Randomness: the
// descriptors and the proximity graph draw, in that order, from one
// gf::Rng(seed); ray casting uses derive_seed(seed, "visibility"). The same
// model, options and seed give the same Grouping whatever the thread count.
// With visibility = false no ray is cast: the visibility and dominance
// vectors stay empty (the energy reads them as 0) and every A and tau-bar
// the result reports is 0.
// Errors: a model with fewer than two elements throws InputError naming
// model.source; the stages throw InputError on inconsistent input.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/progress.h"
#include "gestalt/candidates.h"
#include "gestalt/energy.h"
#include "gestalt/graph_cut.h"
#include "gestalt/proximity.h"
#include "gestalt/settings.h"
#include "mesh/descriptors.h"
#include "mesh/model.h"

namespace gf::gestalt {

struct GroupingOptions {
  GroupingSettings settings;  // method settings (settings.h); candidates.t_p <= 0: the relative default
  bool visibility = true;     // false: no ray casting, every A and tau-bar 0
  std::uint64_t seed = 1;     // the run's seed (--seed)
  // Called as each stage ends ("descriptors", "proximity graph", "element
  // visibility" (with visibility), "candidates", "visibility", "energy",
  // "alpha-expansion", "final groups"): a hook for timing and memory figures;
  // empty = none. It cannot change the result.
  std::function<void(const char* stage)> stage_done;
};

struct Grouping {
  // The settings as used: candidates.t_p resolved (= t_p), energy.smoothness_scale = t_p,
  // visibility.seed = derive_seed(seed, "visibility").
  GroupingSettings settings;
  bool visibility = true;
  std::uint64_t seed = 1;

  std::vector<mesh::Descriptor> descriptors;  // per element
  std::vector<ProximityEdge> edges;           // G
  std::vector<CandidateGroup> candidates;
  double t_p = 0;  // proximity threshold used, metres

  // Empty without visibility. A(p) with p alone, per element; A(p, g) per
  // candidate, per member in `elements` order; tau-bar per candidate.
  std::vector<double> visibility_alone;
  std::vector<Vec3> facing;  // per element, where it is seen from (element_visibility); empty without visibility
  std::vector<std::vector<double>> visibility_in_group;
  std::vector<double> candidate_dominance;

  GroupingEnergy energy;    // eq. 3.8; change its data costs and cut again to re-group
  LabelingResult labeling;  // alpha_expansion(energy.problem)
  std::vector<FinalGroup> groups;
  // tau-bar per final group: the candidate's when the group kept all its
  // members, else measured for the members kept; 0 without visibility.
  std::vector<double> group_dominance;
  std::vector<std::int32_t> group_of;  // per element: index into groups, -1 = in no group
  std::vector<double>
      element_visibility;  // per element: A(p) with p's final group (alone if none); 0 without visibility
};

Grouping group_model(const mesh::Model& model, const GroupingOptions& options, Progress& progress);

// A(p, g) for every member of every candidate, in `elements` order: the
// candidates packed greedily into layers of disjoint ones, one
// element_visibility call per layer.
std::vector<std::vector<double>> visibility_in_groups(const mesh::Model& model,
                                                      const std::vector<CandidateGroup>& candidates,
                                                      const VisibilityOptions& options, Progress& progress);

}  // namespace gf::gestalt
