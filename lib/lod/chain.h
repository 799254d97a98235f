// Level-of-detail chains (thesis 3.7.2, SPEC 5): abstract's automatic
// operators applied level after level.
//
// Level k+1 is made from level k, never from the original, so parts
// abstracted once stay abstracted and switching levels pops less. Each step
// groups level k again (gestalt::group_model; the parts a step made are
// elements like any other), orders the final groups by their cost to the
// eye, tau-bar x the group's share of the model's surface area (hidden and
// small ones first; the projected area is approximated by the surface
// area), and applies abstract's automatic rules to them one by one (regular
// groups of more than 3 members summarized again, not only those over 20, so
// a window grid keeps fewer but countable windows level after level) until
// the level has at most (1 - step) x n_k elements. A group that alone would
// remove more than twice the step's share is cut into runs of neighbours
// first (chain.cpp in_runs), so a level embraces no more than it must; each
// run gets its own dominance (from the camera where there is one). An operation that would
// add triangles is left out (abstract.h keep_triangles), so triangles never
// rise. Hidden parts an embracing shape buries are taken in (abstract.h
// AbstractOptions::hidden), so a level can close up a building's inside.
//
// Forced steps. In 3.7.2 the user "forces the system to apply a number of
// Gestalt abstractions": where the minimal solution's groups cannot make the
// step (they are refused: a wrap would bury the parts between a frame's
// beams, a triangle count would rise), what is left of the level is grouped
// again with the proximity threshold t_p doubled and abstracted further,
// then at four times t_p, up to `coarsen` doublings or until the step is
// made. Nearness is a matter of scale (Wertheimer): the beams and columns
// of one bay, apart at the scale of a beam, are one proximity group at the
// scale of the frame, and embracing them together buries nothing else. The
// level records the coarsest scale that removed a part
// (Level::proximity_scale).
//
// The chain ends at the first of: `levels`
// levels after level 0, at most `target_elements` elements, at most `target_triangles` triangles, or a step that
// removes no element; `stop` says which.
//
// Level 0 can come grouped (a groups file of gestalt-group for it);
// otherwise it is grouped here too. Element ids of every level are 0..n-1
// in order, as a reader of its file sees them. Deterministic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "abstraction/abstract.h"
#include "abstraction/categories.h"
#include "core/progress.h"
#include "gestalt/grouping.h"
#include "mesh/model.h"

namespace gf::lod {

struct ChainOptions {
  double step = 0.2;                                      // share of the elements each step removes, in (0, 0.9]
  int levels = 0;                                         // levels after level 0 (0 = until a target or a stall)
  std::size_t target_elements = 0, target_triangles = 0;  // 0 = none
  gestalt::GroupingOptions grouping;                      // for every level's grouping
  double strength = 0.5;                                  // abstract's strength (summary counts)
  int summary_above = 3;  // regular groups of more members are summarized again (abstract: 20)
  int max_levels = 32;    // a bound when no target is given
  // Per level-0 element (empty = all): the region the chain may change.
  // Elements outside it stay as they are in every level: groups are cut to
  // their members inside (dropped with fewer than two), and an operation that
  // would fill a hole of an element outside is left out; parts made from the
  // region belong to it.
  std::vector<bool> region;
  // Per level-0 element: hidden (abstract.h AbstractOptions::hidden), for a
  // level 0 that comes grouped; the later levels take it from their grouping.
  std::vector<bool> first_hidden;
  // The lattice direction of the summaries made for level k + 1: entry k,
  // the last one for the levels after (empty = automatic; Fig. 3.20).
  std::vector<abstraction::AbstractOptions::Direction> directions;
  // --category (abstract's, thesis ch. 4): every level's groups constrained
  // by the rule and abstracted under its tolerances, held to level 0's
  // features (abstraction/categories.h). Null = none.
  const abstraction::CategoryRules* rules = nullptr;
  const abstraction::CategoryRule* category = nullptr;
  // Forced steps: times the proximity threshold t_p may double on a level
  // whose groups cannot make the step (0: never).
  int coarsen = 5;
};

struct Level {
  mesh::Model model;
  std::vector<abstraction::OperationRecord> operations;  // that made it from the level before (empty for 0)
  std::vector<nlohmann::json> extras;                    // per element: glTF extras of parts made at this level
                                                         // ({group, operation, label, level, source_count})
  std::size_t groups = 0;                                // final groups found on the level before (all passes)
  double proximity_scale = 1.0;                          // coarsest t_p that made a part / the default t_p
  std::vector<std::string> category_notes;               // what the category kept whole or undone
};

struct Chain {
  std::vector<Level> levels;
  std::string stop;  // "levels", "target_elements", "target_triangles", "no_progress", "max_levels"
};

std::size_t triangle_count(const mesh::Model& model);

// `first_groups`: level 0's groups as abstraction groups (from its groups
// file), or empty to group level 0 here.
Chain build_chain(const mesh::Model& level0, const std::vector<abstraction::Group>& first_groups, bool first_grouped,
                  const ChainOptions& options, Progress& progress);

}  // namespace gf::lod
