// Candidate Gestalt groups of gestalt-group (thesis 3.3): proximity,
// similarity and regularity groups found on the proximity graph G
// (gestalt/proximity.h). Candidates overlap; the graph cut picks among them.
//
// - proximity: connected components of G over edges with weight < t_p.
// - similarity: elements linked by G edges or by their `similarity_k` nearest
//   centroids, merged by complete linkage: two components join only if every
//   pair across them (up to 64 x 64 spread members for very large ones) has
//   descriptor_similarity > t_s ("a similarity between all their elements that
//   is larger than ts"), so chains window ~ big window ~ wall never form.
//   Two flat parts (least PCA spread <= 0.3 x the middle one) whose planes
//   lie more than t_plane apart (unsigned normals) are never alike, however
//   near their shape distributions: a horizontal slab (a step, a floor) and
//   an upright one (a wall) of the same proportions are no group to a
//   person (Wertheimer's similarity covers orientation; the D2 descriptor
//   does not see it).
//   Every pair must also be seen together (co-facing): where both elements
//   are flat parts on a surface (least PCA spread <= 0.3 x the middle one)
//   seen from its one side (the facing vector of element_visibility at least
//   facing_min long), their facing directions are at most t_facing apart. A
//   person sees the windows of a facade as one group and those of the back
//   facade, never in view with them, or of a gable 90 degrees round the
//   corner, as others, however alike they are (thesis 3.4: what is grouped
//   is what is perceived together). Parts that are not flat (columns,
//   houses) are seen from many sides and constrain nothing; without facing
//   vectors (no visibility) the test is off.
//   A second round then links each flat part to its `like_k` nearest flat
//   parts of about the same size (box diagonals within a quarter octave) and
//   joins, by the same complete linkage, components of at least three each:
//   the halves of a facade's row that a door parts are each other's nearest
//   like parts, while the nearest parts of all are the storey above.
// - common region (Palmer, "Common region: a new principle of perceptual
//   grouping", Cognitive Psychology 24, 1992; Wertheimer's similarity of
//   size): the thin parts (least PCA extent <= 0.3 x the middle one) seen
//   from one side that lie on one host surface, a thin part at least
//   1/region_host times their size (box diagonal), facing their way where
//   it is seen from one side (t_facing; a free-standing wall is seen from
//   both), parallel to it (region_angle), within
//   region_depth x their own diagonal of its plane and inside its outline
//   (its vertices' extremes along its two in-plane axes), but not standing
//   on the host's foot (bottom within 5 % of its diagonal of the host's
//   lowest point, z up): that is a door, an entrance read apart from the
//   facade's windows, however near their size (the door/window
//   margin: position tells them apart where likeness cannot). Hosts in one
//   plane whose boxes touch are one facade, and a facade's two sides (by
//   the parts' facing) are two regions. One similarity candidate per
//   size class of at least three parts: sorted by box diagonal, a class
//   ends where the next size is more than region_size_step above the last
//   (a gap between sizes) or region_size_octaves above the class's first.
//   A part lies in the region of the largest host that holds it. The
//   windows of one facade that differ in shape but not much in size
//   (panes, transoms, upper lights) are one group a person sees on that
//   wall, while grids whose sizes stand apart stay classes of their own;
//   what is already a similarity group is not repeated. In the energy the
//   members' likeness is then their likeness of size (energy.h).
// - regularity: inside each similarity group, a lattice o + i u + j v of the
//   centroids (eqs. 3.2, 3.3): u and v are the most common neighbour offsets
//   (v not parallel to u), elements are joined along +-u, +-v when the offset's
//   length is within t_l |u| and its direction within t_angle, and their PCA
//   frames agree (translational regularity: the rotation between consecutive
//   elements is the identity; an axis is checked only where PCA defines it).
//   o, u, v are then refit by least squares and further members of the
//   similarity group that lie within t_l min(|u|,|v|) of a free lattice point
//   inside the grid are taken in. Missing cells: so is a member at a lattice
//   point up to max_gap cells beyond the grid along u or v, the cells
//   between being empty or held by elements of another kind (a door in a row
//   of shop windows breaks the neighbour relation, not the row: Wertheimer's
//   good continuation; eq. 3.2 is checked on neighbouring cells only, so the
//   gap does not count as a spacing). A 2D lattice is ONE group (rows x
//   columns of its bounding lattice, holes allowed); a 1D one is a path.
//   Repeats on the rest of the similarity group (another facade) until
//   nothing regular is left. Regularity groups have at least
//   max(3, min_size) elements.
//
// Output is sorted by type (proximity, similarity, regularity), then by the
// smallest element id, then by size (larger first). `elements` is sorted;
// `order` (regularity) is row-major: rows bottom to top (along v), columns
// along u. Deterministic. Bad input (descriptor count, edge ids out of range)
// throws InputError.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "gestalt/proximity.h"
#include "mesh/descriptors.h"
#include "mesh/model.h"

