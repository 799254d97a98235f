// gestalt-group grouping accuracy on synthetic scenes with known groups
// (gestalt/synthetic_scenes.h): per scene kind, the mean best-match F1 of
// eq. 3.10 over 5 seeds is at least 0.97 clean and at least 0.92 with 5 %
// jitter and 10 % missing elements. The kinds include the failure modes a
// person would not accept: front and back rows merged, a row broken by its
// door, small stacks lost, neighbouring grids of other sizes merged, one
// facade split by a small size difference, a facade of windows of several
// shapes split by shape, the lowest of a flight of steps left out. The tool runs with --views 16
// --rays 64 (instead of 64 / 256) so that the 120 runs stay short.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "cli_util.h"
#include "core/error.h"
#include "gestalt/synthetic_scenes.h"
#include "mesh/write.h"

namespace {

using cli::Json;
namespace gs = gf::gestalt;

constexpr std::uint64_t kSeeds[] = {1, 2, 3, 4, 5};

struct SceneScore {
  double f1 = 0.0;
  std::string note;  // what the best-matching group was, for failure messages
};

// Writes the scene, runs the real binary, maps the groups back to scene ids.
// `config`: a --config document for the run, or empty.
SceneScore score_scene(const gs::SyntheticScene& scene, const std::string& tag, const std::string& config = "") {
  cli::TempDir tmp;
  const std::string obj = tmp.file(tag + ".obj"), out = tmp.file(tag + ".json");
  cli::write_text(obj, gf::mesh::write_obj(scene.model));
  std::vector<std::string> args{"-i", obj, "-o", out, "--up", "z", "--views", "16", "--rays", "64"};
  if (!config.empty()) {
    cli::write_text(tmp.file("config.json"), config);
    args.insert(args.end(), {"--config", tmp.file("config.json")});
  }
  const auto r = cli::run_tool("gestalt-group", args, tmp);
  EXPECT_EQ(r.code, 0) << tag << ": " << r.err;
  if (r.code != 0) return {0.0, "tool failed"};
  const Json doc = cli::read_json(out);
  std::map<std::string, std::uint32_t> scene_id;  // names are "e<id>" (synthetic_scenes.h)
  for (const auto& e : scene.model.elements) scene_id[e.name] = e.id;
  std::vector<std::uint32_t> id_of;  // tool id -> scene id
  for (const auto& e : doc["elements"]) id_of.push_back(scene_id.at(e["name"].get<std::string>()));
  EXPECT_EQ(id_of.size(), scene.model.elements.size()) << tag;
  std::vector<std::vector<std::uint32_t>> found;
  for (const auto& g : doc["groups"]) {
    std::vector<std::uint32_t> ids;
    for (auto t : g["elements"].get<std::vector<std::uint32_t>>()) ids.push_back(id_of.at(t));
    found.push_back(ids);
  }
  std::vector<double> volumes;
  for (const auto& e : scene.model.elements) volumes.push_back(gs::element_volume(e));
  const gs::BestMatch m = gs::best_match_f1(scene.truth, found, volumes);
  std::string note = tag + ": " + std::to_string(scene.model.elements.size()) + " elements, " +
                     std::to_string(found.size()) + " groups;";
  for (std::size_t t = 0; t < scene.truth.size(); ++t) {
    note += " truth " + std::to_string(scene.truth[t].size()) + " -> ";
    if (m.best[t] < 0) {
      note += "none";
    } else {
      const Json& g = doc["groups"][static_cast<std::size_t>(m.best[t])];
      note += g["type"].get<std::string>() + " of " + std::to_string(g["elements"].size());
    }
    char f1[32];
    std::snprintf(f1, sizeof f1, " (%.3f)", m.f1[t]);
    note += f1;
  }
  return {m.mean_f1, note};
}

// Scores every kind over kSeeds, prints the figures, checks the mean.
void check_accuracy(const gs::SceneOptions& options, double target, const char* label) {
  double total = 0.0;
  int count = 0;
  std::string below;  // the kinds under the target, with their scenes
  for (gs::SceneKind kind : gs::kSceneKinds) {
    double sum = 0.0;
    std::string notes;
    for (std::uint64_t seed : kSeeds) {
      const gs::SyntheticScene scene = gs::synthetic_scene(kind, seed, options);
      const SceneScore s = score_scene(scene, std::string(gs::scene_kind_name(kind)) + "-" + std::to_string(seed));
      std::printf("  %s %s\n", label, s.note.c_str());
      sum += s.f1;
      notes += "\n    " + s.note;
    }
    const double mean = sum / std::size(kSeeds);
    std::printf("%s %-10s mean best-match F1 %.3f\n", label, gs::scene_kind_name(kind), mean);
    if (mean < target) below += std::string("\n  ") + gs::scene_kind_name(kind) + " " + std::to_string(mean) + notes;
    total += sum, count += static_cast<int>(std::size(kSeeds));
  }
  const double overall = total / count;
  std::printf("%s overall    mean best-match F1 %.3f (target %.2f per kind)\n", label, overall, target);
  EXPECT_TRUE(below.empty()) << label << ": kinds whose mean best-match F1 (eq. 3.10) misses " << target << ":"
                             << below;
}

}  // namespace

TEST(GestaltF1, CleanScenesReachF1OfPoint97PerKind) { check_accuracy({}, 0.97, "clean"); }

TEST(GestaltF1, JitteredScenesWithMissingElementsReachF1OfPoint92PerKind) {
  gs::SceneOptions noisy;
  noisy.jitter = 0.05;
  noisy.missing = 0.10;
  check_accuracy(noisy, 0.92, "noisy");
}

