// The conflict-resolution energy of gestalt-group (thesis 3.4.3, eq. 3.8):
//
//   E(f) = sum_p (1 - A(p, f_p)) D(p, f_p) + sum_{(p,q) in G} V_pq [f_p != f_q] + sum_l (1 - tau-bar_l) h_l delta_l(f)
//
// built as a gestalt::LabelingProblem for alpha_expansion (graph_cut.h). The
// thesis' exact D, V and h are in a supplement we do not have; these are ours,
// after Takahashi et al. (CGF 2024), adapted to 3D (SPEC §3):
//
// Sites: the elements that belong to at least one candidate. An element in no
//   candidate is alone whatever the labeling (its edges to sites cost the same
//   for every labeling and are left out).
// Labels: the candidates (0..C-1), then one singleton label per site
//   (C + s = "site s is in no group").
// Data cost, p in g:
//   D(p, g) = extent(p, g) + lambda_type (1 - s(p, g)) + c_type
//   extent(p, g) = 1 - S(box(g \ p)) / S(box(g)): how much p enlarges g's box.
//     S = surface area of an upright box (z kept, turned about z to the
//     principal horizontal direction of the members' points, closed-form 2x2
//     PCA; buildings stand upright), so that flat groups (a facade's windows)
//     have a meaningful size where a volume would be 0. 0 when p is inside
//     the box of the others, up to 1 for an element that makes the box.
//   Repetition allowance (similarity and regularity groups): extent(p, g)
//     is lowered by r e(p) / m, m = |g|, floored at 0. 1/m is the share of
//     the box one member of m evenly spread like parts is expected to add;
//     e(p) = (s(p, g) - t_s) / (1 - t_s) clamped to [0, 1] is the evidence
//     of repetition (1 for exact copies, 0 at the similarity threshold).
//     Every member of a pair makes the pair's box (extent about 0.6 for two
//     balconies a storey apart), so without it no pair, and few stacks of
//     three, could ever pay for its label; with it an exact pair does and a
//     pair barely alike does not (Gestalt similarity as evidence that must
//     pay for a group, thesis 3.4.3; the extent is our stand-in for the
//     proximity term of Takahashi et al.). Larger groups change little:
//     their inner members pay no extent, and an outlier far beyond the
//     others still pays nearly all of its enlargement.
//   s(p, g) = mean mesh::descriptor_similarity of p to the other members (up
//     to 128 evenly spread ones): an unlike element (a wall among windows)
//     pays even where it does not enlarge the box.
//   lambda_type: 1 for similarity and regularity groups, 0.5 for proximity
//     groups (they gather unlike parts by design).
//   c_type: 0 regularity, 0.05 similarity, 0.1 proximity per element: the more
//     specific principle wins ties (a grid's windows form both a similarity and
//     a regularity group).
//   D(p, g) = +infinity for p not in g; D(p, singleton of p) = d0 (0.5).
//   Only the allowed costs are stored (graph_cut.h's rows): per site its
//   candidates and its singleton, so the table holds the sum of the candidate
//   sizes + the number of sites, not sites x labels.
// Visibility weight (eq. 3.8): D is multiplied by a_floor + (1 - a_floor)(1 - A),
//   A = A(p, g) = element visibility with g as p's group (A(p) with p alone for
//   its singleton); a_floor = 0.25 keeps the geometric evidence when an element
//   is fully visible (plain (1 - A) would make every label free there).
// Smoothness: V_pq = w s_pq / (1 + d_pq / scale) on proximity edges whose ends
//   take different labels, d_pq the edge's Hausdorff distance (metres), s_pq
//   the descriptor similarity of p and q (contrast-sensitive, as in image
//   segmentation: parting a wall from its windows is cheap, cutting a row of
//   like windows is not).
// Label costs: h_g = h0 (1 - tau-bar_g) for a candidate, h_single for each
//   singleton label.
//
// Bad input (sizes that do not match, element ids out of range, visibility or
// dominance outside [0, 1] or NaN) throws InputError.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gestalt/candidates.h"
#include "gestalt/graph_cut.h"
#include "gestalt/proximity.h"
#include "mesh/descriptors.h"

namespace gf::gestalt {

struct EnergyOptions {
  double singleton_cost = 0.5;             // d0: D(p, p's singleton)
  double visibility_floor = 0.25;          // a_floor of the visibility weight, in [0, 1]
  double proximity_dissimilarity = 0.5;    // lambda for proximity groups (similarity/regularity: 1)
  double type_cost[3] = {0.1, 0.05, 0.0};  // c_type per element: proximity, similarity, regularity
  double smoothness = 0.2;                 // w
  double smoothness_scale = 1.0;           // metres; the tool passes t_p
  double group_cost = 1.0;                 // h0
  double singleton_label_cost = 0.1;       // h_single
  double repetition_allowance = 1.0;       // r of the extent's repetition allowance (0: none)
  double evidence_from = 0.9;              // similarity where repetition evidence starts; the tool passes t_s
  mesh::SimilarityWeights weights{};
};

struct EnergyInput {
  // Per element: the points its extent is measured by (its vertices), metres.
  std::span<const std::vector<Vec3>> points;
  std::span<const mesh::Descriptor> descriptors;  // per element
  std::span<const ProximityEdge> edges;
  std::span<const CandidateGroup> candidates;
  // A(p) with p alone, per element; empty = 0 for all.
  std::span<const double> visibility_alone;
  // A(p, g) per candidate, per member in `elements` order; empty = visibility_alone.
  std::span<const std::vector<double>> visibility_in_group;
  std::span<const double> dominance;  // tau-bar per candidate; empty = 0 for all
};

struct GroupingEnergy {
  LabelingProblem problem;
  std::size_t candidates = 0;               // labels 0..candidates-1 are the candidates
  std::vector<std::uint32_t> site_element;  // site -> element id
  std::vector<std::int32_t> element_site;   // element -> site, -1 = in no candidate

  // The candidate a label stands for, -1 for a singleton.
  std::int32_t label_candidate(std::uint32_t label) const {
    return label < candidates ? static_cast<std::int32_t>(label) : -1;
  }
};

// The labeling problem of eq. 3.8 (see above for D, V, h).
GroupingEnergy grouping_energy(const EnergyInput& input, const EnergyOptions& options = {});

// The raw data cost D(p, g) (before the visibility weight) of every member
// of `g`, in `g.elements` order.
std::vector<double> member_data_costs(const CandidateGroup& g, std::span<const std::vector<Vec3>> points,
                                      std::span<const mesh::Descriptor> descriptors, const EnergyOptions& options = {});

struct FinalGroup {
  std::uint32_t candidate = 0;          // the label's candidate
  std::vector<std::uint32_t> elements;  // sorted element ids that took the label
  double cost = 0;                      // its label cost + its members' weighted data costs
};

// Groups of a labeling: candidates taken by at least two elements, by
// candidate index. A candidate label kept by one element is no group.
std::vector<FinalGroup> final_groups(const GroupingEnergy& energy, const std::vector<std::uint32_t>& labels);

// A candidate's label cost plus its members' weighted data costs: what the
// group costs if every member takes it.
double candidate_cost(const GroupingEnergy& energy, std::uint32_t candidate);

}  // namespace gf::gestalt
