// The grouping energy (eq. 3.8) on numbers: boxes as corner points and
// hand-made descriptors, no meshes and no ray casting.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "gestalt/energy.h"
#include "gestalt/graph_cut.h"

namespace {

using namespace gf::gestalt;
using gf::mesh::Vec3;

std::vector<Vec3> box_corners(Vec3 lo, Vec3 size) {
  std::vector<Vec3> c;
  for (int k = 0; k < 8; ++k)
    c.push_back({lo[0] + size[0] * (k & 1), lo[1] + size[1] * (k >> 1 & 1), lo[2] + size[2] * (k >> 2 & 1)});
  return c;
}

gf::mesh::Descriptor descriptor(std::vector<double> d2, double r1, double r2, double largest) {
  gf::mesh::Descriptor d;
  d.d2 = std::move(d2);
  d.extent_ratios = {r1, r2};
  d.extents = {largest, largest * r1, largest * r2};
  return d;
}
gf::mesh::Descriptor window_descriptor() { return descriptor({0.1, 0.5, 0.3, 0.1}, 0.8, 0.05, 1.2); }
gf::mesh::Descriptor wall_descriptor() { return descriptor({0.4, 0.3, 0.2, 0.1}, 0.6, 0.01, 12.0); }

// A facade: `rows` x `columns` windows 1 x 1.2 m, 2 m apart, in the plane y = 0.
struct Scene {
  std::vector<std::vector<Vec3>> points;
  std::vector<gf::mesh::Descriptor> descriptors;
  std::vector<ProximityEdge> edges;
};
Scene window_grid(int rows, int columns) {
  Scene s;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      s.points.push_back(box_corners({2.0 * c, 0, 1 + 2.5 * r}, {1.0, 0.1, 1.2}));
      s.descriptors.push_back(window_descriptor());
      const auto id = static_cast<std::uint32_t>(r * columns + c);
      if (c > 0) s.edges.push_back({id - 1, id, 1.0});
      if (r > 0) s.edges.push_back({id - static_cast<std::uint32_t>(columns), id, 1.3});
    }
  return s;
}

CandidateGroup group_of(GroupType t, std::uint32_t first, std::uint32_t count) {
  CandidateGroup g;
  g.type = t;
  for (std::uint32_t i = 0; i < count; ++i) g.elements.push_back(first + i);
  return g;
}

LabelingResult solve(const GroupingEnergy& e) { return alpha_expansion(e.problem); }

}  // namespace

TEST(Energy, ExtentCostIsZeroInsideAndLargeForTheElementThatMakesTheBox) {
  Scene s = window_grid(3, 3);
  const CandidateGroup g = group_of(GroupType::similarity, 0, 9);
  // Windows only: nobody sticks out of the others' box far, the middle not at all.
  const auto d = member_data_costs(g, s.points, s.descriptors);
  EXPECT_NEAR(d[4], 0.05, 1e-9);  // only c_similarity: inside the box, identical descriptors
  for (double v : d) EXPECT_LT(v, 0.05 + 0.5);
  // A far-away tenth window enlarges the box: it pays much more than the rest.
  s.points.push_back(box_corners({30, 0, 1}, {1.0, 0.1, 1.2}));
  s.descriptors.push_back(window_descriptor());
  const auto d2 = member_data_costs(group_of(GroupType::similarity, 0, 10), s.points, s.descriptors);
  EXPECT_GT(d2[9], 0.5);
  EXPECT_LT(d2[4], 0.06);
}

