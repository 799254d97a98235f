// End-to-end tests of grow-trees --tiles (growth/tiles.h): an OGC 3D Tiles
// 1.1 tileset whose structure, bounding volumes, ECEF transform and GLBs
// are checked here independently of the writer, and whose sharded runs
// (--shard K/N, then merge --tiles) give the one-machine tiles and
// tileset byte for byte for N = 1, 3 and 8.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using cli::Json;
using cli::RunResult;
using cli::TempDir;
namespace fs = std::filesystem;

std::string describe(const RunResult& r) {
  return r.command + "\nexit " + std::to_string(r.code) + "\nstderr: " + r.err;
}

// Twelve 30 x 45 m lots in lon/lat near Berlin, planted by ppm-place; the
// plants and the lots as placed are the inputs of grow-trees.
struct Site {
  TempDir t;
  std::string plants = t.file("plants.geojson"), lots = t.file("lots.geojson");
  Site() {
    std::vector<Json> features;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        const double lon = 13.44 + 0.0007 * i, lat = 52.47 + 0.0005 * j;  // ~48 m x 56 m apart
        const Json ring = {
            {lon, lat}, {lon + 0.00044, lat}, {lon + 0.00044, lat + 0.0004}, {lon, lat + 0.0004}, {lon, lat}};
        features.push_back({{"type", "Feature"},
                            {"properties",
                             {{"id", "lot-" + std::to_string(j * 4 + i)},
                              {"zone", "other"},
                              {"strategy", "random"},
                              {"ppm", {{"mu", 8.0}, {"sigma", 0.5}}}}},
                            {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}});
      }
    cli::write_text(t.file("in.geojson"), cli::feature_collection(features).dump());
    const RunResult r =
        cli::run_ppm_place({"-i", t.file("in.geojson"), "-o", plants, "--lots-output", lots, "--seed", "4"}, t);
    EXPECT_EQ(r.code, 0) << describe(r);
  }
  // 60 m tiles unless `extra` gives --tile-size.
  RunResult grow(const std::vector<std::string>& extra) const {
    std::vector<std::string> args = {"-i", plants, "--lots", lots, "--seed", "4", "-q"};
    if (std::find(extra.begin(), extra.end(), "--tile-size") == extra.end())
      args.insert(args.end(), {"--tile-size", "60"});
    args.insert(args.end(), extra.begin(), extra.end());
    return cli::run_tool("grow-trees", args, t);
  }
};

using Box = std::array<double, 6>;  // min x y z, max x y z

Box box_of(const Json& bv) {
  const Json& b = bv.at("box");
  EXPECT_EQ(b.size(), 12u);
  for (int i : {4, 5, 6, 8, 9, 10}) EXPECT_EQ(b[i].get<double>(), 0.0) << "axis-aligned boxes";
  const double cx = b[0], cy = b[1], cz = b[2], hx = b[3], hy = b[7], hz = b[11];
  EXPECT_GE(hx, 0.0);
  EXPECT_GE(hy, 0.0);
  EXPECT_GE(hz, 0.0);
  return {cx - hx, cy - hy, cz - hz, cx + hx, cy + hy, cz + hz};
}

bool inside(const Box& inner, const Box& outer, double tol) {
  for (int i = 0; i < 3; ++i)
    if (inner[i] < outer[i] - tol || inner[i + 3] > outer[i + 3] + tol) return false;
  return true;
}

