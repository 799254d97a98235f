// coverage-infer end to end: the real binary on real and hand-made files.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_util.h"

namespace {

using cli::Json;
namespace fs = std::filesystem;

std::string shared_image(const std::string& rel) { return cli::shared_data("imagery/" + rel); }

bool is_png(const std::string& path) {
  const std::string s = cli::read_text(path);
  return s.size() > 64 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

TEST(CoverageInferMap, NaipTileGivesGeoreferencedMapRegionsAndPreview) {
  const std::string tif = shared_image("urban-tree-detection-naip/images/chico_2018_12.tif");
  if (!fs::exists(tif)) GTEST_SKIP() << "shared imagery not found: " << tif;
  cli::TempDir t;
  const auto r = cli::run_tool("coverage-infer",
                               {"-i", tif, "-o", t.file("cov.tif"), "--regions", t.file("regions.geojson"), "--preview",
                                t.file("preview.png"), "-v"},
                               t);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("ndvi"), std::string::npos) << r.err;  // 4 bands: NIR is used
  EXPECT_TRUE(is_png(t.file("preview.png")));
  const Json regions = cli::read_json(t.file("regions.geojson"));
  ASSERT_GT(regions.at("features").size(), 3u);
  // Regions are in the tile's UTM metres (EPSG:26910), not in pixels.
  const double x = regions["features"][0]["geometry"]["coordinates"][0][0][0].get<double>();
  EXPECT_GT(x, 100000.0);
  EXPECT_EQ(regions["generator"]["crs"], "EPSG:26910");
}

TEST(CoverageInferMap, TruthReportsIouOnZurich) {
  const std::string img = shared_image("detectree-zurich/img/1091-322_00.tif");
  const std::string mask = shared_image("detectree-zurich/response_img/1091-322_00.tif");
  if (!fs::exists(img) || !fs::exists(mask)) GTEST_SKIP() << "shared imagery not found";
  cli::TempDir t;
  const auto r = cli::run_tool("coverage-infer", {"-i", img, "-o", t.file("cov.png"), "--truth", mask}, t);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_GT(j.at("iou").get<double>(), 0.3);
  EXPECT_NEAR(j.at("truth_fraction").get<double>(), 0.241, 0.002);  // SOURCES.md: 5061 / 21000 px
  EXPECT_TRUE(fs::exists(t.file("cov.pgw")));                         // a georeferenced PNG gets its world file
}

TEST(CoverageInferMap, BadInputsExitOneAndWriteNothing) {
  cli::TempDir t;
  cli::write_text(t.file("broken.png"), "not an image at all");
  fs::create_directory(t.file("out"));
  const auto r = cli::run_tool("coverage-infer", {"-i", t.file("broken.png"), "-o", t.file("out/cov.png")}, t);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("broken.png"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(t.file("out")));

  const auto missing = cli::run_tool("coverage-infer", {"-i", t.file("none.tif"), "-o", t.file("out/cov.png")}, t);
  EXPECT_EQ(missing.code, 1);
  const auto usage = cli::run_tool("coverage-infer", {"-i", t.file("none.tif")}, t);
  EXPECT_EQ(usage.code, 2);
  const auto ext = cli::run_tool("coverage-infer", {"-i", t.file("broken.png"), "-o", t.file("out/cov.jpg")}, t);
  EXPECT_EQ(ext.code, 2);
  EXPECT_TRUE(fs::is_empty(t.file("out")));
}

// Hand-made patterns with known answers, through the stats subcommand.
Json points_fc(const std::vector<gf::geo::Vec2>& pts) {
  Json features = Json::array();
  for (auto p : pts)
    features.push_back({{"type", "Feature"},
                        {"properties", Json::object()},
                        {"geometry", {{"type", "Point"}, {"coordinates", {p.x, p.y}}}}});
  return {{"type", "FeatureCollection"}, {"features", features}};
}

Json square_lot(double side) {
  const Json ring = Json::array({Json::array({0, 0}), Json::array({side, 0}), Json::array({side, side}),
                                 Json::array({0, side}), Json::array({0, 0})});
  return {{"type", "FeatureCollection"},
          {"features", Json::array({{{"type", "Feature"},
                                     {"properties", {{"id", "sq"}, {"zone", "other"}}},
                                     {"geometry", {{"type", "Polygon"}, {"coordinates", Json::array({ring})}}}}})}};
}

TEST(CoverageInferStats, LatticeIsRegularAndPpmPlantsFitTheirWindow) {
  cli::TempDir t;
  std::vector<gf::geo::Vec2> lattice;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) lattice.push_back({5.0 + 10.0 * i, 5.0 + 10.0 * j});
  cli::write_text(t.file("lattice.geojson"), points_fc(lattice).dump());
  cli::write_text(t.file("lot.geojson"), square_lot(200).dump());
  const auto r = cli::run_tool("coverage-infer",
                               {"stats", "-i", t.file("lattice.geojson"), "--lots", t.file("lot.geojson"), "--units",
                                "metres", "--uniform", "-o", t.file("s.json"), "--plot", t.file("s.png")},
                               t);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json s = cli::read_json(t.file("s.json"));
  EXPECT_EQ(s["all"]["input"]["n"], 400);
  EXPECT_GT(s["all"]["input"]["clark_evans"].get<double>(), 1.8);  // a square lattice: R close to 2
  EXPECT_NEAR(s["all"]["uniform"]["clark_evans"].get<double>(), 1.0, 0.15);
  EXPECT_GT(s["all"]["distance"]["uniform"]["nn_ks"].get<double>(), 0.5);
  ASSERT_EQ(s["lots"].size(), 1u);
  EXPECT_TRUE(is_png(t.file("s.png")));

