// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "../test_util.h"
#include "core/error.h"
#include "core/rng.h"
#include "gestalt/candidates.h"
#include "gestalt/proximity.h"
#include "mesh/descriptors.h"
#include "mesh/read.h"

namespace fs = std::filesystem;
using namespace gf;
using namespace gf::gestalt;
using gf::mesh::Vec3;

namespace {

// Outward quads of a box, vertex k at lo + size * (k&1, k>>1&1, k>>2&1).
constexpr int box_quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

mesh::Element make_box(Vec3 lo, Vec3 size, const std::string& name) {
  mesh::Element e;
  e.name = name;
  for (int k = 0; k < 8; ++k)
    e.positions.push_back({lo[0] + size[0] * (k & 1), lo[1] + size[1] * (k >> 1 & 1), lo[2] + size[2] * (k >> 2 & 1)});
  for (const auto& q : box_quads)
    for (int t : {q[0], q[1], q[2], q[0], q[2], q[3]}) e.triangles.push_back(static_cast<std::uint32_t>(t));
  return e;
}

// A single quad in the x-z plane (4 vertices, 2 triangles).
mesh::Element make_quad(Vec3 lo, double width, double height, const std::string& name) {
  mesh::Element e;
  e.name = name;
  e.positions = {
      lo, {lo[0] + width, lo[1], lo[2]}, {lo[0] + width, lo[1], lo[2] + height}, {lo[0], lo[1], lo[2] + height}};
  e.triangles = {0, 1, 2, 0, 2, 3};
  return e;
}

struct Analysis {
  std::vector<mesh::Descriptor> descriptors;
  std::vector<ProximityEdge> edges;
  std::vector<CandidateGroup> groups;
  double seconds_proximity = 0, seconds_candidates = 0;
};

Analysis analyse(mesh::Model& model, const CandidateOptions& options = {}, std::uint64_t seed = 7) {
  for (std::size_t i = 0; i < model.elements.size(); ++i) model.elements[i].id = static_cast<std::uint32_t>(i);
  Analysis a;
  Rng rng(seed);
  mesh::DescriptorOptions dopt;
  dopt.d2_pairs = 4096;
  for (const auto& e : model.elements) a.descriptors.push_back(mesh::describe(e, rng, dopt));
  const auto t0 = std::chrono::steady_clock::now();
  a.edges = proximity_graph(model, a.descriptors, {}, rng);
  const auto t1 = std::chrono::steady_clock::now();
  a.groups = candidate_groups(model, a.descriptors, a.edges, options);
  const auto t2 = std::chrono::steady_clock::now();
  a.seconds_proximity = std::chrono::duration<double>(t1 - t0).count();
  a.seconds_candidates = std::chrono::duration<double>(t2 - t1).count();
  return a;
}

std::vector<const CandidateGroup*> of_type(const Analysis& a, GroupType t) {
  std::vector<const CandidateGroup*> out;
  for (const auto& g : a.groups)
    if (g.type == t) out.push_back(&g);
  return out;
}

void print_counts(const std::string& what, const Analysis& a) {
  std::printf(
      "%s: %zu edges, %zu proximity, %zu similarity, %zu regularity groups; proximity graph %.3f s, candidates %.3f "
      "s\n",
      what.c_str(), a.edges.size(), of_type(a, GroupType::proximity).size(), of_type(a, GroupType::similarity).size(),
      of_type(a, GroupType::regularity).size(), a.seconds_proximity, a.seconds_candidates);
}

using gf_test::shared_meshes;

// group name -> value of `column` in a labels CSV.
std::map<std::string, std::string> read_labels(const fs::path& csv, const std::string& column) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  const auto col = static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
  std::map<std::string, std::string> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    if (cells.size() > col) out[cells[0]] = cells[col];
  }
  return out;
}

}  // namespace

// ---- proximity ------------------------------------------------------------------

