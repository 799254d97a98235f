// Mesher (growth/tree_mesh.h), GLB writer (io/gltf.h) and skeleton JSON on a
// hand-made skeleton: a trunk of two segments forking into two twigs.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "core/error.h"
#include "growth/skeleton_json.h"
#include "growth/tree_mesh.h"
#include "io/gltf.h"

namespace {

using gf::growth::Mesh;
using gf::growth::Skeleton;
using Json = nlohmann::json;

Skeleton fork() {
  Skeleton s;
  s.plant_id = "lot/0";
  s.species = "tilia_cordata";
  s.base = {10, 20, 0};
  s.position = {{10, 20, 0}, {10, 20, 1.5}, {10, 20, 3}, {11, 20, 4}, {9, 20.5, 4}};
  s.parent = {-1, 0, 1, 2, 2};
  s.radius = {0.15, 0.12, 0.1, 0.02, 0.02};
  s.leaf = {0, 0, 0, 1, 1};
  return s;
}

void expect_valid(const Mesh& m, const char* what) {
  ASSERT_EQ(m.positions.size() % 3, 0u) << what;
  ASSERT_EQ(m.normals.size(), m.positions.size()) << what;
  for (std::size_t i = 0; i < m.normals.size(); i += 3) {
    const double l = std::sqrt(m.normals[i] * m.normals[i] + m.normals[i + 1] * m.normals[i + 1] +
                               m.normals[i + 2] * m.normals[i + 2]);
    ASSERT_NEAR(l, 1.0, 1e-5) << what << " normal " << i / 3;
  }
  ASSERT_EQ(m.indices.size() % 3, 0u) << what;
  for (std::uint32_t i : m.indices) ASSERT_LT(i, m.vertex_count()) << what;
  if (!m.indices.empty()) {
    EXPECT_EQ(m.uv.size(), 2 * m.vertex_count()) << what;
  }
}

TEST(TreeMesh, BarkRingsFollowRadiusAndShareAlongChains) {
  const auto t = gf::growth::mesh_tree(fork(), {});
  // Sides ceil(2 pi r / 5 cm) clamped to 3..12: trunk 12, twigs 3; a ring
  // has sides + 1 vertices. Trunk: start, shared middle, end = 3 rings;
  // each twig starts its own ring at the fork: 2 rings of 4.
  EXPECT_EQ(t.bark.vertex_count(), 3u * 13 + 2 * 2 * 4);
  EXPECT_EQ(t.bark.indices.size(), 3u * (2 * 12 * 2 + 2 * 3 * 2));
  expect_valid(t.bark, "bark");
  // Bark vertices lie at the radius from the trunk axis (first ring: node 0).
  for (int k = 0; k < 12; ++k) {
    const float x = t.bark.positions[3 * k], y = t.bark.positions[3 * k + 1], z = t.bark.positions[3 * k + 2];
    EXPECT_NEAR(std::hypot(x, y), 0.15, 1e-5);
    EXPECT_NEAR(z, 0.0, 1e-6);
  }
}

TEST(TreeMesh, LeavesReducedAndPoints) {
  gf::growth::MeshOptions o;
  const auto t = gf::growth::mesh_tree(fork(), o);
  EXPECT_EQ(t.leaves.vertex_count(), 2u * o.leaves_per_node * 4);
  expect_valid(t.leaves, "leaves");
  // Reduced: twigs (2 cm) are kept at the 2 cm threshold, sides at most 5.
  expect_valid(t.reduced_bark, "reduced bark");
  EXPECT_LT(t.reduced_bark.vertex_count(), t.bark.vertex_count());
  // The two leaf nodes are 2 m apart: two clusters, two points.
  EXPECT_EQ(t.points.vertex_count(), 2u);
  EXPECT_EQ(t.reduced_leaves.vertex_count(), 2u * 2 * 4);
  expect_valid(t.reduced_leaves, "reduced leaves");
  EXPECT_GE(t.crown_max.z, 4.0);
  EXPECT_LE(t.crown_min.x, -1.0);
  // Thicker threshold drops the twigs from the reduced bark.
  o.reduced_min_radius = 0.05;
  EXPECT_EQ(gf::growth::mesh_tree(fork(), o).reduced_bark.vertex_count(), 3u * 6);
}

TEST(TreeMesh, DeterministicAndSeeded) {
  gf::growth::MeshOptions o;
  const auto a = gf::growth::mesh_tree(fork(), o), b = gf::growth::mesh_tree(fork(), o);
  EXPECT_EQ(a.leaves.positions, b.leaves.positions);
  EXPECT_EQ(a.bark.positions, b.bark.positions);
  o.seed = 2;
  EXPECT_NE(gf::growth::mesh_tree(fork(), o).leaves.positions, a.leaves.positions);
}

TEST(TreeMesh, BadSkeletonThrows) {
  Skeleton s = fork();
  s.parent[3] = 4;
  EXPECT_THROW(gf::growth::mesh_tree(s, {}), gf::InputError);
  s = fork();
  s.radius.pop_back();
  EXPECT_THROW(gf::growth::mesh_tree(s, {}), gf::InputError);
  EXPECT_TRUE(gf::growth::mesh_tree(Skeleton{}, {}).bark.empty());
}

std::uint32_t u32(const std::string& s, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

TEST(Gltf, GlbStructure) {
  namespace g = gf::io::gltf;
  const auto t = gf::growth::mesh_tree(fork(), {});
  g::Scene scene;
  const int bark = scene.add_material({"bark", {0.2, 0.1, 0.05, 1}, 0.9, false});
  const int leaf = scene.add_material({"leaf", {0.1, 0.4, 0.1, 1}, 0.8, true});
  g::Mesh mesh{"tree", {}};
  for (const auto* m : {&t.bark, &t.leaves}) {
    g::Primitive p{g::Mode::triangles, m->positions, m->normals, m->uv, m->indices, m == &t.bark ? bark : leaf};
    g::z_up_to_y_up(p.positions);
    g::z_up_to_y_up(p.normals);
    mesh.primitives.push_back(p);
  }
  const int mi = scene.add_mesh(mesh);
  g::Mesh pts{"points", {{g::Mode::points, t.points.positions, {}, {}, {}, leaf}}};
  const int pi = scene.add_mesh(pts);
  scene.roots.push_back(scene.add_node({"lot/0", mi, {1, 0, -2}, {}, Json{{"plant_id", "lot/0"}}, std::nullopt}));
  g::Instances inst{{0, 0, 0, 5, 0, 5}, {0, 0, 0, 1, 0, 0.7071068f, 0, 0.7071068f}, {1, 1, 1, 2, 3, 2}};
  scene.roots.push_back(scene.add_node({"far", pi, {0, 0, 0}, {}, nullptr, inst}));
  scene.asset_extras = {{"frame", "local metres"}};

  const std::string glb = g::write_glb(scene);
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32(glb, 4), 2u);
  EXPECT_EQ(u32(glb, 8), glb.size());
  const std::uint32_t json_len = u32(glb, 12);
  EXPECT_EQ(u32(glb, 16), 0x4E4F534Au);
  EXPECT_EQ(json_len % 4, 0u);
  const Json j = Json::parse(glb.substr(20, json_len));
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["asset"]["extras"]["frame"], "local metres");
  ASSERT_EQ(j["nodes"].size(), 2u);
  EXPECT_EQ(j["nodes"][0]["name"], "lot/0");
  EXPECT_EQ(j["nodes"][0]["extras"]["plant_id"], "lot/0");
  EXPECT_TRUE(j["nodes"][1]["extensions"].contains("EXT_mesh_gpu_instancing"));
  EXPECT_EQ(j["extensionsUsed"][0], "EXT_mesh_gpu_instancing");
  EXPECT_EQ(j["meshes"][1]["primitives"][0]["mode"], 0);
  for (const auto& m : j["meshes"])
    for (const auto& p : m["primitives"]) {
      const auto& acc = j["accessors"][p["attributes"]["POSITION"].get<int>()];
      EXPECT_EQ(acc["min"].size(), 3u);
      EXPECT_EQ(acc["max"].size(), 3u);
    }
  for (const auto& v : j["bufferViews"]) EXPECT_EQ(v.value("byteOffset", 0) % 4, 0);
  // BIN chunk follows, of the buffer's length.
  const std::size_t bin = 20 + json_len;
  EXPECT_EQ(u32(glb, bin + 4), 0x004E4942u);
  EXPECT_GE(u32(glb, bin), j["buffers"][0]["byteLength"].get<std::uint32_t>());
  EXPECT_EQ(g::write_glb(scene), glb);  // byte-stable
}

TEST(SkeletonJson, RoundsAndKeepsStructure) {
  const Skeleton s = fork();
  const Json j = Json::parse(gf::growth::skeletons_to_json({&s}, {{"crs", "local metres"}}));
  ASSERT_EQ(j["plants"].size(), 1u);
  const auto& p = j["plants"][0];
  EXPECT_EQ(p["id"], "lot/0");
  EXPECT_EQ(p["nodes"].size(), 5u);
  EXPECT_EQ(p["parents"][4], 2);
  EXPECT_DOUBLE_EQ(p["radii"][0].get<double>(), 0.15);
  EXPECT_EQ(p["leaves"][3], 1);
  EXPECT_EQ(j["frame"]["crs"], "local metres");
}

}  // namespace
