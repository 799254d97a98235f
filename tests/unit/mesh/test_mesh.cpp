// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../test_util.h"
#include "core/error.h"
#include "core/rng.h"
#include "io/gltf.h"
#include "mesh/descriptors.h"
#include "mesh/read.h"
#include "mesh/write.h"

namespace fs = std::filesystem;
using namespace gf::mesh;

namespace {

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() / (std::string("gf-mesh-") + info->test_suite_name() + "-" + info->name());
  fs::create_directories(d);
  return d;
}

fs::path write_text(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// Outward quads of a box, vertex k at lo + size * (k&1, k>>1&1, k>>2&1).
constexpr int box_quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

Element make_box(Vec3 lo, Vec3 size, const std::string& name = "box") {
  Element e;
  e.name = name;
  for (int k = 0; k < 8; ++k)
    e.positions.push_back(
        {lo[0] + size[0] * (k & 1), lo[1] + size[1] * ((k >> 1) & 1), lo[2] + size[2] * ((k >> 2) & 1)});
  for (const auto& q : box_quads)
    e.triangles.insert(e.triangles.end(), {std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2]),
                                           std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  return e;
}

std::string obj_box_vertices(Vec3 lo, double s) {
  std::ostringstream o;
  for (int k = 0; k < 8; ++k)
    o << "v " << lo[0] + s * (k & 1) << " " << lo[1] + s * ((k >> 1) & 1) << " " << lo[2] + s * ((k >> 2) & 1) << "\n";
  return o.str();
}

using gf_test::shared_meshes;

struct CsvRow {
  std::string group, label;
};
std::vector<CsvRow> read_labels(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);  // header
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    rows.push_back({line.substr(0, c1), line.substr(c1 + 1, c2 - c1 - 1)});
  }
  return rows;
}

void expect_near3(const Vec3& a, const Vec3& b, double tol) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], tol) << "component " << k;
}

}  // namespace

TEST(MeshObj, GroupsQuadsNegativeIndicesMaterials) {
  std::string text = "# header\nmtllib x.mtl\no first\nusemtl stone\n" + obj_box_vertices({0, 0, 0}, 1);
  text += "vt 0 0\nvn 0 0 1\n";
  for (const auto& q : box_quads)
    text += "f " + std::to_string(q[0] + 1) + "/1/1 " + std::to_string(q[1] + 1) + "//1 " + std::to_string(q[2] + 1) +
            "/1 " + std::to_string(q[3] + 1) + "\n";
  text += "g second cube\nusemtl glass\nusemtl ignored\n" + obj_box_vertices({3, 0, 0}, 2);
  for (const auto& q : box_quads)
    text += "f " + std::to_string(q[0] - 8) + " " + std::to_string(q[1] - 8) + " " + std::to_string(q[2] - 8) + " " +
            std::to_string(q[3] - 8) + "\n";
  text += "g degenerate\nf 1 1 2\nf 1 2\n";
  const Model m = read_model(write_text("two.obj", text).string());
  ASSERT_EQ(m.elements.size(), 2u);
  EXPECT_EQ(m.elements[0].name, "first");
  EXPECT_EQ(m.elements[1].name, "second cube");
  EXPECT_EQ(m.elements[0].material, "stone");
  EXPECT_EQ(m.elements[1].material, "glass");
  EXPECT_EQ(m.elements[0].id, 0u);
  EXPECT_EQ(m.elements[1].id, 1u);
  EXPECT_EQ(m.elements[0].triangle_count(), 12u);
  EXPECT_EQ(m.elements[1].positions.size(), 8u);
  EXPECT_EQ(m.dropped_degenerate, 2u);
  gf::Rng rng(1);
  const Descriptor d = describe(m.elements[1], rng);
  EXPECT_NEAR(d.volume, 8.0, 1e-9);
  expect_near3(d.centroid, {4, 1, 1}, 1e-9);

  // Components mode: the two cubes in one group come apart.
  const std::string one = "g both\n" + obj_box_vertices({0, 0, 0}, 1) + obj_box_vertices({5, 0, 0}, 1) + [] {
    std::string f;
    for (int c = 0; c < 2; ++c)
      for (const auto& q : box_quads)
        f += "f " + std::to_string(q[0] + 1 + 8 * c) + " " + std::to_string(q[1] + 1 + 8 * c) + " " +
             std::to_string(q[2] + 1 + 8 * c) + " " + std::to_string(q[3] + 1 + 8 * c) + "\n";
    return f;
  }();
  const fs::path p = write_text("one.obj", one);
  EXPECT_EQ(read_model(p.string()).elements.size(), 1u);
  const Model split = read_model(p.string(), ElementMode::components);
  ASSERT_EQ(split.elements.size(), 2u);
  EXPECT_EQ(split.elements[1].name, "both#1");
  EXPECT_EQ(split.elements[1].id, 1u);
}