TEST(ProximityHausdorff, UnitCubesThreeMetresApart) {
  Rng rng(1);
  const auto a = element_points(make_box({0, 0, 0}, {1, 1, 1}, "a"), 256, rng);
  const auto b = element_points(make_box({3, 0, 0}, {1, 1, 1}, "b"), 256, rng);
  EXPECT_NEAR(hausdorff_distance(a, b), 3.0, 0.02);
  EXPECT_NEAR(hausdorff_distance(b, a), hausdorff_distance(a, b), 1e-12);
  EXPECT_NEAR(directed_hausdorff(a, b), 3.0, 0.02);
  const auto va = make_box({0, 0, 0}, {1, 1, 1}, "a").positions, vb = make_box({3, 0, 0}, {1, 1, 1}, "b").positions;
  EXPECT_DOUBLE_EQ(hausdorff_distance(va, vb), 3.0);
  // The box lower bound never exceeds the distance.
  EXPECT_LE(hausdorff_lower_bound({0, 0, 0}, {1, 1, 1}, {3, 0, 0}, {4, 1, 1}), 3.0 + 1e-12);
  EXPECT_DOUBLE_EQ(aabb_gap({0, 0, 0}, {1, 1, 1}, {3, 0, 0}, {4, 1, 1}), 2.0);
  EXPECT_DOUBLE_EQ(aabb_gap({0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}, {4, 1, 1}), 0.0);
}

TEST(ProximityHausdorff, SmallBoxNearTheMiddleOfAFourVertexWall) {
  Rng rng(2);
  const mesh::Element wall = make_quad({0, 0, 0}, 10, 6, "wall");
  const mesh::Element box = make_box({4.8, 0.05, 2.8}, {0.4, 0.2, 0.4}, "box");
  const auto wall_pts = element_points(wall, 256, rng), box_pts = element_points(box, 256, rng);
  // How far the box is from the wall: small with surface samples, large
  // (distance to the nearest corner) with the four vertices alone.
  const double sampled = directed_hausdorff(box_pts, wall_pts);
  const double vertices_only = directed_hausdorff(box.positions, wall.positions);
  EXPECT_LT(sampled, 0.8);
  EXPECT_GT(vertices_only, 5.0);
  // The symmetric distance is the wall's far corners either way (eq. 3.1).
  EXPECT_GT(hausdorff_distance(box_pts, wall_pts), 5.0);
}

TEST(ProximityGraph, MatchesBruteForceAndIsSymmetricSortedUnique) {
  mesh::Model model;
  Rng place(3);
  for (int i = 0; i < 40; ++i) {
    const Vec3 lo{place.uniform(0, 30), place.uniform(0, 20), place.uniform(0, 5)};
    const Vec3 size{place.uniform(0.3, 3), place.uniform(0.3, 3), place.uniform(0.3, 3)};
    model.elements.push_back(make_box(lo, size, "b" + std::to_string(i)));
  }
  std::vector<mesh::Descriptor> desc(model.elements.size());
  ProximityOptions opt;
  opt.samples = 64;
  Rng rng(11);
  const auto edges = proximity_graph(model, desc, opt, rng);

  Rng again(11);
  const std::uint64_t s = again.bits();
  std::vector<std::vector<Vec3>> pts;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    Rng local(derive_seed(s, static_cast<std::uint64_t>(i)));
    pts.push_back(element_points(model.elements[i], opt.samples, local));
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> expected;
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> dist;
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    std::vector<std::pair<double, std::uint32_t>> all;
    for (std::uint32_t j = 0; j < pts.size(); ++j)
      if (j != i) all.push_back({hausdorff_distance(pts[i], pts[j]), j});
    std::sort(all.begin(), all.end());
    for (int k = 0; k < opt.k; ++k) {
      const auto key = std::make_pair(std::min(i, all[k].second), std::max(i, all[k].second));
      expected.insert(key);
      dist[key] = all[k].first;
    }
  }
  ASSERT_EQ(edges.size(), expected.size());
  auto it = expected.begin();
  for (std::size_t e = 0; e < edges.size(); ++e, ++it) {
    EXPECT_LT(edges[e].a, edges[e].b);
    EXPECT_EQ(std::make_pair(edges[e].a, edges[e].b), *it);
    EXPECT_NEAR(edges[e].weight, dist[*it], 1e-12);
    if (e > 0) {
      EXPECT_TRUE(std::make_pair(edges[e - 1].a, edges[e - 1].b) < std::make_pair(edges[e].a, edges[e].b));
    }
  }
  Rng third(11);
  const auto repeat = proximity_graph(model, desc, opt, third);
  ASSERT_EQ(repeat.size(), edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) EXPECT_EQ(repeat[e].weight, edges[e].weight);
}