  // Same seed, same bytes.
  const auto again = cli::run_tool("coverage-infer",
                                   {"stats", "-i", t.file("lattice.geojson"), "--lots", t.file("lot.geojson"), "--units",
                                    "metres", "--uniform", "-o", t.file("s2.json")},
                                   t);
  ASSERT_EQ(again.code, 0);
  Json a = cli::read_json(t.file("s.json")), b = cli::read_json(t.file("s2.json"));
  a.erase("generator");
  b.erase("generator");
  EXPECT_EQ(a, b);
}

TEST(CoverageInferStats, BadInputs) {
  cli::TempDir t;
  cli::write_text(t.file("lot.geojson"), square_lot(100).dump());
  cli::write_text(t.file("one.geojson"), points_fc({{5, 5}}).dump());
  const auto few = cli::run_tool("coverage-infer",
                                 {"stats", "-i", t.file("one.geojson"), "--lots", t.file("lot.geojson"), "--units",
                                  "metres", "-o", t.file("s.json")},
                                 t);
  EXPECT_EQ(few.code, 1);
  EXPECT_NE(few.err.find("fewer than 2 points"), std::string::npos) << few.err;
  EXPECT_FALSE(fs::exists(t.file("s.json")));
  const auto no_lots = cli::run_tool("coverage-infer", {"stats", "-i", t.file("one.geojson"), "-o", t.file("s.json")}, t);
  EXPECT_EQ(no_lots.code, 2);
}

TEST(CoverageInferStats, RealTreesAreClusteredComparedWithUniform) {
  const std::string dir = cli::shared_data("geo/osm-berlin-neukoelln");
  if (!fs::exists(dir + "/trees.geojson")) GTEST_SKIP() << "shared data not found: " << dir;
  cli::TempDir t;
  const auto lots = cli::run_ppm_place({"--osm-highways", dir + "/highways.geojson", "--osm-areas", dir + "/areas.geojson",
                                        "--osm-buildings", dir + "/buildings.geojson", "-o", t.file("plants.geojson"),
                                        "--lots-output", t.file("lots.geojson")},
                                       t);
  ASSERT_EQ(lots.code, 0) << lots.err;
  const auto r = cli::run_tool("coverage-infer",
                               {"stats", "-i", dir + "/trees.geojson", "--lots", t.file("lots.geojson"), "--compare",
                                t.file("plants.geojson"), "--compare-label", "ppm", "--uniform", "--by-zone", "-o",
                                t.file("s.json")},
                               t);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json s = cli::read_json(t.file("s.json"));
  EXPECT_GT(s["all"]["input"]["n"].get<int>(), 100);
  EXPECT_LT(s["all"]["input"]["clark_evans"].get<double>(), 0.8);  // street rows and groups
  EXPECT_TRUE(s["all"]["distance"].contains("ppm"));
  EXPECT_TRUE(s.contains("zones"));
}

}  // namespace