TEST(MeshObj, YUpBecomesZUp) {
  const Model m =
      read_model(write_text("y.obj", "v 1 2 3\nv 2 2 3\nv 1 5 3\nf 1 2 3\n").string(), ElementMode::automatic, Up::y);
  ASSERT_EQ(m.elements.size(), 1u);
  EXPECT_EQ(m.elements[0].name, "default");
  expect_near3(m.elements[0].positions[0], {1, -3, 2}, 0);
  expect_near3(m.elements[0].positions[2], {1, -3, 5}, 0);  // y was up: now z
}

TEST(MeshObj, BadInputsThrowInputError) {
  EXPECT_THROW(read_model((temp_dir() / "missing.obj").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("empty.obj", "").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("neg.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("junk.obj", "v 0 x 0\n").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("model.stl", "solid").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("bad.glb", "glTF garbage").string()), gf::InputError);
  EXPECT_THROW(read_model(write_text("bad.off", "OFF\n3 1 0\n0 0 0\n").string()), gf::InputError);
  try {
    read_model(write_text("range2.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n").string());
    FAIL();
  } catch (const gf::InputError& e) {
    EXPECT_NE(e.where().find("range2.obj:5"), std::string::npos) << e.where();
  }
}

TEST(MeshGltf, WrittenSceneReadsBackWithTransforms) {
  gf::io::gltf::Scene scene;
  const int mat = scene.add_material({"brick"});
  gf::io::gltf::Primitive tri;
  tri.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};  // y up
  tri.indices = {0, 1, 2};
  tri.material = mat;
  const int mesh = scene.add_mesh({"tri-mesh", {tri}});
  gf::io::gltf::Node child;
  child.name = "";  // falls back to the mesh name
  child.mesh = mesh;
  child.translation = {0, 0, 1};
  const int c = scene.add_node(child);
  gf::io::gltf::Node parent;
  parent.name = "parent";
  parent.mesh = mesh;
  parent.translation = {10, 20, 30};
  parent.children = {c};
  scene.roots.push_back(scene.add_node(parent));
  const std::string bytes = gf::io::gltf::write_glb(scene);
  const Model m = read_model(write_text("scene.glb", bytes).string());
  ASSERT_EQ(m.elements.size(), 2u);
  EXPECT_EQ(m.elements[0].name, "parent");
  EXPECT_EQ(m.elements[1].name, "tri-mesh");
  EXPECT_EQ(m.elements[0].material, "brick");
  // glTF (x, y, z) -> z up (x, -z, y).
  expect_near3(m.elements[0].positions[2], {10, -30, 21}, 1e-6);
  expect_near3(m.elements[1].positions[1], {11, -31, 20}, 1e-6);
}

TEST(MeshWrite, ObjAndGlbRoundTrip) {
  Model m;
  m.elements.push_back(make_box({100000, 200000, 10}, {1, 2, 3}, "wall one"));
  m.elements.back().material = "plaster";
  m.elements.push_back(make_box({0, 0, 0}, {1, 1, 1}, "window"));
  m.elements.back().id = 1;
  const std::string obj = write_obj(m, {Up::z, "m.mtl", "test"});
  EXPECT_EQ(obj, write_obj(m, {Up::z, "m.mtl", "test"}));
  EXPECT_NE(write_mtl(m).find("newmtl plaster"), std::string::npos);
  const Model o = read_model(write_text("m.obj", obj).string());
  ASSERT_EQ(o.elements.size(), 2u);
  EXPECT_EQ(o.elements[0].name, "wall one");
  EXPECT_EQ(o.elements[0].material, "plaster");
  gf::Rng rng(1);  // the reader renumbers vertices in order of first use: compare boxes
  expect_near3(describe(o.elements[0], rng).aabb_max, {100001, 200002, 13}, 1e-6);
  const Model yo =
      read_model(write_text("y.obj", write_obj(m, {Up::y, "", ""})).string(), ElementMode::automatic, Up::y);
  expect_near3(describe(yo.elements[0], rng).aabb_min, {100000, 200000, 10}, 1e-6);

  const Model g = read_model(write_text("m.glb", write_glb(m)).string());
  ASSERT_EQ(g.elements.size(), 2u);
  EXPECT_EQ(g.elements[0].name, "wall one");
  EXPECT_EQ(g.elements[0].material, "plaster");
  expect_near3(g.elements[0].positions[7], {100001, 200002, 13}, 1e-6);  // node translation keeps precision
}

TEST(MeshOpenMesh, OffAndPlySplitIntoComponents) {
  std::string off = "OFF\n16 12 0\n";
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 16\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  std::string verts, faces;
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < 8; ++k)
      verts += std::to_string(3 * c + (k & 1)) + " " + std::to_string((k >> 1) & 1) + " " +
               std::to_string((k >> 2) & 1) + "\n";
  for (int c = 0; c < 2; ++c)
    for (const auto& q : box_quads)
      faces += "4 " + std::to_string(q[0] + 8 * c) + " " + std::to_string(q[1] + 8 * c) + " " +
               std::to_string(q[2] + 8 * c) + " " + std::to_string(q[3] + 8 * c) + "\n";
  for (const auto& [name, head] : {std::pair{"cubes.off", off}, std::pair{"cubes.ply", ply}}) {
    const fs::path p = write_text(name, head + verts + faces);
    const Model m = read_model(p.string());
    ASSERT_EQ(m.elements.size(), 2u) << name;
    EXPECT_EQ(m.elements[0].name, "cubes#0");
    EXPECT_EQ(m.elements[1].triangle_count(), 12u);
    gf::Rng rng(3);
    EXPECT_NEAR(describe(m.elements[1], rng).volume, 1.0, 1e-9);
    EXPECT_EQ(read_model(p.string(), ElementMode::groups).elements.size(), 1u);
  }
}

TEST(MeshDescriptors, UnitCubeAndBox) {
  gf::Rng rng(7);
  const Descriptor c = describe(make_box({0, 0, 0}, {1, 1, 1}), rng);
  EXPECT_NEAR(c.area, 6.0, 1e-12);
  EXPECT_TRUE(c.closed);
  EXPECT_NEAR(c.volume, 1.0, 1e-12);
  expect_near3(c.centroid, {0.5, 0.5, 0.5}, 1e-12);
  expect_near3(c.extents, {1, 1, 1}, 1e-9);
  EXPECT_NEAR(c.sigma[0], c.sigma[2], 1e-9);
  double sum = 0;
  for (const double h : c.d2) sum += h;
  EXPECT_NEAR(sum, 1.0, 1e-9);

  const Descriptor b = describe(make_box({5, 5, 5}, {1, 2, 4}), rng);
  EXPECT_NEAR(b.area, 2 * (2 + 4 + 8), 1e-9);
  EXPECT_NEAR(b.volume, 8.0, 1e-9);
  expect_near3(b.extents, {4, 2, 1}, 1e-9);
  EXPECT_NEAR(std::abs(b.axes[0][2]), 1.0, 1e-9);  // the longest axis is z
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double dot = b.axes[i][0] * b.axes[j][0] + b.axes[i][1] * b.axes[j][1] + b.axes[i][2] * b.axes[j][2];
      EXPECT_NEAR(dot, i == j ? 1.0 : 0.0, 1e-9);
    }
  EXPECT_NEAR(b.extent_ratios[0], 0.5, 1e-9);
  EXPECT_NEAR(b.extent_ratios[1], 0.25, 1e-9);

  Element open = make_box({0, 0, 0}, {1, 1, 1});
  open.triangles.resize(open.triangles.size() - 6);  // no lid
  const Descriptor o = describe(open, rng);
  EXPECT_FALSE(o.closed);
  EXPECT_EQ(o.volume, 0.0);

  const Descriptor empty = describe(Element{}, rng);
  EXPECT_EQ(empty.area, 0.0);
  EXPECT_TRUE(surface_samples(Element{}, 10, rng).empty());
}

