// gestalt-group on real LoD3 facades (the Ingolstadt buildings in
// ../shared/data/meshes/ingolstadt-lod3): the windows a person sees as one
// group are those of one facade plane.
// - Truth per building: the elements labelled Window (labels.csv), joined
//   when their planes agree (unsigned normals within 20 degrees, the plane
//   of one through the centroid of the other within 0.5 m); facades of one
//   window are no group. Outward = away from the building's centroid.
// - Score: eq. 3.10's best-match F1 with every element counted once
//   (count-weighted), averaged over the facades; at least 0.80 per building
//   (the aim).
// - No final group holds windows of two facades whose outward normals are
//   more than 45 degrees apart (front and back, gable and front).
// Skips with a message where ../shared is missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "cli_util.h"
#include "core/progress.h"
#include "gestalt/synthetic_scenes.h"
#include "gestalt/visibility.h"
#include "mesh/labels.h"
#include "mesh/pca.h"
#include "mesh/read.h"
#include "mesh/vec3.h"

namespace {

namespace fs = std::filesystem;
namespace gs = gf::gestalt;
using cli::Json;
using gf::mesh::Vec3;

struct Facades {
  std::vector<std::vector<std::uint32_t>> truth;  // element ids per facade (>= 2 windows)
  std::vector<int> facade_of;                     // per element: index into `all`, -1 = no window
  std::vector<Vec3> outward;                      // per facade in `all`
};

Facades window_facades(const gf::mesh::Model& model) {
  Vec3 centre{0, 0, 0};
  double count = 0;
  for (const auto& e : model.elements)
    for (const Vec3& p : e.positions) centre = gf::mesh::add(centre, p), count += 1;
  centre = gf::mesh::scale(centre, 1.0 / count);
  struct Window {
    std::uint32_t id;
    Vec3 c, n;
  };
  std::vector<Window> w;
  for (const auto& e : model.elements) {
    if (e.label != "Window") continue;
    const gf::mesh::PointPca pca = gf::mesh::point_pca(e.positions);
    Vec3 n = pca.axes[2];  // the axis of least spread: the window's normal
    if (gf::mesh::dot(n, gf::mesh::sub(pca.mean, centre)) < 0) n = gf::mesh::scale(n, -1);
    w.push_back({e.id, pca.mean, n});
  }
  std::vector<int> root(w.size());
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (std::size_t i = 0; i < w.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (std::abs(gf::mesh::dot(w[i].n, w[j].n)) > std::cos(20.0 * M_PI / 180.0) &&
          std::abs(gf::mesh::dot(w[i].n, gf::mesh::sub(w[i].c, w[j].c))) < 0.5)
        root[find(static_cast<int>(i))] = find(static_cast<int>(j));
  Facades f;
  f.facade_of.assign(model.elements.size(), -1);
  std::map<int, int> index;
  std::vector<std::vector<std::uint32_t>> all;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const int r = find(static_cast<int>(i));
    if (!index.count(r)) index[r] = static_cast<int>(all.size()), all.emplace_back(), f.outward.push_back({0, 0, 0});
    const int k = index[r];
    all[k].push_back(w[i].id);
    f.outward[k] = gf::mesh::add(f.outward[k], w[i].n);
    f.facade_of[w[i].id] = k;
  }
  for (Vec3& n : f.outward) n = gf::mesh::normalised(n, {1, 0, 0});
  for (auto& a : all) {
    std::sort(a.begin(), a.end());
    if (a.size() >= 2) f.truth.push_back(a);
  }
  return f;
}

struct Score {
  double f1 = 0;
  int mixed = 0;         // final groups holding windows of facades more than 45 degrees apart
  int door_windows = 0;  // final groups holding a door and windows
  std::string note;
};

Score score_building(const std::string& name) {
  const std::string obj = cli::shared_data("meshes/ingolstadt-lod3/" + name + ".obj");
  const std::string labels = cli::shared_data("meshes/ingolstadt-lod3/" + name + ".labels.csv");
  cli::TempDir tmp;
  const std::string out = tmp.file(name + ".json");
  const auto r = cli::run_tool("gestalt-group", {"-i", obj, "-o", out, "--elements", "groups", "--up", "z"}, tmp);
  EXPECT_EQ(r.code, 0) << name << ": " << r.err;
  if (r.code != 0) return {};
  gf::mesh::Model model = gf::mesh::read_model(obj, gf::mesh::ElementMode::groups, gf::mesh::Up::z);
  gf::mesh::apply_labels_csv(model, labels);
  const Facades f = window_facades(model);
  const Json doc = cli::read_json(out);
  EXPECT_EQ(doc["elements"].size(), model.elements.size()) << name;
  std::vector<std::vector<std::uint32_t>> found;
  Score s;
  for (const auto& g : doc["groups"]) {
    found.push_back(g["elements"].get<std::vector<std::uint32_t>>());
    std::vector<int> facades;
    for (std::uint32_t e : found.back())
      if (e < f.facade_of.size() && f.facade_of[e] >= 0) facades.push_back(f.facade_of[e]);
    bool mixed = false;
    for (int a : facades)
      for (int b : facades) mixed = mixed || gf::mesh::dot(f.outward[a], f.outward[b]) < std::cos(M_PI / 4);
    s.mixed += mixed;
    bool door = false, window = false;
    for (std::uint32_t e : found.back()) {
      if (e >= model.elements.size()) continue;
      door = door || model.elements[e].label == "Door";
      window = window || model.elements[e].label == "Window";
    }
    s.door_windows += door && window;
  }
  const gs::BestMatch m = gs::best_match_f1(f.truth, found, std::vector<double>(model.elements.size(), 1.0));
  s.f1 = m.mean_f1;
  char line[96];
  std::snprintf(line, sizeof line, "%s: %zu facades, %zu groups, F1 %.3f, mixed groups %d, door+window %d;",
                name.c_str(), f.truth.size(), found.size(), m.mean_f1, s.mixed, s.door_windows);
  s.note = line;
  for (std::size_t t = 0; t < f.truth.size(); ++t) {
    std::snprintf(line, sizeof line, " %zu->%s%.2f", f.truth[t].size(),
                  m.best[t] < 0
                      ? "none "
                      : (doc["groups"][static_cast<std::size_t>(m.best[t])]["type"].get<std::string>().substr(0, 3) +
                         std::to_string(found[static_cast<std::size_t>(m.best[t])].size()) + " ")
                            .c_str(),
                  m.f1[t]);
    s.note += line;
  }
  return s;
}

struct Building {
  const char* name;
  // The 0.80. 4018115's and 4018128's facades carry windows of three
  // or four shapes (panes, transoms, upper lights) that similarity keeps
  // apart; the common region (candidates.h) makes them one group.
  double floor;
};

void PrintTo(const Building& b, std::ostream* os) { *os << b.name; }

class GestaltFacades : public ::testing::TestWithParam<Building> {};

TEST_P(GestaltFacades, WindowsGroupPerFacadePlane) {
  const std::string name = GetParam().name;
  if (!fs::exists(cli::shared_data("meshes/ingolstadt-lod3/" + name + ".obj")))
    GTEST_SKIP() << "no shared data (../shared/data/meshes/ingolstadt-lod3)";
  const Score s = score_building(name);
  std::printf("%s%s\n", s.note.c_str(), GetParam().floor < 0.80 ? " (known gap: kept above its floor)" : "");
  EXPECT_GE(s.f1, GetParam().floor) << s.note;
  EXPECT_EQ(s.mixed, 0) << s.note;
  // Doors and windows are 0.88-0.92 alike in D2: a door stays out of the
  // window groups by its place (it stands on its wall's foot), on every building.
  EXPECT_EQ(s.door_windows, 0) << s.note;
}

INSTANTIATE_TEST_SUITE_P(Ingolstadt, GestaltFacades,
                         ::testing::Values(Building{"4018257", 0.80}, Building{"4018115", 0.80},
                                           Building{"4018128", 0.80}),
                         [](const ::testing::TestParamInfo<Building>& i) { return std::string("b") + i.param.name; });

}  // namespace

