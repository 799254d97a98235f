// User intent in the grouping (thesis 3.5.3, eq. 3.9): a group the user
// picked (by a sketch) is made to win the graph cut. For every member p of
// the picked candidate g,
//
//   D(p, g) := w_c * min_{f_c in conflict at p} D(p, f_c),   w_c = 0.2,
//
// (or its own cost where that is lower already),
//
// where the labels in conflict at p are the other labels p may take (the
// other candidates holding p and p's singleton), D the weighted data cost
// of the energy (gestalt/energy.h), and its label cost is 0 (SPEC 3: a
// lower label cost for user-picked groups). The energy is then cut again, starting
// from the labeling it had, and the candidate has won when every member
// took it.
//
// grouping_options_of rebuilds the GroupingOptions a groups file was made
// with (its parameters and generator seed; descriptor weights are not in
// the file and take their defaults), so that group_model reproduces the
// file's candidates and energy.
#pragma once

#include <cstdint>
#include <vector>

#include "gestalt/graph_cut.h"
#include "gestalt/grouping.h"
#include "gestalt/groups_json.h"

namespace gf::gestalt {

GroupingOptions grouping_options_of(const GroupsFile& file);

struct Favoured {
  bool won = false;
  std::size_t members = 0, members_won = 0;  // of the candidate, and how many took it
  LabelingResult labeling;
  std::vector<FinalGroup> groups;  // the final groups after the second cut
};

Favoured favour_candidate(const GroupingEnergy& energy, const LabelingResult& start, std::uint32_t candidate,
                          double weight = 0.2);

}  // namespace gf::gestalt