TEST(MeshDescriptors, D2IsRotationInvariantAndSeparatesShapes) {
  const Element box = make_box({0, 0, 0}, {1, 2, 4});
  Element turned = box;
  const double a = 0.7, b = 1.9;  // rotation about z then x
  for (Vec3& p : turned.positions) {
    const Vec3 q{std::cos(a) * p[0] - std::sin(a) * p[1], std::sin(a) * p[0] + std::cos(a) * p[1], p[2]};
    p = {q[0] + 50, std::cos(b) * q[1] - std::sin(b) * q[2], std::sin(b) * q[1] + std::cos(b) * q[2]};
  }
  gf::Rng r1(11), r2(12);
  const Descriptor d1 = describe(box, r1), d2 = describe(turned, r2);
  EXPECT_NEAR(d1.area, d2.area, 1e-9);
  EXPECT_NEAR(d1.volume, d2.volume, 1e-9);
  const double same = descriptor_similarity(d1, d2);
  EXPECT_GT(same, 0.95);
  EXPECT_GT(descriptor_similarity(d1, d2, {1, 0, 0}), 0.95);  // D2 alone
  gf::Rng r3(13), r4(14);
  const Descriptor cube = describe(make_box({0, 0, 0}, {1, 1, 1}), r3);
  const Descriptor bar = describe(make_box({0, 0, 0}, {0.25, 0.25, 8}), r4);
  const double differ = descriptor_similarity(cube, bar);
  EXPECT_LT(differ, 0.6);
  EXPECT_LT(descriptor_similarity(cube, bar, {1, 0, 0}), 0.8);
  EXPECT_DOUBLE_EQ(descriptor_similarity(cube, cube), 1.0);
  std::cout << "rotated box similarity " << same << ", cube vs bar " << differ << "\n";
}

