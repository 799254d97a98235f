// SPDX-License-Identifier: GPL-3.0-or-later
// abstraction::Group from gestalt-group's groups; see gestalt_groups.h.
#include "abstraction/gestalt_groups.h"

namespace gf::abstraction {

namespace {

void set_lattice(Group& g, const std::vector<std::uint32_t>& order, const std::vector<std::array<int, 2>>& cells,
                 const Vec3& u, const Vec3& v, int rows, int columns) {
  g.lattice.order = order;
  g.lattice.cells = cells;
  g.lattice.step_u = u;
  g.lattice.step_v = v;
  g.lattice.rows = rows;
  g.lattice.columns = columns;
}

}  // namespace

Group group_of_entry(const gestalt::GroupsEntry& e) {
  Group g;
  g.id = e.id;
  g.type = gestalt::group_type_name(e.type);
  g.elements = e.elements;
  g.spacing = e.spacing;
  g.dominance = e.dominance;
  g.region = e.region;
  if (e.has_lattice) set_lattice(g, e.order, e.cells, e.step_u, e.step_v, e.rows, e.columns);
  return g;
}

Group group_of_candidate(const gestalt::CandidateGroup& candidate, const std::vector<std::uint32_t>& elements,
                         std::uint32_t id, double dominance) {
  const gestalt::CandidateGroup c = gestalt::restrict_group(candidate, elements);
  Group g;
  g.id = id;
  g.type = gestalt::group_type_name(c.type);
  g.elements = c.elements;
  g.spacing = c.spacing;
  g.dominance = dominance;
  g.region = c.common_region;
  if (c.type == gestalt::GroupType::regularity) set_lattice(g, c.order, c.cells, c.step_u, c.step_v, c.rows, c.columns);
  return g;
}

std::vector<Group> groups_of(const gestalt::Grouping& grouping, const std::vector<gestalt::FinalGroup>* finals) {
  const auto& list = finals ? *finals : grouping.groups;
  std::vector<Group> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const gestalt::FinalGroup& f = list[k];
    double dominance = grouping.candidate_dominance.empty() ? 0.0 : grouping.candidate_dominance.at(f.candidate);
    for (std::size_t j = 0; j < grouping.groups.size(); ++j)
      if (grouping.groups[j].candidate == f.candidate && grouping.groups[j].elements == f.elements &&
          j < grouping.group_dominance.size())
        dominance = grouping.group_dominance[j];
    out.push_back(
        group_of_candidate(grouping.candidates.at(f.candidate), f.elements, static_cast<std::uint32_t>(k), dominance));
  }
  return out;
}

std::vector<bool> hidden_of(const gestalt::GroupsFile& file) {
  std::vector<bool> out;
  if (!file.parameters.visibility) return out;
  for (const auto& e : file.elements) out.push_back(e.visibility <= kHiddenVisibility);
  return out;
}

std::vector<bool> hidden_of(const gestalt::Grouping& grouping) {
  std::vector<bool> out;
  if (!grouping.visibility) return out;
  for (const double v : grouping.element_visibility) out.push_back(v <= kHiddenVisibility);
  return out;
}

}  // namespace gf::abstraction