namespace gf::gestalt {

enum class GroupType { proximity, similarity, regularity };

struct CandidateGroup {
  GroupType type = GroupType::proximity;
  std::vector<std::uint32_t> elements;  // sorted ids
  bool common_region = false;           // a similarity group of one host's like-sized parts
  // Regularity only:
  std::vector<std::uint32_t> order;       // row-major lattice order (paths: along the path)
  double spacing = 0;                     // mean centroid distance between neighbours along u, metres
  int rows = 0, columns = 0;              // bounding lattice; a path is 1 x n (n x 1 if mostly vertical)
  Vec3 step_u{0, 0, 0}, step_v{0, 0, 0};  // lattice basis (metres); step_v zero for a path
  // Per member of `order`, its [row, column] in the bounding lattice, from 0:
  // rows along v, columns along u; a path counts along u in its one row (in
  // its one column when it is n x 1). Always row < rows, column < columns.
  std::vector<std::array<int, 2>> cells;
};

// `c` cut down to `elements` (sorted, a subset of c.elements), as a final
// group that kept only some members: order and cells keep those members, in
// their order; type, spacing, rows, columns and steps stay the candidate's.
CandidateGroup restrict_group(const CandidateGroup& c, const std::vector<std::uint32_t>& elements);

struct CandidateOptions {
  double t_p = 0;  // proximity threshold, metres; <= 0: the default below
  // Default t_p: t_p_relative x the model's box diagonal, but at most
  // t_p_element x the median element's box diagonal, so that a long street
  // of many facades does not become one proximity group.
  double t_p_relative = 0.03;
  double t_p_element = 1.0;
  double t_s = 0.9;                      // similarity threshold on mesh::descriptor_similarity, in [0, 1]
  double t_l = 0.15;                     // spacing tolerance, relative to the mean spacing (eq. 3.2)
  double t_angle = 0.15;                 // radians: edge direction (eq. 3.3) and PCA-axis tolerance
  int min_size = 2;                      // smallest proximity/similarity group
  int similarity_k = 8;                  // nearest centroids linked for similarity besides G's edges
  int like_k = 8;                        // nearest like flat parts linked in the second round (0: no second round)
  double t_facing = 0.7853981633974483;  // radians: most angle between the facings of one similarity group
  double t_plane = 0.7853981633974483;   // radians: most angle between the planes of two flat parts of one (pi: off)
  double facing_min = 0.35;              // facing length from which an element counts as seen from one side
  int max_gap = 1;                       // missing lattice cells bridged beyond a regular grid (0: none)
  double region_host = 0.5;          // common region: a part's box diagonal at most this x its host's (0: no regions)
  double region_depth = 0.3;         // common region: off the host's plane by at most this x the part's diagonal
  double region_size_octaves = 1.5;  // common region: widest size class (box diagonals), octaves
  double region_size_step = 1.0;     // common region: widest step between sizes within a class, octaves
  double region_angle = 0.35;        // common region: radians between a part's plane and its host's
  mesh::SimilarityWeights weights{};
};

// The t_p actually used for `model` (resolves the relative default).
double proximity_threshold(const std::vector<mesh::Descriptor>& descriptors, const CandidateOptions& options);

// `facing`: per element where it is seen from (element_visibility's facing
// vectors), or empty: no co-facing test.
std::vector<CandidateGroup> candidate_groups(const mesh::Model& model, const std::vector<mesh::Descriptor>& descriptors,
                                             const std::vector<ProximityEdge>& edges, const CandidateOptions& options,
                                             const std::vector<Vec3>& facing = {});

const char* group_type_name(GroupType t);  // "proximity", "similarity", "regularity"

}  // namespace gf::gestalt
