// End-to-end tests of grow-trees on a small planar site written here: two
// lots, one building, three plants (--units metres). Checks the GLB
// structure (header, JSON chunk, one node per plant named by its id,
// POSITION min/max), byte-stable output across runs and thread counts,
// --only, bad plants (exit 1 and no file, or skipped with --skip-invalid),
// and, when Node.js and the Khronos gltf-validator package are installed
// (GF_GLTF_VALIDATOR_DIR = a node_modules folder holding it, or on
// NODE_PATH), that every file has no validation errors.
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using cli::Json;
using cli::RunResult;
using cli::TempDir;

Json lot(const std::string& id, double x0, double y0, double x1, double y1) {
  return {{"type", "Feature"},
          {"properties", {{"id", id}, {"zone", "residential"}}},
          {"geometry", {{"type", "Polygon"}, {"coordinates", {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}}}}}}};
}

Json plant(const std::string& id, const std::string& lot_id, const std::string& species, double age, double x,
           double y) {
  return {{"type", "Feature"},
          {"properties", {{"id", id}, {"lot_id", lot_id}, {"species", species}, {"age", age}, {"pruning", 1.0}}},
          {"geometry", {{"type", "Point"}, {"coordinates", {x, y}}}}};
}

Json site() {
  Json building = {
      {"type", "Feature"},
      {"properties", {{"kind", "building"}, {"id", "h1"}, {"height", 8}}},
      {"geometry", {{"type", "Polygon"}, {"coordinates", {{{10, 12}, {20, 12}, {20, 18}, {10, 18}, {10, 12}}}}}}};
  Json no_height = building;
  no_height["properties"] = {{"kind", "building"}, {"id", "h2"}};
  no_height["geometry"]["coordinates"] = {{{44, 14}, {48, 14}, {48, 18}, {44, 18}, {44, 14}}};
  return cli::feature_collection({lot("A", 0, 0, 30, 20), lot("B", 40, 0, 60, 20), building, no_height});
}

std::vector<Json> good_plants() {
  return {plant("A/0", "A", "tilia_cordata", 15, 5, 5), plant("A/1", "A", "betula_pendula", 10, 25, 6),
          plant("B/0", "B", "tilia_cordata", 12, 52, 8)};
}

struct Case {
  TempDir t;
  std::string lots, plants;
  explicit Case(const std::vector<Json>& ps) {
    lots = t.file("lots.geojson");
    plants = t.file("plants.geojson");
    cli::write_text(lots, site().dump(1));
    cli::write_text(plants, cli::feature_collection(ps).dump(1));
  }
  RunResult grow(const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--units", "metres", "-i", plants, "--lots", lots, "-o", out, "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return cli::run_tool("grow-trees", args, t);
  }
};

std::string describe(const RunResult& r) {
  return r.command + "\nexit " + std::to_string(r.code) + "\nstderr: " + r.err;
}

using cli::glb_json;

std::set<std::string> plant_node_names(const Json& j) {
  std::set<std::string> names;
  for (const auto& n : j["nodes"])
    if (n.contains("extras") && n["extras"].contains("plant_id")) names.insert(n["name"].get<std::string>());
  return names;
}

TEST(GrowTrees, WritesOneNodePerPlantInTheLotsFrame) {
  Case c(good_plants());
  const std::string out = c.t.file("scene.glb");
  const RunResult r = c.grow(out);
  ASSERT_EQ(r.code, 0) << describe(r);
  const Json j = glb_json(cli::read_text(out));
  ASSERT_TRUE(j.is_object()) << "not a GLB with a JSON chunk";
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(plant_node_names(j), (std::set<std::string>{"A/0", "A/1", "B/0"}));
  // Origin: whole metres at the centre of lots and buildings (0..60, 0..20).
  EXPECT_EQ(j["asset"]["extras"]["origin_easting"], 30.0);
  EXPECT_EQ(j["asset"]["extras"]["origin_northing"], 10.0);
  for (const auto& n : j["nodes"])
    if (n["name"] == "A/0") {  // (5, 5) east/north -> (x, y, z) = (5 - 30, 0, -(5 - 10))
      EXPECT_DOUBLE_EQ(n["translation"][0].get<double>(), -25.0);
      EXPECT_DOUBLE_EQ(n["translation"][2].get<double>(), 5.0);
      EXPECT_EQ(n["extras"]["species"], "tilia_cordata");
    }
  bool buildings = false;
  for (const auto& n : j["nodes"]) buildings |= n["name"] == "buildings";
  EXPECT_TRUE(buildings);
  for (const auto& m : j["meshes"])
    for (const auto& p : m["primitives"]) {
      const auto& acc = j["accessors"][p["attributes"]["POSITION"].get<int>()];
      EXPECT_TRUE(acc.contains("min") && acc.contains("max")) << m["name"];
    }
  for (const auto& v : j["bufferViews"]) EXPECT_EQ(v.value("byteOffset", 0) % 4, 0);
}