// Fig. 3.7 in miniature: two candidates over the same elements, one on the
// front (visible, dominant), one inside (occluded). The visible one wins.
TEST(Energy, VisibleGroupWinsOverAnOccludedOneOnTheSameElements) {
  const Scene s = window_grid(2, 3);
  std::vector<CandidateGroup> cands = {group_of(GroupType::similarity, 0, 6), group_of(GroupType::similarity, 0, 6)};
  const std::vector<double> alone(6, 0.2);
  const std::vector<std::vector<double>> in_group = {std::vector<double>(6, 0.2), std::vector<double>(6, 0.8)};
  const std::vector<double> dominance = {0.1, 0.9};  // candidate 1 = the front one
  const GroupingEnergy e = grouping_energy({s.points, s.descriptors, s.edges, cands, alone, in_group, dominance});
  EXPECT_LT(candidate_cost(e, 1), candidate_cost(e, 0));
  const auto r = solve(e);
  for (auto l : r.label) EXPECT_EQ(l, 1u);
  const auto finals = final_groups(e, r.label);
  ASSERT_EQ(finals.size(), 1u);
  EXPECT_EQ(finals[0].candidate, 1u);
  EXPECT_EQ(finals[0].elements.size(), 6u);
  // Swap the visibility: the other one wins.
  const std::vector<double> swapped = {0.9, 0.1};
  const std::vector<std::vector<double>> in_group2 = {in_group[1], in_group[0]};
  const auto r2 = solve(grouping_energy({s.points, s.descriptors, s.edges, cands, alone, in_group2, swapped}));
  for (auto l : r2.label) EXPECT_EQ(l, 0u);
}

TEST(Energy, WindowGridBeatsSingletons) {
  const Scene s = window_grid(4, 5);
  CandidateGroup grid = group_of(GroupType::regularity, 0, 20);
  grid.rows = 4, grid.columns = 5;
  const std::vector<CandidateGroup> cands = {grid};
  const GroupingEnergy e = grouping_energy({s.points, s.descriptors, s.edges, cands, {}, {}, {}});
  EXPECT_EQ(e.problem.sites, 20u);
  EXPECT_EQ(e.problem.labels, 21u);
  const auto r = solve(e);
  for (auto l : r.label) EXPECT_EQ(l, 0u);
  // The all-singletons labeling costs more than the grid.
  std::vector<std::uint32_t> singles;
  for (std::uint32_t p = 0; p < 20; ++p) singles.push_back(1 + p);
  EXPECT_LT(r.energy, energy(e.problem, singles));
}

TEST(Energy, UnlikeElementMakesAGroupCostMoreAndEndsAlone) {
  Scene s = window_grid(4, 5);
  s.points.push_back(box_corners({-1, 0.05, 0}, {12, 0.2, 11}));  // the wall behind the windows
  s.descriptors.push_back(wall_descriptor());
  const std::uint32_t wall = 20;
  for (std::uint32_t p = 0; p < 20; p += 4) s.edges.push_back({p, wall, 3.0});
  const CandidateGroup windows = group_of(GroupType::similarity, 0, 20);
  const CandidateGroup with_wall = group_of(GroupType::similarity, 0, 21);
  const std::vector<CandidateGroup> cands = {with_wall, windows};
  const GroupingEnergy e = grouping_energy({s.points, s.descriptors, s.edges, cands, {}, {}, {}});
  EXPECT_GT(candidate_cost(e, 0), candidate_cost(e, 1));
  const auto d = member_data_costs(with_wall, s.points, s.descriptors);
  // Enlarges the box and is unlike: dearer than its singleton, unlike any window.
  EXPECT_GT(d[wall], EnergyOptions{}.singleton_cost);
  for (std::uint32_t p = 0; p < wall; ++p) EXPECT_LT(d[p], 0.2 * d[wall]);
  const auto r = solve(e);
  const auto finals = final_groups(e, r.label);
  ASSERT_EQ(finals.size(), 1u);
  EXPECT_EQ(finals[0].elements.size(), 20u);
  EXPECT_EQ(e.label_candidate(r.label[static_cast<std::size_t>(e.element_site[wall])]), -1);
}

TEST(Energy, RegularityWinsTheTieWithSimilarityOnTheSameElements) {
  const Scene s = window_grid(4, 5);
  const std::vector<CandidateGroup> cands = {group_of(GroupType::similarity, 0, 20),
                                             group_of(GroupType::regularity, 0, 20)};
  const auto r = solve(grouping_energy({s.points, s.descriptors, s.edges, cands, {}, {}, {}}));
  for (auto l : r.label) EXPECT_EQ(l, 1u);
}

