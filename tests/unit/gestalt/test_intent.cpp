// Eq. 3.9: a candidate the user picked wins the cut; a groups file gives back
// the options it was made with.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/progress.h"
#include "gestalt/groups_json.h"
#include "gestalt/intent.h"
#include "gestalt/synthetic_scenes.h"

namespace {

namespace gs = gf::gestalt;

TEST(GroupingIntent, APickedCandidateThatLostTheCutWinsIt) {
  const gs::SyntheticScene scene = gs::synthetic_scene(gs::SceneKind::facade, 3);
  gs::GroupingOptions o;
  o.visibility = false;
  gf::Progress quiet(gf::ProgressMode::none);
  const gs::Grouping g = gs::group_model(scene.model, o, quiet);
  // Candidates that no final group comes from: they lost the cut.
  std::vector<std::uint32_t> lost;
  for (std::uint32_t c = 0; c < g.candidates.size(); ++c)
    if (std::none_of(g.groups.begin(), g.groups.end(), [&](const gs::FinalGroup& f) { return f.candidate == c; }))
      lost.push_back(c);
  ASSERT_FALSE(lost.empty()) << "the scene has no losing candidate to pick";
  int wins = 0;
  for (const std::uint32_t c : lost) {
    const gs::Favoured f = gs::favour_candidate(g.energy, g.labeling, c);
    EXPECT_EQ(f.members, g.candidates[c].elements.size());
    if (!f.won) continue;
    ++wins;
    EXPECT_EQ(f.members_won, f.members);
    EXPECT_TRUE(std::any_of(
        f.groups.begin(), f.groups.end(),
        [&](const gs::FinalGroup& x) { return x.candidate == c && x.elements == g.candidates[c].elements; }))
        << "candidate " << c;
  }
  EXPECT_GE(wins, 1);
}

TEST(GroupingIntent, AGroupsFileGivesBackItsOptions) {
  const gs::SyntheticScene scene = gs::synthetic_scene(gs::SceneKind::colonnade, 2);
  gs::GroupingOptions o;
  o.visibility = false;
  o.seed = 7;
  o.settings.proximity.k = 5;
  gf::Progress quiet(gf::ProgressMode::none);
  const gs::Grouping g = gs::group_model(scene.model, o, quiet);
  gs::GroupsDocumentInfo info;
  info.seed = 7;
  const gs::GroupsFile file = gs::parse_groups(gs::dump_groups(gs::groups_document(scene.model, g, info)), "g.json");
  const gs::GroupingOptions back = gs::grouping_options_of(file);
  EXPECT_EQ(back.seed, 7u);
  EXPECT_EQ(back.settings.proximity.k, 5);
  EXPECT_FALSE(back.visibility);
  const gs::Grouping again = gs::group_model(scene.model, back, quiet);
  ASSERT_EQ(again.candidates.size(), g.candidates.size());
  for (std::size_t c = 0; c < g.candidates.size(); ++c)
    EXPECT_EQ(again.candidates[c].elements, g.candidates[c].elements) << c;
  EXPECT_EQ(again.labeling.label, g.labeling.label);
}

}  // namespace