TEST(ProximityGraph, RejectsBadInput) {
  mesh::Model model;
  model.elements.push_back(make_box({0, 0, 0}, {1, 1, 1}, "a"));
  Rng rng(1);
  EXPECT_THROW(proximity_graph(model, {}, {}, rng), InputError);
  ProximityOptions bad;
  bad.k = 0;
  EXPECT_THROW(proximity_graph(model, std::vector<mesh::Descriptor>(1), bad, rng), InputError);
  EXPECT_TRUE(proximity_graph(model, std::vector<mesh::Descriptor>(1), {}, rng).empty());
}

// ---- candidates: synthetic -------------------------------------------------------

TEST(CandidateGroups, WindowGridOnAWallIsOneRegularityGroup) {
  mesh::Model model;
  model.elements.push_back(make_box({-1, 0, -1}, {12, 0.3, 11}, "wall"));
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 5; ++col)
      model.elements.push_back(make_box({1.0 + 2.0 * col, -0.1, 1.0 + 2.4 * row}, {0.8, 0.1, 1.2}, "w"));
  const Analysis a = analyse(model);
  print_counts("5x4 grid", a);
  const auto regular = of_type(a, GroupType::regularity);
  ASSERT_EQ(regular.size(), 1u);
  const CandidateGroup& g = *regular[0];
  EXPECT_EQ(g.elements.size(), 20u);
  EXPECT_EQ(g.rows, 4);
  EXPECT_EQ(g.columns, 5);
  EXPECT_FALSE(std::binary_search(g.elements.begin(), g.elements.end(), 0u));
  EXPECT_NEAR(g.spacing, 2.0, 1e-6);
  // Row-major: the first row is the bottom one, left to right.
  ASSERT_EQ(g.order.size(), 20u);
  for (std::uint32_t k = 0; k < 20; ++k) EXPECT_EQ(g.order[k], k + 1);
  for (const CandidateGroup* s : of_type(a, GroupType::similarity))
    EXPECT_FALSE(std::binary_search(s->elements.begin(), s->elements.end(), 0u)) << "the wall is like no window";
}