TEST(Energy, ElementsInNoCandidateAreNotSitesAndBadInputThrows) {
  const Scene s = window_grid(2, 3);
  const std::vector<CandidateGroup> cands = {group_of(GroupType::proximity, 0, 3)};
  const GroupingEnergy e = grouping_energy({s.points, s.descriptors, s.edges, cands, {}, {}, {}});
  EXPECT_EQ(e.problem.sites, 3u);
  EXPECT_EQ(e.element_site[4], -1);
  EXPECT_TRUE(std::isinf(e.problem.cost(0, 2)));  // site 0, singleton of site 1
  const std::vector<double> bad_visibility(6, 1.5);
  EXPECT_THROW(grouping_energy({s.points, s.descriptors, s.edges, cands, bad_visibility, {}, {}}), gf::InputError);
  const std::vector<double> nan_dominance = {std::nan("")};
  EXPECT_THROW(grouping_energy({s.points, s.descriptors, s.edges, cands, {}, {}, nan_dominance}), gf::InputError);
  const std::vector<CandidateGroup> out_of_range = {group_of(GroupType::proximity, 4, 3)};
  EXPECT_THROW(grouping_energy({s.points, s.descriptors, s.edges, out_of_range, {}, {}, {}}), gf::InputError);
}

// The table holds only the labels a site can take: its candidates and its
// singleton, so its size is the sum of the candidate sizes + the sites, not
// sites x labels (here 40,000 costs where a dense table would hold 440
// million), and alpha-expansion on it runs to the end.
TEST(Energy, LargeGroupingHasATableOfGroupSizesPlusSites) {
  constexpr int rows = 2000, columns = 10;
  const Scene s = window_grid(rows, columns);
  std::vector<CandidateGroup> cands;
  for (int r = 0; r < rows; ++r)
    cands.push_back(group_of(GroupType::regularity, static_cast<std::uint32_t>(r * columns), columns));
  const GroupingEnergy e = grouping_energy({s.points, s.descriptors, s.edges, cands, {}, {}, {}});
  const std::size_t sites = rows * columns;
  ASSERT_EQ(e.problem.sites, sites);
  EXPECT_EQ(e.problem.labels, rows + sites);
  EXPECT_EQ(e.problem.costs(), sites + sites);  // sum of the group sizes + one singleton per site
  EXPECT_EQ(e.problem.row_begin.size(), sites + 1);
  const LabelingResult r = solve(e);
  EXPECT_LT(r.sweeps, LabelingOptions{}.max_sweeps);
  EXPECT_TRUE(std::isfinite(r.energy));
  // Every row beats its singletons, as the 4 x 5 grid above does.
  for (std::size_t p = 0; p < sites; ++p) ASSERT_EQ(r.label[p], p / columns) << "site " << p;
  EXPECT_EQ(final_groups(e, r.label).size(), static_cast<std::size_t>(rows));
}

// Issue 11, small groups: two balconies one storey apart both make their
// pair's box, so the extent term alone made every pair dearer than two
// singletons. The repetition allowance pays back 1/m of the extent in
// proportion to the evidence (similarity above t_s): an exact pair forms, a
// pair barely alike stays apart, and without the allowance no pair forms.
TEST(Energy, ExactRepetitionPaysForAPairAndWeakLikenessDoesNot) {
  auto pair_forms = [](double second_width, const EnergyOptions& options) {
    Scene s;
    s.points = {box_corners({0, 0, 3}, {2.0, 1.1, 1.25}), box_corners({0, 0, 6}, {second_width, 1.1, 1.25})};
    s.descriptors = {descriptor({0.2, 0.4, 0.3, 0.1}, 0.62, 0.55, 2.0),
                     descriptor({0.2, 0.4, 0.3, 0.1}, 0.62, 0.55, second_width)};
    const std::vector<CandidateGroup> cands = {group_of(GroupType::similarity, 0, 2)};
    const std::vector<double> dominance = {0.9};
    const GroupingEnergy e = grouping_energy({s.points, s.descriptors, s.edges, cands, {}, {}, dominance}, options);
    const auto r = solve(e);
    return r.label[0] == 0u && r.label[1] == 0u;
  };
  const EnergyOptions defaults;
  EXPECT_TRUE(pair_forms(2.0, defaults)) << "identical balconies a storey apart";
  // Similarity 0.8 + 0.2 x 1.3 / 2 = 0.93: just above t_s, weak evidence.
  EXPECT_FALSE(pair_forms(1.3, defaults)) << "a pair barely alike";
  EnergyOptions off;
  off.repetition_allowance = 0;
  EXPECT_FALSE(pair_forms(2.0, off)) << "without the allowance the extent term alone outweighs the pair";
}
