// Synthetic building scenes with known groups, and the accuracy measure of a
// grouping against them (thesis 3.6.1, eq. 3.10): the ground truth that the
// gestalt-group accuracy test checks the tool on.
//
// Scenes are z up, in metres; every element is one or two closed boxes or
// prisms (12 or 8 outward-facing triangles each), named "e<id>", ids in
// order 0, 1, ... with no gaps. Kinds:
// - facade: a wall box (id 0), an r x c grid of window boxes standing on its
//   front face (y < 0), below them a ground floor of at least three wide shop
//   windows and a door; truth: the window grid (group 0) and the shop windows
//   (group 1). The wall and the door are in no group.
// - colonnade: a floor slab (id 0), a row of n column boxes on it, an
//   architrave resting on the columns (last id); truth: the columns.
// - stairs: a flight of n identical step blocks, constant rise and run, each
//   on the back edge of the one below; truth: the steps.
// - house_row: m houses in a row along x, each ONE element of a body box and
//   a gable-roof prism on it; truth: the houses.
// The harder kinds, each a failure mode seen on real models; truth is what
// a person sees from one side:
// - front_back: a box building with 1-2 rows of windows on its front and
//   the same on its back; truth: the front windows, the back windows.
// - shop_door: a row of 5-9 shop-window cells whose middle cell is a door
//   (no group), 2-3 rows of windows above; truth: the shop windows, the
//   upper windows.
// - balconies: two stacks of 2-4 balconies (slab and parapet, one element
//   each) of clearly different widths; truth: each stack.
// - twin_grids: 2-3 window grids side by side on one wall, each of its own
//   window size; truth: each grid.
// - two_sizes: one facade grid whose ground-floor windows are 5-10 %
//   taller; truth: all its windows.
// - spiral: 10-16 steps turned about a central post (no group); truth: the
//   steps.
// - portico: a flight of 3-5 steps, 4-8 round columns on it, a roof with a
//   pediment, a wall with a door behind; truth: the columns, the steps.
// - curved: a facade on an arc of 25-40 degrees, windows turned with it;
//   truth: the windows.
// - mixed_kinds: one facade with windows of three shapes but about one size
//   (wide lights with a transom above each on the ground floor, near-square
//   windows above, a column of narrow tall ones at the end); truth: all its
//   windows.
// Counts and sizes are drawn from `seed` (gf::Rng), so a seed fixes a scene
// on every platform. Noise, both zero by default:
// - jitter: each repeated element's position moves by a uniform offset in
//   [-jitter, jitter] x the grid spacing along each axis of its lattice (in
//   the wall plane, the floor plane, the run/rise plane of the stairs), and
//   each of its free sizes (not a column's height, which the slab and the
//   architrave fix) is scaled by a uniform factor in 1 +- jitter / 2.
// - missing: round(missing x count) repeated elements are removed (never the
//   wall, slab or architrave; at least 3 remain). Ids are then renumbered.
// Bad options (jitter outside [0, 0.4], missing outside [0, 0.9]) throw
// gf::UsageError.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/model.h"

namespace gf::gestalt {

enum class SceneKind {
  facade,
  colonnade,
  stairs,
  house_row,
  front_back,
  shop_door,
  balconies,
  twin_grids,
  two_sizes,
  spiral,
  portico,
  curved,
  mixed_kinds
};
inline constexpr SceneKind kSceneKinds[] = {
    SceneKind::facade,    SceneKind::colonnade, SceneKind::stairs,     SceneKind::house_row, SceneKind::front_back,
    SceneKind::shop_door, SceneKind::balconies, SceneKind::twin_grids, SceneKind::two_sizes, SceneKind::spiral,
    SceneKind::portico,   SceneKind::curved,    SceneKind::mixed_kinds};

struct SceneOptions {
  double jitter = 0.0;   // position noise, fraction of the spacing (also half of it as size noise)
  double missing = 0.0;  // fraction of the repeated elements removed
};

struct SyntheticScene {
  SceneKind kind = SceneKind::facade;
  mesh::Model model;                              // z up, metres, ids 0..n-1
  std::vector<std::vector<std::uint32_t>> truth;  // ground-truth groups, sorted element ids
};

SyntheticScene synthetic_scene(SceneKind kind, std::uint64_t seed, const SceneOptions& options = {});

const char* scene_kind_name(SceneKind kind);  // "facade", "colonnade", "stairs", "house_row"

// Enclosed volume of a closed, outward-oriented element (m^3), by the
// divergence theorem; its absolute value, so an inward mesh counts too.
double element_volume(const mesh::Element& element);

// Best-match F1 of eq. 3.10: for each truth group A, the highest
// F1 = 2PR / (P + R) over the found groups B, with P = vol(A n B) / vol(B)
// and R = vol(A n B) / vol(A), vol summing `volumes` over element ids; then
// the plain mean over the truth groups (0 when a truth group meets no found
// group; 1 for no truth groups). Ids out of range of `volumes` throw
// gf::InputError.
struct BestMatch {
  double mean_f1 = 0.0;
  std::vector<double> f1;  // per truth group
  std::vector<int> best;   // index of the best found group per truth group, -1 if none
};
BestMatch best_match_f1(const std::vector<std::vector<std::uint32_t>>& truth,
                        const std::vector<std::vector<std::uint32_t>>& found, const std::vector<double>& volumes);

}  // namespace gf::gestalt