// Each rule is what its hard kind stands on: with the rule off (a config
// that sets it aside), the kind's mean F1 over the seeds falls clearly.
TEST(GestaltF1, EachRuleIsWhatItsHardSceneStandsOn) {
  struct Case {
    gs::SceneKind kind;
    const char* rule_off;
  };
  const Case cases[] = {
      {gs::SceneKind::front_back, R"({"candidates": {"t_facing": 3.14159}})"},  // co-facing
      // Rows a door parts: the like-size round, the missing cells and the
      // common region each mend them, so all three go.
      {gs::SceneKind::shop_door, R"({"candidates": {"like_k": 0, "max_gap": 0, "region_host": 0}})"},
      {gs::SceneKind::balconies, R"({"energy": {"repetition_allowance": 0}})"},  // small stacks
      {gs::SceneKind::mixed_kinds, R"({"candidates": {"region_host": 0}})"},     // common region
      {gs::SceneKind::portico, R"({"candidates": {"t_plane": 3.14159}})"},       // steps are not the wall
      {gs::SceneKind::portico, R"({"visibility": {"eye_height": 0}})"},          // no step is seen from below
  };
  for (const Case& c : cases) {
    double with = 0, without = 0;
    for (std::uint64_t seed : kSeeds) {
      const gs::SyntheticScene scene = gs::synthetic_scene(c.kind, seed);
      const std::string tag = std::string(gs::scene_kind_name(c.kind)) + "-" + std::to_string(seed);
      with += score_scene(scene, tag).f1 / std::size(kSeeds);
      without += score_scene(scene, tag, c.rule_off).f1 / std::size(kSeeds);
    }
    std::printf("%-10s %s: F1 %.3f with the rule, %.3f without\n", gs::scene_kind_name(c.kind), c.rule_off, with,
                without);
    EXPECT_GT(with, without + 0.05) << gs::scene_kind_name(c.kind) << " " << c.rule_off;
  }
}

TEST(GestaltF1, ScenesAreDeterministicAndTruthHoldsTheRepeatedElements) {
  gs::SceneOptions noisy;
  noisy.jitter = 0.05;
  noisy.missing = 0.10;
  for (gs::SceneKind kind : gs::kSceneKinds) {
    const auto a = gs::synthetic_scene(kind, 7, noisy), b = gs::synthetic_scene(kind, 7, noisy);
    EXPECT_EQ(gf::mesh::write_obj(a.model), gf::mesh::write_obj(b.model)) << gs::scene_kind_name(kind);
    const auto clean = gs::synthetic_scene(kind, 7);
    // Two truth groups where a scene has two kinds of repeated parts.
    const bool two = kind == gs::SceneKind::facade || kind == gs::SceneKind::front_back ||
                     kind == gs::SceneKind::shop_door || kind == gs::SceneKind::balconies ||
                     kind == gs::SceneKind::portico;
    const std::size_t groups = kind == gs::SceneKind::twin_grids ? clean.truth.size() : two ? 2u : 1u;
    ASSERT_EQ(clean.truth.size(), groups) << gs::scene_kind_name(kind);
    ASSERT_EQ(a.truth.size(), groups) << gs::scene_kind_name(kind);
    const std::size_t removed = clean.model.elements.size() - a.model.elements.size();
    std::size_t truth_removed = 0;
    for (std::size_t g = 0; g < groups; ++g) truth_removed += clean.truth[g].size() - a.truth[g].size();
    EXPECT_EQ(removed, truth_removed) << "only repeated elements go missing";
    // Every kind with a group of at least 6 loses some; stacks of 2-4 keep theirs.
    if (kind != gs::SceneKind::balconies) {
      EXPECT_GE(removed, 1u) << gs::scene_kind_name(kind);
    }
    for (const auto& t : a.truth) EXPECT_GE(t.size(), 2u) << gs::scene_kind_name(kind);
    for (const auto& e : a.model.elements) EXPECT_GT(gs::element_volume(e), 0.0);
  }
  EXPECT_EQ(gs::synthetic_scene(gs::SceneKind::facade, 1).truth[0].front(), 1u) << "the wall is element 0, no member";
}

TEST(GestaltF1, BestMatchF1WeighsSharedElementsByVolume) {
  const std::vector<double> volumes{8, 1, 1, 2};
  // A window group that swallowed the wall: P = 2 / 10, R = 1.
  auto m = gs::best_match_f1({{1, 2}}, {{0, 1, 2}}, volumes);
  EXPECT_NEAR(m.mean_f1, 2 * 0.2 / 1.2, 1e-12);
  // Split in halves: the best half has P = 1, R = 1/2; the second truth group is found whole.
  m = gs::best_match_f1({{1, 2}, {3}}, {{1}, {2}, {3}}, volumes);
  EXPECT_NEAR(m.f1[0], 2.0 / 3.0, 1e-12);
  EXPECT_EQ(m.best[1], 2);
  EXPECT_NEAR(m.mean_f1, (2.0 / 3.0 + 1.0) / 2.0, 1e-12);
  // Nothing found: 0, no best group.
  m = gs::best_match_f1({{1, 2}}, {{0}}, volumes);
  EXPECT_EQ(m.mean_f1, 0.0);
  EXPECT_EQ(m.best[0], -1);
  EXPECT_THROW(gs::best_match_f1({{4}}, {}, volumes), gf::InputError);
  // A step is an axis-aligned box: its volume is that of its bounding box.
  const auto step = gs::synthetic_scene(gs::SceneKind::stairs, 1).model.elements[0];
  gf::mesh::Vec3 lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  for (const auto& p : step.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  EXPECT_NEAR(gs::element_volume(step), (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]), 1e-12);
}