TEST(MeshRealData, IngolstadtFacadeObjGlbAndDescriptors) {
  const fs::path dir = shared_meshes() / "ingolstadt-lod3";
  if (!fs::exists(dir / "4018257.obj")) GTEST_SKIP() << "shared data not found at " << dir;
  const auto rows = read_labels(dir / "4018257.labels.csv");
  const Model m = read_model((dir / "4018257.obj").string());
  ASSERT_EQ(m.elements.size(), rows.size());
  EXPECT_EQ(m.elements.size(), 116u);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(m.elements[i].name, rows[i].group) << i;
  const Model c = read_model((dir / "4018257.obj").string(), ElementMode::components, Up::z, 1e-5);
  EXPECT_EQ(c.elements.size(), 136u);  // SOURCES.md: "comp" at 1e-5

  const Model g = read_model((dir / "4018257.glb").string());
  ASSERT_EQ(g.elements.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(g.elements[i].name, rows[i].group) << i;

  gf::Rng rng(2024);
  std::vector<Descriptor> d;
  for (const Element& e : m.elements) d.push_back(describe(e, rng));
  gf::Rng rng2(2025);
  for (std::size_t i = 0; i < g.elements.size(); i += 23) {  // same sizes from GLB as from OBJ
    const Descriptor dg = describe(g.elements[i], rng2);
    EXPECT_NEAR(dg.area, d[i].area, 1e-3 * d[i].area + 1e-6) << g.elements[i].name;
    EXPECT_NEAR(dg.extents[0], d[i].extents[0], 1e-3) << g.elements[i].name;
  }
  double ww = 0, wx = 0;
  std::size_t nww = 0, nwx = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].label != "Window") continue;
    for (std::size_t j = 0; j < rows.size(); ++j) {
      if (j == i) continue;
      if (rows[j].label == "Window") ww += descriptor_similarity(d[i], d[j]), ++nww;
      if (rows[j].label == "WallSurface") wx += descriptor_similarity(d[i], d[j]), ++nwx;
    }
  }
  ASSERT_GT(nww, 0u);
  ASSERT_GT(nwx, 0u);
  ww /= nww, wx /= nwx;
  std::cout << "4018257: window-window similarity " << ww << ", window-wall " << wx << "\n";
  EXPECT_GT(ww, wx);
}

TEST(MeshRealData, SteelFrameYUp) {
  const fs::path dir = shared_meshes() / "ifc-steel-frame";
  if (!fs::exists(dir / "example.obj")) GTEST_SKIP() << "shared data not found at " << dir;
  const auto rows = read_labels(dir / "example.labels.csv");
  const Model m = read_model((dir / "example.obj").string(), ElementMode::groups, Up::y);
  ASSERT_EQ(m.elements.size(), 115u);
  ASSERT_EQ(rows.size(), 115u);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(m.elements[i].name, rows[i].group) << i;
  gf::Rng rng(5);
  std::size_t columns_vertical = 0, columns = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Descriptor d = describe(m.elements[i], rng);
    EXPECT_GT(d.area, 0.0) << rows[i].group;
    if (rows[i].label == "IfcColumn") {
      ++columns;
      columns_vertical += std::abs(d.axes[0][2]) > 0.9;  // z up: columns stand along z
    }
  }
  std::cout << "steel frame: " << columns_vertical << " of " << columns << " columns along z\n";
  EXPECT_GT(columns_vertical * 10, columns * 9);
}

TEST(MeshOpenMesh, NonManifoldSoupIsKept) {
  // Three triangles on one edge (a complex edge OpenMesh cannot hold as is)
  // plus a repeated face: all faces survive, welded into one component.
  const std::string off = "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n3 0 1 2\n";
  const Model m = read_model(write_text("soup.off", off).string());
  ASSERT_EQ(m.elements.size(), 1u);
  EXPECT_GE(m.elements[0].triangle_count(), 3u);
  gf::Rng rng(1);
  EXPECT_FALSE(describe(m.elements[0], rng).closed);
}

TEST(MeshRealData, EverySharedObjReads) {
  const fs::path dir = shared_meshes();
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".obj") continue;
    const Up up = gf_test::shared_obj_is_z_up(entry.path()) ? Up::z : Up::y;
    const Model m = read_model(entry.path().string(), ElementMode::automatic, up);
    EXPECT_GT(m.elements.size(), 0u) << entry.path();
    ++files;
  }
  EXPECT_GT(files, 10u);
}