// What a content GLB draws, in the tileset frame (glTF y up turned z up):
// every node's translation plus its meshes' POSITION bounds.
Box content_bounds(const Json& gltf) {
  Box b{1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
  for (const Json& node : gltf.at("nodes")) {
    if (!node.contains("mesh") || node.contains("extensions")) continue;  // instanced billboards: see below
    const Json t = node.value("translation", Json::array({0.0, 0.0, 0.0}));
    for (const Json& prim : gltf["meshes"][node["mesh"].get<std::size_t>()]["primitives"]) {
      const Json& acc = gltf["accessors"][prim["attributes"]["POSITION"].get<std::size_t>()];
      for (int corner = 0; corner < 8; ++corner) {
        const double x = (corner & 1 ? acc["max"][0] : acc["min"][0]).get<double>() + t[0].get<double>();
        const double y = (corner & 2 ? acc["max"][1] : acc["min"][1]).get<double>() + t[1].get<double>();
        const double z = (corner & 4 ? acc["max"][2] : acc["min"][2]).get<double>() + t[2].get<double>();
        const std::array<double, 3> p{x, -z, y};
        for (int i = 0; i < 3; ++i) {
          b[i] = std::min(b[i], p[i]);
          b[i + 3] = std::max(b[i + 3], p[i]);
        }
      }
    }
  }
  return b;
}

// Walks the tileset: geometric errors fall towards the leaves, children lie
// in their parents' boxes, every content exists and draws inside its box.
void check_tile(const Json& tile, const Box* parent, double parent_error, const fs::path& dir, int depth,
                std::size_t& contents, std::vector<std::string>& uris) {
  const Box box = box_of(tile.at("boundingVolume"));
  const double error = tile.at("geometricError").get<double>();
  EXPECT_GE(error, 0.0);
  EXPECT_LE(error, parent_error) << "depth " << depth;
  if (parent) {
    EXPECT_TRUE(inside(box, *parent, 1e-6)) << "a child's box leaves its parent's, depth " << depth;
  }
  if (tile.contains("refine")) {
    EXPECT_TRUE(tile["refine"] == "REPLACE" || tile["refine"] == "ADD");
  }
  if (tile.contains("content")) {
    const std::string uri = tile["content"].at("uri");
    uris.push_back(uri);
    ASSERT_TRUE(fs::is_regular_file(dir / uri)) << uri;
    const Json gltf = cli::glb_json(cli::read_text((dir / uri).string()));
    ASSERT_TRUE(gltf.is_object()) << uri << " is not a GLB";
    if (uri.find("billboard") == std::string::npos) {
      const Box drawn = content_bounds(gltf);
      EXPECT_TRUE(inside(drawn, box, 2e-3)) << uri << " draws outside its bounding box";
    }
    ++contents;
  }
  if (!tile.contains("children")) {
    EXPECT_EQ(error, 0.0) << "a leaf tile is the full detail";
    return;
  }
  EXPECT_FALSE(tile["children"].empty()) << "the schema wants children to hold one tile at least, or be left out";
  for (const Json& c : tile["children"]) check_tile(c, &box, error, dir, depth + 1, contents, uris);
}

TEST(GrowTreesTiles, ATilesetOfBoundedGlbsOnTheEllipsoid) {
  Site s;
  const fs::path dir = s.t.path() / "tiles-one";
  const RunResult r = s.grow({"--tiles", dir.string()});
  ASSERT_EQ(r.code, 0) << describe(r);
  const Json ts = cli::read_json((dir / "tileset.json").string());
  EXPECT_EQ(ts.at("asset").at("version"), "1.1");
  const Json& root = ts.at("root");
  EXPECT_TRUE(root.contains("refine")) << "the schema wants refine on the root tile";
  const double top = ts.at("geometricError").get<double>();
  std::size_t contents = 0;
  std::vector<std::string> uris;
  check_tile(root, nullptr, top, dir, 0, contents, uris);
  EXPECT_GE(root.at("children").size(), 4u) << "60 m tiles over a 190 x 130 m site";
  EXPECT_EQ(contents, 4 * root["children"].size());
  // Every file written is content of the tileset.
  std::vector<std::string> files = cli::files_under(dir, "shards/");
  files.erase(std::remove(files.begin(), files.end(), "tileset.json"), files.end());
  std::sort(uris.begin(), uris.end());
  EXPECT_EQ(files, uris);

  // The transform: the origin on the WGS 84 ellipsoid, z along its normal,
  // x east and y north (turned by the grid convergence), metres.
  const Json& extras = ts["asset"]["extras"];
  const double lon = extras.at("origin_lon").get<double>() * M_PI / 180,
               lat = extras.at("origin_lat").get<double>() * M_PI / 180;
  const double a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f);
  const double n = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
  const std::array<double, 3> origin{n * std::cos(lat) * std::cos(lon), n * std::cos(lat) * std::sin(lon),
                                     n * (1 - e2) * std::sin(lat)};
  const std::array<double, 3> up{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
  const std::array<double, 3> east{-std::sin(lon), std::cos(lon), 0.0};
  ASSERT_TRUE(root.contains("transform"));
  const Json& m = root["transform"];
  ASSERT_EQ(m.size(), 16u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m[12 + i].get<double>(), origin[i], 1e-3) << "translation " << i;
    EXPECT_NEAR(m[8 + i].get<double>(), up[i], 1e-6) << "up " << i;
  }
  double ex = 0, dot_up = 0, dot_east = 0;
  for (int i = 0; i < 3; ++i) {
    ex += m[i].get<double>() * m[i].get<double>();
    dot_up += m[i].get<double>() * up[i];
    dot_east += m[i].get<double>() * east[i];
  }
  EXPECT_NEAR(std::sqrt(ex), 1.0, 1e-3) << "UTM scale within 0.1 %";
  EXPECT_NEAR(dot_up, 0.0, 1e-6);
  EXPECT_GT(dot_east, std::cos(3.0 * M_PI / 180)) << "x is east to within the grid convergence";

  const std::string missing = cli::gltf_validator_missing();
  if (!missing.empty()) GTEST_SKIP() << missing;
  std::vector<std::string> glbs;
  for (const std::string& u : uris) glbs.push_back((dir / u).string());
  const std::string report = cli::gltf_validator_errors(glbs, s.t);
  EXPECT_TRUE(report.empty()) << report;
}