namespace {

// Group dominance from one direction (the camera of visibility.h).
double dominance_from(const gf::mesh::Model& model, const std::vector<std::uint32_t>& group, const Vec3& view) {
  gf::gestalt::VisibilityOptions o;
  o.has_camera = true;
  for (int k = 0; k < 3; ++k) o.camera_direction[k] = view[k];
  gf::Progress quiet;
  return gf::gestalt::group_dominance(model, {group}, o, quiet)[0];
}

}  // namespace

// The 4 x 10 window grid of 4018257's long facade: windows lie in (or a few
// centimetres behind) their wall, which used to hide them in every ID
// buffer (tau-bar 0.004). Seen from the front it dominates.
TEST(GestaltFacadesDominance, WindowGridSeenFromTheFrontDominates) {
  const std::string obj = cli::shared_data("meshes/ingolstadt-lod3/4018257.obj");
  const std::string labels = cli::shared_data("meshes/ingolstadt-lod3/4018257.labels.csv");
  if (!fs::exists(obj) || !fs::exists(labels)) GTEST_SKIP() << "no shared data (../shared/data/meshes/ingolstadt-lod3)";
  gf::mesh::Model model = gf::mesh::read_model(obj, gf::mesh::ElementMode::groups, gf::mesh::Up::z);
  gf::mesh::apply_labels_csv(model, labels);
  const Facades f = window_facades(model);
  // The largest facade, and the direction looking at it.
  std::size_t big = 0;
  for (std::size_t t = 1; t < f.truth.size(); ++t)
    if (f.truth[t].size() > f.truth[big].size()) big = t;
  ASSERT_GE(f.truth[big].size(), 40u);
  const int facade = f.facade_of[f.truth[big][0]];
  const Vec3 view = gf::mesh::scale(f.outward[static_cast<std::size_t>(facade)], -1);
  const double tau = dominance_from(model, f.truth[big], view);
  std::printf("4018257: the %zu windows of the long facade, seen from the front: tau %.3f\n", f.truth[big].size(), tau);
  EXPECT_GE(tau, 0.5);
  // And a view from behind the building shows them hidden.
  EXPECT_LT(dominance_from(model, f.truth[big], gf::mesh::scale(view, -1)), 0.2);
}