TEST(CandidateGroups, JitteredRowOfColumnsIsARegularPath) {
  mesh::Model model;
  const double gaps[5] = {3.3, 2.7, 3.3, 2.7, 3.0};  // +-10 % around 3 m
  double x = 0;
  for (int i = 0; i < 6; ++i) {
    model.elements.push_back(make_box({x, 0, 0}, {0.3, 0.3, 3}, "column"));
    if (i < 5) x += gaps[i];
  }
  const Analysis a = analyse(model);
  print_counts("jittered row", a);
  const auto regular = of_type(a, GroupType::regularity);
  ASSERT_EQ(regular.size(), 1u);
  EXPECT_EQ(regular[0]->elements.size(), 6u);
  EXPECT_EQ(regular[0]->rows, 1);
  EXPECT_EQ(regular[0]->columns, 6);
  EXPECT_EQ(regular[0]->order, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_NEAR(regular[0]->spacing, 3.0, 1e-6);

  // 40 % jitter is no longer regular (eq. 3.2).
  mesh::Model irregular;
  const double wild[5] = {1.5, 4.5, 1.8, 4.2, 3.0};
  x = 0;
  for (int i = 0; i < 6; ++i) {
    irregular.elements.push_back(make_box({x, 0, 0}, {0.3, 0.3, 3}, "column"));
    if (i < 5) x += wild[i];
  }
  const Analysis wild_analysis = analyse(irregular);  // keep it alive: of_type points into it
  for (const CandidateGroup* g : of_type(wild_analysis, GroupType::regularity)) {
    EXPECT_LT(g->elements.size(), 6u);
  }
}

TEST(CandidateGroups, TwoFarClustersAreTwoProximityGroups) {
  mesh::Model model;
  for (double base : {0.0, 100.0})
    for (int i = 0; i < 4; ++i)
      model.elements.push_back(make_box({base + 1.5 * (i % 2), 1.5 * (i / 2), 0}, {1, 1, 1}, "box"));
  const Analysis a = analyse(model);
  print_counts("two clusters", a);
  const auto near = of_type(a, GroupType::proximity);
  ASSERT_EQ(near.size(), 2u);
  EXPECT_EQ(near[0]->elements, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(near[1]->elements, (std::vector<std::uint32_t>{4, 5, 6, 7}));
  CandidateOptions tight;
  tight.t_p = 0.5;  // below every distance
  EXPECT_TRUE(of_type(analyse(model, tight), GroupType::proximity).empty());
}

TEST(CandidateGroups, BoxesAndLongBarsAreSeparateSimilarityGroups) {
  mesh::Model model;
  for (int i = 0; i < 8; ++i) {
    if (i % 2 == 0)
      model.elements.push_back(make_box({2.0 * i, 0, 0}, {1, 1, 1}, "box"));
    else
      model.elements.push_back(make_box({2.0 * i, 0, 0}, {0.2, 0.2, 4}, "bar"));
  }
  const Analysis a = analyse(model);
  print_counts("boxes and bars", a);
  const auto similar = of_type(a, GroupType::similarity);
  ASSERT_EQ(similar.size(), 2u);
  EXPECT_EQ(similar[0]->elements, (std::vector<std::uint32_t>{0, 2, 4, 6}));
  EXPECT_EQ(similar[1]->elements, (std::vector<std::uint32_t>{1, 3, 5, 7}));
  for (const auto& g : a.groups) {
    if (g.type == GroupType::proximity) {
      EXPECT_GE(g.elements.size(), 2u);
    }
  }
}

TEST(CandidateGroups, OutputIsSortedAndDeterministic) {
  mesh::Model model;
  model.elements.push_back(make_box({-1, 0, -1}, {12, 0.3, 11}, "wall"));
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 4; ++col)
      model.elements.push_back(make_box({1.0 + 2.0 * col, -0.1, 1.0 + 2.4 * row}, {0.8, 0.1, 1.2}, "w"));
  const Analysis a = analyse(model), b = analyse(model);
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (std::size_t i = 0; i < a.groups.size(); ++i) {
    EXPECT_EQ(a.groups[i].elements, b.groups[i].elements);
    EXPECT_EQ(a.groups[i].order, b.groups[i].order);
    EXPECT_TRUE(std::is_sorted(a.groups[i].elements.begin(), a.groups[i].elements.end()));
    if (i > 0) {
      const auto &p = a.groups[i - 1], &q = a.groups[i];
      EXPECT_TRUE(p.type < q.type || (p.type == q.type && p.elements.front() <= q.elements.front()));
    }
  }
}

// ---- candidates: real data ---------------------------------------------------------

TEST(CandidateGroupsReal, IngolstadtWindowsGroupOnlyWithWindows) {
  const fs::path dir = shared_meshes() / "ingolstadt-lod3";
  if (!fs::exists(dir / "4018257.obj")) GTEST_SKIP() << "shared data not found at " << dir;
  mesh::Model model = mesh::read_model((dir / "4018257.obj").string());
  const auto labels = read_labels(dir / "4018257.labels.csv", "label");
  const Analysis a = analyse(model);
  print_counts("ingolstadt 4018257 (" + std::to_string(model.elements.size()) + " elements)", a);
  auto is_window = [&](std::uint32_t id) {
    const auto it = labels.find(model.elements[id].name);
    return it != labels.end() && it->second == "Window";
  };
  std::size_t largest_planar = 0, windows_in_regular = 0;
  for (const auto& g : a.groups) {
    const auto windows = std::count_if(g.elements.begin(), g.elements.end(), is_window);
    // Walls, roofs, ceilings and the installation never join windows. The one
    // door is a rectangular opening like the big windows and may share their
    // similarity group (not a regularity or proximity group).
    for (std::uint32_t id : g.elements) {
      if (windows == 0 || is_window(id)) continue;
      const std::string& label = labels.at(model.elements[id].name);
      std::printf("  %s group with windows holds a %s\n", group_type_name(g.type), label.c_str());
      EXPECT_TRUE(label == "Door" && g.type == GroupType::similarity) << label;
    }
    if (g.type != GroupType::regularity || windows == 0) continue;
    windows_in_regular += g.elements.size();
    // On one facade plane: centroids within 0.5 m of the plane of the lattice.
    const Vec3 &u = g.step_u, &v = g.step_v;
    Vec3 nrm{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    bool planar = true;
    if (len > 0) {
      const Vec3& c0 = a.descriptors[g.elements[0]].centroid;
      for (std::uint32_t id : g.elements) {
        const Vec3& c = a.descriptors[id].centroid;
        planar = planar &&
                 std::abs(((c[0] - c0[0]) * nrm[0] + (c[1] - c0[1]) * nrm[1] + (c[2] - c0[2]) * nrm[2]) / len) < 0.5;
      }
    }
    std::printf("  regularity: %zu windows, %d rows x %d columns, spacing %.2f m%s\n", g.elements.size(), g.rows,
                g.columns, g.spacing, planar ? "" : " (not planar)");
    if (planar) largest_planar = std::max(largest_planar, g.elements.size());
  }
  std::printf("  windows in regularity groups: %zu of 99; largest planar: %zu\n", windows_in_regular, largest_planar);
  EXPECT_GE(largest_planar, 10u);
}

TEST(CandidateGroupsReal, SteelFrameColumnsOfOneSectionGroupTogether) {
  const fs::path dir = shared_meshes() / "ifc-steel-frame";
  if (!fs::exists(dir / "example.obj")) GTEST_SKIP() << "shared data not found at " << dir;
  mesh::Model model = mesh::read_model((dir / "example.obj").string(), mesh::ElementMode::automatic, mesh::Up::y);
  const auto ifc_class = read_labels(dir / "example.labels.csv", "ifc_class");
  const auto type_name = read_labels(dir / "example.labels.csv", "name");
  // At the default t_s = 0.85 a rotation-invariant descriptor cannot tell a
  // concrete column from a steel beam of similar proportions; 0.9 can.
  CandidateOptions copt;
  copt.t_s = 0.9;
  const Analysis a = analyse(model, copt);
  print_counts("steel frame (" + std::to_string(model.elements.size()) + " elements)", a);
  auto klass = [&](std::uint32_t id) {
    const auto it = ifc_class.find(model.elements[id].name);
    return it == ifc_class.end() ? std::string() : it->second;
  };
  // Section type: the name without its trailing ":<id>".
  std::map<std::string, std::vector<std::uint32_t>> sections;
  for (std::uint32_t id = 0; id < model.elements.size(); ++id)
    if (klass(id) == "IfcColumn") {
      const std::string& n = type_name.at(model.elements[id].name);
      sections[n.substr(0, n.rfind(':'))].push_back(id);
    }
  for (const CandidateGroup* g : of_type(a, GroupType::similarity)) {
    std::map<std::string, int> mix;
    for (std::uint32_t id : g->elements) {
      const std::string k = klass(id);
      ++mix[k == "IfcColumn" || k == "IfcBeam" ? type_name.at(model.elements[id].name).substr(0, 24) : k];
    }
    std::printf("  similarity group of %zu:", g->elements.size());
    for (const auto& [k, c] : mix) std::printf(" %d %s;", c, k.c_str());
    std::printf("\n");
  }
  std::size_t columns = 0, best_total = 0;
  for (const auto& [section, ids] : sections) {
    columns += ids.size();
    std::size_t best = 0;
    for (const CandidateGroup* g : of_type(a, GroupType::similarity)) {
      if (std::any_of(g->elements.begin(), g->elements.end(), [&](std::uint32_t id) { return klass(id) == "IfcBeam"; }))
        continue;
      best = std::max<std::size_t>(best, std::count_if(ids.begin(), ids.end(), [&](std::uint32_t id) {
                                     return std::binary_search(g->elements.begin(), g->elements.end(), id);
                                   }));
    }
    std::printf("  %s: %zu columns, %zu in one beam-free similarity group\n", section.c_str(), ids.size(), best);
    best_total += best;
    // Half, not all: same-section columns of different lengths (storeys) are
    // different shapes to the descriptor.
    if (ids.size() >= 5) {
      EXPECT_GE(2 * best, ids.size()) << section;
    }
  }
  EXPECT_EQ(columns, 42u);
  std::printf("  columns grouped with their own section: %zu of %zu\n", best_total, columns);
}

TEST(CandidateGroupsReal, DelftTiming) {
  const fs::path file = shared_meshes() / "cityjson-cjio/delft.obj";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data not found at " << file;
  mesh::Model model = mesh::read_model(file.string());
  const Analysis a = analyse(model);
  print_counts("delft (" + std::to_string(model.elements.size()) + " elements)", a);
  EXPECT_GE(a.edges.size(), model.elements.size());
}

// A row of six shop windows whose middle cell is a door: the door breaks the
// neighbour relation, not the row (candidates.h, missing cells). Without
// bridging (max_gap 0) the row falls into two groups of three.
TEST(Candidates, RowBrokenByADoorIsOneRegularGroup) {
  for (int gap : {1, 0}) {
    mesh::Model model;
    model.elements.push_back(make_box({0, 0, 0}, {22, 0.3, 8}, "wall"));
    const double pitch = 3.0;
    for (int k = 0; k < 7; ++k) {
      if (k == 3) {
        model.elements.push_back(make_box({1 + k * pitch + 0.5, -0.12, 0}, {1.0, 0.12, 2.6}, "door"));
      } else {
        model.elements.push_back(make_box({1 + k * pitch, -0.1, 0.5}, {2.0, 0.1, 2.0}, "shop" + std::to_string(k)));
      }
    }
    CandidateOptions options;
    options.max_gap = gap;
    const Analysis a = analyse(model, options);
    std::vector<std::size_t> sizes;
    for (const auto* g : of_type(a, GroupType::regularity)) sizes.push_back(g->elements.size());
    std::sort(sizes.begin(), sizes.end());
    if (gap == 1) {
      ASSERT_EQ(sizes, (std::vector<std::size_t>{6})) << "one row of six with the door's cell empty";
      const auto* row = of_type(a, GroupType::regularity)[0];
      EXPECT_EQ(row->columns, 7);
      EXPECT_EQ(row->rows, 1);
    } else {
      EXPECT_EQ(sizes, (std::vector<std::size_t>{3, 3}));
    }
  }
}

// The common region (candidates.h): the windows of one wall, of three shapes
// but about one size, are one candidate; the door standing on the wall's
// foot, the wall itself and a window on a side wall facing another way are
// not in it; without facing vectors there is no region.
TEST(Candidates, WindowsOfOneWallOfSeveralShapesShareACommonRegion) {
  mesh::Model model;
  model.elements.push_back(make_box({0, 0, 0}, {12, 0.3, 9}, "wall"));
  model.elements.push_back(make_box({12, 0, 0}, {0.3, 8, 9}, "side wall"));
  std::vector<std::string> front;
  for (int c = 0; c < 4; ++c) {
    const double x = 1 + 2.6 * c;
    model.elements.push_back(make_box({x, -0.1, 1.0}, {1.4, 0.1, 0.77}, "wide" + std::to_string(c)));
    model.elements.push_back(make_box({x, -0.1, 1.95}, {1.4, 0.1, 0.46}, "transom" + std::to_string(c)));
    for (int r = 1; r <= 2; ++r)
      model.elements.push_back(
          make_box({x + 0.14, -0.1, 1.0 + 3.0 * r}, {1.12, 0.1, 1.12}, "square" + std::to_string(c * 2 + r)));
  }
  model.elements.push_back(make_box({11.0, -0.12, 0}, {0.9, 0.12, 2.1}, "door"));
  for (int r = 0; r < 3; ++r) model.elements.push_back(make_box({12.3, 2.0, 1 + 3.0 * r}, {0.1, 1.12, 1.12}, "side"));
  for (std::size_t i = 0; i < model.elements.size(); ++i) model.elements[i].id = static_cast<std::uint32_t>(i);
  Rng rng(5);
  std::vector<mesh::Descriptor> d;
  for (const auto& e : model.elements) d.push_back(mesh::describe(e, rng));
  const auto edges = proximity_graph(model, d, {}, rng);
  // Where each part is seen from: the front parts from -y, the side ones from +x.
  std::vector<Vec3> facing(model.elements.size(), Vec3{0, -0.9, 0});
  facing[1] = {0.9, 0, 0};
  for (std::size_t i = model.elements.size() - 3; i < model.elements.size(); ++i) facing[i] = {0.9, 0, 0};
  const auto groups = candidate_groups(model, d, edges, {}, facing);
  std::vector<const CandidateGroup*> regions;
  for (const auto& g : groups)
    if (g.common_region) regions.push_back(&g);
  ASSERT_EQ(regions.size(), 1u);
  std::set<std::string> names;
  for (std::uint32_t e : regions[0]->elements) names.insert(model.elements[e].name);
  EXPECT_EQ(names.size(), 16u) << "four wide lights, four transoms, eight squares";
  for (const char* not_in : {"wall", "side wall", "door", "side"}) EXPECT_EQ(names.count(not_in), 0u) << not_in;
  EXPECT_EQ(regions[0]->type, GroupType::similarity);
  // No facing vectors, no regions.
  for (const auto& g : candidate_groups(model, d, edges, {})) EXPECT_FALSE(g.common_region);
}
