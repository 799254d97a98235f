// abstraction::Group from what gestalt-group gives: a groups file's entry,
// or a grouping's final group (its candidate cut down to the members that
// kept it, lattice included). One place for the conversion that abstract,
// lod-chain and the bench share.
#pragma once

#include <cstdint>
#include <vector>

#include "abstraction/abstract.h"
#include "gestalt/grouping.h"
#include "gestalt/groups_json.h"

namespace gf::abstraction {

Group group_of_entry(const gestalt::GroupsEntry& entry);

// `candidate` restricted to `elements` (a final group's members), with id and dominance given.
Group group_of_candidate(const gestalt::CandidateGroup& candidate, const std::vector<std::uint32_t>& elements,
                         std::uint32_t id, double dominance);

// Final groups of a labeling of grouping.energy (default: the grouping's own): a group that
// is one of the grouping's keeps its measured dominance, any other its candidate's.
std::vector<Group> groups_of(const gestalt::Grouping& grouping,
                             const std::vector<gestalt::FinalGroup>* finals = nullptr);

// Per element: hidden, its visibility at most kHiddenVisibility
// (AbstractOptions::hidden); empty when the grouping cast no rays.
std::vector<bool> hidden_of(const gestalt::GroupsFile& file);
std::vector<bool> hidden_of(const gestalt::Grouping& grouping);

}  // namespace gf::abstraction