TEST(GrowTreesTiles, ShardsMergeToTheOneMachineTilesetByteForByte) {
  Site s;
  const fs::path one = s.t.path() / "one";
  ASSERT_EQ(s.grow({"--tiles", one.string()}).code, 0);
  const std::vector<std::string> files = cli::files_under(one, "shards/");
  ASSERT_GT(files.size(), 8u);
  for (int n : {1, 3, 8}) {
    const fs::path dir = s.t.path() / ("n" + std::to_string(n));
    for (int k = n - 1; k >= 0; --k) {
      const RunResult r = s.grow({"--tiles", dir.string(), "--shard", std::to_string(k) + "/" + std::to_string(n)});
      ASSERT_EQ(r.code, 0) << describe(r);
    }
    EXPECT_FALSE(fs::exists(dir / "tileset.json")) << "the merge writes it";
    const RunResult m = cli::run_tool("grow-trees", {"merge", "--tiles", dir.string()}, s.t);
    ASSERT_EQ(m.code, 0) << describe(m);
    EXPECT_EQ(cli::files_under(dir, "shards/"), files) << "N = " << n;
    for (const std::string& f : files)
      EXPECT_TRUE(cli::read_text((dir / f).string()) == cli::read_text((one / f).string())) << "N = " << n << ": " << f;
  }
}

TEST(GrowTreesTiles, ShardsWithoutTilesMergeToo) {
  // One tile over the whole site: of three shards two grow nothing and
  // record no tiles; the merge is still the one-machine tileset.
  Site s;
  const fs::path one = s.t.path() / "one", dir = s.t.path() / "three";
  ASSERT_EQ(s.grow({"--tiles", one.string(), "--tile-size", "5000"}).code, 0);
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(s.grow({"--tiles", dir.string(), "--tile-size", "5000", "--shard", std::to_string(k) + "/3"}).code, 0);
  ASSERT_EQ(cli::run_tool("grow-trees", {"merge", "--tiles", dir.string()}, s.t).code, 0);
  const std::vector<std::string> files = cli::files_under(one, "shards/");
  EXPECT_EQ(files.size(), 5u) << "one tile of four levels, and the tileset";
  EXPECT_EQ(cli::files_under(dir, "shards/"), files);
  for (const std::string& f : files)
    EXPECT_TRUE(cli::read_text((dir / f).string()) == cli::read_text((one / f).string())) << f;
  std::size_t empty = 0;
  for (int k = 0; k < 3; ++k)
    if (cli::read_json((dir / "shards" / (std::to_string(k) + "-of-3.json")).string())["tiles"].empty()) ++empty;
  EXPECT_EQ(empty, 2u);
}

TEST(GrowTreesTiles, BadShardsAndMergesFailAndWriteNoTileset) {
  Site s;
  const fs::path dir = s.t.path() / "d";
  EXPECT_EQ(s.grow({"--shard", "0/2", "-o", s.t.file("x.glb")}).code, 2) << "--shard needs --tiles";
  EXPECT_EQ(s.grow({"--tiles", dir.string(), "--shard", "0/2", "-o", s.t.file("x.glb")}).code, 2);
  EXPECT_EQ(s.grow({"--tiles", dir.string(), "--shard", "2/2"}).code, 2);
  EXPECT_EQ(s.grow({}).code, 2) << "neither -o nor --tiles";
  ASSERT_EQ(s.grow({"--tiles", dir.string(), "--shard", "0/3"}).code, 0);
  ASSERT_EQ(s.grow({"--tiles", dir.string(), "--shard", "2/3"}).code, 0);
  const RunResult missing = cli::run_tool("grow-trees", {"merge", "--tiles", dir.string()}, s.t);
  EXPECT_EQ(missing.code, 1) << describe(missing);
  EXPECT_NE(missing.err.find("shard 1/3"), std::string::npos) << missing.err;
  // A shard of another run (another seed) in the same folder.
  std::vector<std::string> args = {"-i",          s.plants, "--lots",  s.lots,       "--seed",  "5",  "-q",
                                   "--tile-size", "60",     "--tiles", dir.string(), "--shard", "1/3"};
  ASSERT_EQ(cli::run_tool("grow-trees", args, s.t).code, 0);
  const RunResult other = cli::run_tool("grow-trees", {"merge", "--tiles", dir.string()}, s.t);
  EXPECT_EQ(other.code, 1) << describe(other);
  EXPECT_NE(other.err.find("another run"), std::string::npos) << other.err;
  EXPECT_FALSE(fs::exists(dir / "tileset.json"));
  const RunResult nothing = cli::run_tool("grow-trees", {"merge", "--tiles", s.t.file("none")}, s.t);
  EXPECT_EQ(nothing.code, 1) << describe(nothing);
}

}  // namespace
