// Level-of-detail chains on synthetic scenes with known structure.
#include <gtest/gtest.h>

#include "core/progress.h"
#include "gestalt/synthetic_scenes.h"
#include "lod/chain.h"

namespace {

TEST(LodChainBuild, EachLevelComesFromTheOneBeforeAndNeverGrows) {
  const auto scene = gf::gestalt::synthetic_scene(gf::gestalt::SceneKind::facade, 5);
  gf::lod::ChainOptions o;
  o.grouping.visibility = false;
  o.levels = 3;
  gf::Progress quiet(gf::ProgressMode::none);
  const gf::lod::Chain chain = gf::lod::build_chain(scene.model, {}, false, o, quiet);
  ASSERT_GE(chain.levels.size(), 2u);
  for (std::size_t k = 1; k < chain.levels.size(); ++k) {
    const auto& a = chain.levels[k - 1].model;
    const auto& b = chain.levels[k].model;
    EXPECT_LT(b.elements.size(), a.elements.size()) << k;
    EXPECT_LE(gf::lod::triangle_count(b), gf::lod::triangle_count(a)) << k;
    for (std::uint32_t i = 0; i < b.elements.size(); ++i) EXPECT_EQ(b.elements[i].id, i);
    EXPECT_FALSE(chain.levels[k].operations.empty());
  }
  EXPECT_TRUE(chain.stop == "levels" || chain.stop == "no_progress") << chain.stop;
  // A target stops the chain as soon as it is met.
  o.levels = 0;
  o.target_elements = chain.levels[1].model.elements.size();
  const gf::lod::Chain to_target = gf::lod::build_chain(scene.model, {}, false, o, quiet);
  EXPECT_EQ(to_target.stop, "target_elements");
  EXPECT_EQ(to_target.levels.size(), 2u);
}

}  // namespace