// A front and a back row of like windows as one group: from no direction
// does it dominate (rho halves where the rows overlap in the view, sigma
// halves where they do not). Checked from 32 directions around and above.
TEST(GestaltFacadesDominance, FrontAndBackRowsNeverDominateTogether) {
  for (std::uint64_t seed : {1, 2}) {
    const gs::SyntheticScene scene = gs::synthetic_scene(gs::SceneKind::front_back, seed);
    ASSERT_EQ(scene.truth.size(), 2u);
    std::vector<std::uint32_t> both = scene.truth[0];
    both.insert(both.end(), scene.truth[1].begin(), scene.truth[1].end());
    std::sort(both.begin(), both.end());
    double most = 0, front = 0;
    for (int k = 0; k < 32; ++k) {
      const double azimuth = 2 * M_PI * (k % 16) / 16, elevation = k < 16 ? 0.0 : 0.5;
      const Vec3 view{-std::cos(elevation) * std::sin(azimuth), std::cos(elevation) * std::cos(azimuth),
                      -std::sin(elevation)};
      most = std::max(most, dominance_from(scene.model, both, view));
      if (k == 0) front = dominance_from(scene.model, scene.truth[0], view);
    }
    std::printf("front_back-%d: front + back rows tau at most %.3f; the front row alone from the front %.3f\n",
                static_cast<int>(seed), most, front);
    EXPECT_LE(most, 0.52) << "a front + back group dominates from some view";
    EXPECT_GE(front, 0.9) << "the front row alone, seen from the front";
  }
}
