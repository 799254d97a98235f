// Transfer (thesis 3.5.2): once a group has been abstracted, configurations
// like it elsewhere in the model get the same operation.
//
// A configuration is the group's members with the minimum spanning tree of
// the proximity-graph edges among them (gestalt/proximity.h; the k-nearest
// graph's farther edges depend on ties, the tree's do not). Like
// configurations are found by subgraph monomorphism, Boost's
// vf2_subgraph_mono (Cordella, Foggia, Sansone and Vento, VF2, IEEE TPAMI
// 26(10), 2004): members match elements whose mesh::descriptor_similarity
// exceeds t_s, edges match edges whose centroid offsets agree in horizontal
// length and in |rise| (what a turn about z keeps) within t_l of their
// length. Each embedding is then
// confirmed geometrically: the best turn about z and shift (2D Procrustes
// of the centroids, z shifted by the mean) must bring every member within
// `fit` x its box diagonal of its image, and every edge's direction within
// t_angle. Matches are made disjoint greedily, by their smallest element id,
// and never touch `exclude` (the group itself, or other groups asked for).
//
// The pattern must be connected in the graph (a group split into pieces has
// no single configuration); otherwise nothing is found. The search stops
// after `max_embeddings` embeddings (symmetric patterns embed many times).
// Deterministic.
#pragma once

#include <cstdint>
#include <vector>

#include "abstraction/abstract.h"
#include "gestalt/proximity.h"
#include "mesh/descriptors.h"
#include "mesh/model.h"

namespace gf::abstraction {

using Vec3 = mesh::Vec3;

struct TransferOptions {
  double t_s = 0.9;       // descriptor similarity a member's image needs
  double t_l = 0.15;      // relative tolerance of edge lengths
  double t_angle = 0.15;  // radians, edge directions after the turn
  double fit = 0.05;      // a member's image within fit x its box diagonal after the rigid fit
  std::size_t max_embeddings = 5000;
  mesh::SimilarityWeights weights{};
};

struct Match {
  std::vector<std::uint32_t> elements;  // elements[i] plays pattern[i]
  double turn = 0;                      // radians about z, pattern -> match
  Vec3 shift{0, 0, 0};                  // metres, after the turn about the origin
};

std::vector<Match> like_configurations(const std::vector<mesh::Descriptor>& descriptors,
                                       const std::vector<gestalt::ProximityEdge>& edges,
                                       const std::vector<std::uint32_t>& pattern,
                                       const std::vector<std::uint32_t>& exclude, const TransferOptions& options = {});

// `g` (whose members are `pattern`, sorted) carried to a match: members and
// lattice order mapped, cells kept, lattice steps turned; named
// "<g's name>.t<index>", dominance g's.
Group transferred_group(const Group& g, const std::vector<std::uint32_t>& pattern, const Match& match,
                        std::size_t index);

}  // namespace gf::abstraction