TEST(GrowTrees, ByteIdenticalAcrossRunsAndThreads) {
  Case c(good_plants());
  const RunResult a =
      c.grow(c.t.file("a.glb"), {"--lod", "all", "--threads", "1", "--skeleton-json", c.t.file("a.json")});
  const RunResult b =
      c.grow(c.t.file("b.glb"), {"--lod", "all", "--threads", "2", "--skeleton-json", c.t.file("b.json")});
  const RunResult a2 = c.grow(c.t.file("c.glb"), {"--lod", "all", "--threads", "1"});
  ASSERT_EQ(a.code, 0) << describe(a);
  ASSERT_EQ(b.code, 0) << describe(b);
  ASSERT_EQ(a2.code, 0) << describe(a2);
  for (const std::string suffix : {"", "-reduced", "-billboard", "-points"}) {
    const std::string fa = cli::read_text(c.t.file("a" + suffix + ".glb"));
    ASSERT_FALSE(fa.empty()) << suffix;
    EXPECT_EQ(fa, cli::read_text(c.t.file("b" + suffix + ".glb"))) << suffix;
    EXPECT_EQ(fa, cli::read_text(c.t.file("c" + suffix + ".glb"))) << suffix;
    EXPECT_TRUE(glb_json(fa).is_object()) << suffix;
  }
  EXPECT_EQ(cli::read_text(c.t.file("a.json")), cli::read_text(c.t.file("b.json")));
  const Json sk = cli::read_json(c.t.file("a.json"));
  ASSERT_EQ(sk["plants"].size(), 3u);
  EXPECT_EQ(sk["plants"][0]["nodes"].size(), sk["plants"][0]["parents"].size());
  // Billboards: one instanced node per species, instances = plants of it.
  const Json bb = glb_json(cli::read_text(c.t.file("a-billboard.glb")));
  std::size_t instanced = 0;
  for (const auto& n : bb["nodes"])
    if (n.contains("extensions") && n["extensions"].contains("EXT_mesh_gpu_instancing"))
      instanced += n["extras"]["plants"].size();
  EXPECT_EQ(instanced, 3u);
  EXPECT_EQ(bb["extensionsUsed"][0], "EXT_mesh_gpu_instancing");
}

TEST(GrowTrees, OnlyGrowsTheNamedLots) {
  Case c(good_plants());
  const RunResult r = c.grow(c.t.file("b.glb"), {"--only", "B"});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(plant_node_names(glb_json(cli::read_text(c.t.file("b.glb")))), (std::set<std::string>{"B/0"}));
  const RunResult bad = c.grow(c.t.file("x.glb"), {"--only", "nope"});
  EXPECT_EQ(bad.code, 2) << describe(bad);
}

TEST(GrowTrees, BadPlantsFailOrAreSkipped) {
  const std::vector<std::pair<std::string, Json>> bad = {
      {"unknown species", plant("A/9", "A", "no_such_tree", 10, 3, 3)},
      {"age 1000", plant("A/9", "A", "tilia_cordata", 1000, 3, 3)},
      {"outside every lot", plant("A/9", "A", "tilia_cordata", 10, 35, 3)},
      {"unknown lot", plant("Z/0", "Z", "tilia_cordata", 10, 3, 3)},
  };
  for (const auto& [what, p] : bad) {
    std::vector<Json> ps = good_plants();
    ps.push_back(p);
    Case c(ps);
    const RunResult r = c.grow(c.t.file("scene.glb"));
    EXPECT_EQ(r.code, 1) << what << "\n" << describe(r);
    EXPECT_NE(r.err.find("grow-trees: error:"), std::string::npos) << what;
    EXPECT_EQ(c.t.entries(), (std::vector<std::string>{"lots.geojson", "plants.geojson"})) << what;
    const RunResult s = cli::run_tool(
        "grow-trees",
        {"--units", "metres", "-i", c.plants, "--lots", c.lots, "-o", c.t.file("scene.glb"), "--skip-invalid"}, c.t);
    ASSERT_EQ(s.code, 0) << what << "\n" << describe(s);
    EXPECT_NE(s.err.find("skipped"), std::string::npos) << what;
    EXPECT_EQ(plant_node_names(glb_json(cli::read_text(c.t.file("scene.glb")))).size(), 3u) << what;
  }
}

TEST(GrowTrees, PassesTheKhronosValidator) {
  const std::string missing = cli::gltf_validator_missing();
  if (!missing.empty()) GTEST_SKIP() << missing;
  Case c(good_plants());
  const RunResult r = c.grow(c.t.file("s.glb"), {"--lod", "all"});
  ASSERT_EQ(r.code, 0) << describe(r);
  std::vector<std::string> files;
  for (const std::string s : {"s", "s-reduced", "s-billboard", "s-points"}) files.push_back(c.t.file(s + ".glb"));
  const std::string report = cli::gltf_validator_errors(files, c.t);
  EXPECT_TRUE(report.empty()) << report;
}

}  // namespace

// 5,000 plants on one spot: refused before any growth (the estimate of
// growth/grow.h), with the number and the flag that raises the limit.
TEST(GrowTreesHostile, ThousandsOfPlantsOnOneSpotAreRefusedBeforeGrowing) {
  std::vector<Json> pile;
  for (int i = 0; i < 5000; ++i) pile.push_back(plant("A/" + std::to_string(i), "A", "tilia_cordata", 20, 15, 5));
  Case c(pile);
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = c.grow(c.t.file("s.glb"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("lots.geojson: feature 0 (id 'A')"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("marker cycles"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--max-growth-work"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 20.0);
  EXPECT_FALSE(std::filesystem::exists(c.t.file("s.glb")));
}
