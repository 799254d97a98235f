// coverage-infer end to end: the real binary on real and hand-made files.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cli_util.h"
#include "coverage/raster.h"
#include "geo/crs.h"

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
  // As PNG: world file and .prj beside it.
  const auto p = cli::run_tool("coverage-infer", {"-i", tif, "-o", t.file("cov.png")}, t);
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_TRUE(fs::exists(t.file("cov.pgw")));
  EXPECT_NE(cli::read_text(t.file("cov.prj")).find("NAD_1983_UTM_Zone_10N"), std::string::npos);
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
  EXPECT_TRUE(fs::exists(t.file("cov.pgw")));                       // a georeferenced PNG gets its world file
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

// gdalinfo's report on `path` ("" when gdalinfo fails).
std::string gdalinfo(const std::string& path, const cli::TempDir& t) {
  const auto r = cli::run_program("gdalinfo", {"--config", "GDAL_PAM_ENABLED", "NO", path}, t);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? r.out : "";
}

bool have_gdalinfo() { return std::system("gdalinfo --version >/dev/null 2>&1") == 0; }

// Coverage GeoTIFFs are GDAL's: any CRS (an EPSG code or WKT only), a COG on
// request, the same bytes for the same input; a .prj for any CRS.
TEST(CoverageInferMap, GeoTiffsCarryAnyCrsAndCogIsOnRequest) {
  const std::string img = std::string(GF_TEST_DATA) + "/hostile/forestry/train-image.png";  // 16 x 16, no georeference
  cli::TempDir t;
  const std::string extent = "2683000,1248000,2683008,1248008";
  auto map = [&](const std::string& out, const std::string& crs, std::vector<std::string> more = {}) {
    std::vector<std::string> args = {"-i", img, "-o", t.file(out), "--extent", extent, "--crs", crs};
    args.insert(args.end(), more.begin(), more.end());
    return cli::run_tool("coverage-infer", args, t);
  };
  for (const char* out : {"lv95.tif", "lv95-again.tif"}) {
    const auto r = map(out, "EPSG:2056");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(cli::read_text(t.file("lv95.tif")), cli::read_text(t.file("lv95-again.tif")));
  ASSERT_EQ(map("lv95-cog.tif", "EPSG:2056", {"--cog"}).code, 0);
  ASSERT_EQ(map("lv95-cog-again.tif", "EPSG:2056", {"--cog"}).code, 0);
  EXPECT_EQ(cli::read_text(t.file("lv95-cog.tif")), cli::read_text(t.file("lv95-cog-again.tif")));
  EXPECT_NE(cli::read_text(t.file("lv95.tif")), cli::read_text(t.file("lv95-cog.tif")));
  const std::string laea =
      "PROJCRS[\"Custom LAEA Zurich\",BASEGEOGCRS[\"WGS 84\",DATUM[\"World Geodetic System 1984\",ELLIPSOID[\"WGS "
      "84\",6378137,298.257223563]]],CONVERSION[\"LAEA\",METHOD[\"Lambert Azimuthal Equal Area\",ID[\"EPSG\",9820]],"
      "PARAMETER[\"Latitude of natural origin\",47.37,ANGLEUNIT[\"degree\",0.0174532925199433]],"
      "PARAMETER[\"Longitude of natural origin\",8.54,ANGLEUNIT[\"degree\",0.0174532925199433]],"
      "PARAMETER[\"False easting\",0,LENGTHUNIT[\"metre\",1]],PARAMETER[\"False northing\",0,LENGTHUNIT[\"metre\",1]]],"
      "CS[Cartesian,2],AXIS[\"easting\",east,ORDER[1],LENGTHUNIT[\"metre\",1]],"
      "AXIS[\"northing\",north,ORDER[2],LENGTHUNIT[\"metre\",1]]]";
  const auto l = map("laea.tif", laea, {"-v"});
  ASSERT_EQ(l.code, 0) << l.err;
  EXPECT_NE(l.err.find("georeferenced in Custom LAEA Zurich"), std::string::npos) << l.err;
  // Read back by the tools themselves: the same transform and CRS.
  const gf::coverage::Raster back = gf::coverage::read_raster(t.file("laea.tif"));
  ASSERT_TRUE(back.georef.valid);
  EXPECT_DOUBLE_EQ(back.georef.origin_x, 2683000);
  EXPECT_DOUBLE_EQ(back.georef.origin_y, 1248008);
  EXPECT_DOUBLE_EQ(back.georef.pixel_x, 0.5);
  EXPECT_TRUE(gf::geo::Crs::parse(back.georef.crs, "back").equivalent(gf::geo::Crs::parse(laea, "given")));
  // A .prj for a state plane CRS in US feet beside a PNG.
  ASSERT_EQ(map("mass.png", "EPSG:2249").code, 0);
  EXPECT_NE(cli::read_text(t.file("mass.prj")).find("Massachusetts"), std::string::npos);
  EXPECT_TRUE(fs::exists(t.file("mass.pgw")));
  // --cog is for GeoTIFFs; an unknown CRS is a usage error: exit 2, nothing written.
  cli::TempDir u;
  const auto png_cog =
      cli::run_tool("coverage-infer", {"-i", img, "-o", u.file("x.png"), "--extent", extent, "--cog"}, u);
  EXPECT_EQ(png_cog.code, 2) << png_cog.err;
  EXPECT_NE(png_cog.err.find("--cog"), std::string::npos) << png_cog.err;
  const auto bad_crs =
      cli::run_tool("coverage-infer", {"-i", img, "-o", u.file("x.tif"), "--extent", extent, "--crs", "EPSG:0"}, u);
  EXPECT_EQ(bad_crs.code, 2) << bad_crs.err;
  EXPECT_TRUE(u.entries().empty());

  if (!have_gdalinfo()) GTEST_SKIP() << "gdalinfo not found (Debian: gdal-bin; scripts/install-deps installs it)";
  const std::string info = gdalinfo(t.file("lv95.tif"), t);
  EXPECT_NE(info.find("CH1903+ / LV95"), std::string::npos) << info;
  EXPECT_NE(info.find("ID[\"EPSG\",2056]"), std::string::npos) << info;
  EXPECT_NE(info.find("Origin = (2683000.000000000000000,1248008.000000000000000)"), std::string::npos) << info;
  EXPECT_NE(info.find("COMPRESSION=DEFLATE"), std::string::npos) << info;
  EXPECT_EQ(info.find("LAYOUT=COG"), std::string::npos) << info;
  const std::string cog = gdalinfo(t.file("lv95-cog.tif"), t);
  EXPECT_NE(cog.find("LAYOUT=COG"), std::string::npos) << cog;
  EXPECT_NE(cog.find("CH1903+ / LV95"), std::string::npos) << cog;
  const std::string custom = gdalinfo(t.file("laea.tif"), t);
  EXPECT_NE(custom.find("Lambert Azimuthal Equal Area"), std::string::npos) << custom;
  EXPECT_NE(custom.find("8.54"), std::string::npos) << custom;
}

// A COG larger than a tile gets overviews, and GDAL calls it a COG.
TEST(CoverageInferMap, LargeCogHasOverviews) {
  if (!have_gdalinfo()) GTEST_SKIP() << "gdalinfo not found (Debian: gdal-bin; scripts/install-deps installs it)";
  cli::TempDir t;
  const int w = 1300, h = 700;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = ((i % w) / 9 + (i / w) / 13) % 2 ? 255 : 0;
  gf::coverage::GeoReference g;
  g.valid = true;
  g.origin_x = 597000, g.origin_y = 4402000, g.pixel_x = 0.6, g.pixel_y = -0.6, g.crs = "EPSG:26910";
  gf::coverage::GeoTiffOptions o;
  o.cog = true;
  cli::write_text(t.file("big.tif"), gf::coverage::encode_coverage(mask, w, h, g, t.file("big.tif"), o));
  const std::string info = gdalinfo(t.file("big.tif"), t);
  EXPECT_NE(info.find("LAYOUT=COG"), std::string::npos) << info;
  EXPECT_NE(info.find("Block=512x512"), std::string::npos) << info;
  EXPECT_NE(info.find("Overviews: 650x350"), std::string::npos) << info;
  EXPECT_NE(info.find("NAD83 / UTM zone 10N"), std::string::npos) << info;
  const gf::coverage::Raster r = gf::coverage::read_raster(t.file("big.tif"));
  ASSERT_EQ(r.width, w);
  for (std::size_t i = 0; i < mask.size(); ++i) ASSERT_EQ(std::lround(r.data[i] * 255), mask[i]) << i;
  EXPECT_EQ(r.georef.crs, "EPSG:26910");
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
                                   {"stats", "-i", t.file("lattice.geojson"), "--lots", t.file("lot.geojson"),
                                    "--units", "metres", "--uniform", "-o", t.file("s2.json")},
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
  const auto no_lots =
      cli::run_tool("coverage-infer", {"stats", "-i", t.file("one.geojson"), "-o", t.file("s.json")}, t);
  EXPECT_EQ(no_lots.code, 2);
}

TEST(CoverageInferStats, RealTreesAreClusteredComparedWithUniform) {
  const std::string dir = cli::shared_data("geo/osm-berlin-neukoelln");
  if (!fs::exists(dir + "/trees.geojson")) GTEST_SKIP() << "shared data not found: " << dir;
  cli::TempDir t;
  const auto lots = cli::run_ppm_place(
      {"--osm-highways", dir + "/highways.geojson", "--osm-areas", dir + "/areas.geojson", "--osm-buildings",
       dir + "/buildings.geojson", "-o", t.file("plants.geojson"), "--lots-output", t.file("lots.geojson")},
      t);
  ASSERT_EQ(lots.code, 0) << lots.err;
  const auto r = cli::run_tool(
      "coverage-infer",
      {"stats", "-i", dir + "/trees.geojson", "--lots", t.file("lots.geojson"), "--compare", t.file("plants.geojson"),
       "--compare-label", "ppm", "--uniform", "--by-zone", "-o", t.file("s.json")},
      t);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json s = cli::read_json(t.file("s.json"));
  EXPECT_GT(s["all"]["input"]["n"].get<int>(), 100);
  EXPECT_LT(s["all"]["input"]["clark_evans"].get<double>(), 0.8);  // street rows and groups
  EXPECT_TRUE(s["all"]["distance"].contains("ppm"));
  EXPECT_TRUE(s.contains("zones"));
}

}  // namespace

namespace {

Json lot_fc(const std::vector<std::array<double, 4>>& boxes) {
  Json features = Json::array();
  int k = 0;
  for (const auto& b : boxes) {
    const Json ring = Json::array({Json::array({b[0], b[1]}), Json::array({b[2], b[1]}), Json::array({b[2], b[3]}),
                                   Json::array({b[0], b[3]}), Json::array({b[0], b[1]})});
    features.push_back({{"type", "Feature"},
                        {"properties", {{"id", "lot-" + std::to_string(k++)}, {"zone", "other"}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", Json::array({ring})}}}});
  }
  return {{"type", "FeatureCollection"}, {"features", features}};
}

}  // namespace

// A tree inventory on a lattice, a row along an edge and an empty lot:
// fit gives lots that ppm-place reads, with about as many plants as trees.
TEST(CoverageInferFit, InventoryToLotsThatPlantTheSameCount) {
  cli::TempDir t;
  std::vector<gf::geo::Vec2> trees;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 8; ++i) trees.push_back({6.0 + 11.0 * i, 6.0 + 11.0 * j});  // lot-0: 90 x 70
  for (int i = 0; i < 10; ++i) trees.push_back({105.0 + 9.0 * i, 102.0});           // lot-1: a row near its edge
  cli::write_text(t.file("trees.geojson"), points_fc(trees).dump());
  cli::write_text(t.file("lots.geojson"), lot_fc({{0, 0, 90, 70}, {100, 60, 200, 104}, {0, 80, 60, 140}}).dump());
  const auto r = cli::run_tool("coverage-infer",
                               {"fit", "-i", t.file("trees.geojson"), "--lots", t.file("lots.geojson"), "--units",
                                "metres", "-o", t.file("fitted.geojson")},
                               t);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json fitted = cli::read_json(t.file("fitted.geojson"));
  ASSERT_EQ(fitted["features"].size(), 3u);
  for (const Json& f : fitted["features"]) {
    const Json& p = f["properties"];
    ASSERT_TRUE(p.contains("strategy")) << p.dump();
    ASSERT_TRUE(p.contains("inferred")) << p.dump();
  }
  EXPECT_EQ(fitted["features"][2]["properties"]["inferred"]["points"], 0);
  EXPECT_EQ(fitted["features"][2]["properties"]["ppm"]["tau"], 0.0);

  const auto placed =
      cli::run_ppm_place({"-i", t.file("fitted.geojson"), "--units", "metres", "-o", t.file("plants.geojson")}, t);
  ASSERT_EQ(placed.code, 0) << placed.err;
  const auto by_lot = cli::by_lot(cli::load_plants(t.file("plants.geojson")));
  EXPECT_EQ(by_lot.count("lot-2"), 0u);
  ASSERT_TRUE(by_lot.count("lot-0"));
  EXPECT_NEAR(static_cast<double>(by_lot.at("lot-0").size()), 48.0, 20.0);  // tau calibrated to the count
}

TEST(CoverageInferTrain, SmallTrainingIsReproducibleAndUsable) {
  cli::TempDir t;
  const std::vector<std::string> args = {"train", "--pairs", "80", "--test-pairs", "30", "--seed", "5"};
  auto with = [&](std::vector<std::string> a, const std::string& model, const std::string& report) {
    a.insert(a.end(), {"--model-out", t.file(model), "--report", t.file(report)});
    return a;
  };
  const auto r1 = cli::run_tool("coverage-infer", with(args, "m1.yml.gz", "r1.json"), t);
  ASSERT_EQ(r1.code, 0) << r1.err;
  const auto r2 = cli::run_tool("coverage-infer", with(args, "m2.yml.gz", "r2.json"), t);
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(cli::read_text(t.file("m1.yml.gz")), cli::read_text(t.file("m2.yml.gz")));  // same seed, same model
  const Json report = cli::read_json(t.file("r1.json"));
  EXPECT_EQ(report["train_pairs"], 80);
  EXPECT_GT(report["accuracy"].get<double>(), 1.0 / 6.0);  // better than chance even when tiny

  const auto same_seed = cli::run_tool(
      "coverage-infer", {"train", "--pairs", "80", "--test-seed", "1", "--model-out", t.file("m3.yml.gz")}, t);
  EXPECT_EQ(same_seed.code, 2);  // the held-out seed must differ
  EXPECT_FALSE(fs::exists(t.file("m3.yml.gz")));

  cli::write_text(t.file("broken.yml.gz"), "not a model");
  cli::write_text(t.file("trees.geojson"), points_fc({{5, 5}, {15, 5}, {25, 5}}).dump());
  cli::write_text(t.file("lots.geojson"), lot_fc({{0, 0, 40, 20}}).dump());
  const auto bad = cli::run_tool("coverage-infer",
                                 {"fit", "-i", t.file("trees.geojson"), "--lots", t.file("lots.geojson"), "--units",
                                  "metres", "--model", t.file("broken.yml.gz"), "-o", t.file("f.geojson")},
                                 t);
  EXPECT_EQ(bad.code, 1);
  EXPECT_FALSE(fs::exists(t.file("f.geojson")));
}

TEST(CoverageInferReconstruct, CoveredRegionsOfANaipTileBecomeLots) {
  const std::string tif = shared_image("urban-tree-detection-naip/images/chico_2018_12.tif");
  if (!fs::exists(tif)) GTEST_SKIP() << "shared imagery not found: " << tif;
  cli::TempDir t;
  const auto map =
      cli::run_tool("coverage-infer", {"-i", tif, "-o", t.file("cov.tif"), "--regions", t.file("regions.geojson")}, t);
  ASSERT_EQ(map.code, 0) << map.err;
  // One lot over the middle of the tile, in its UTM metres.
  double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
  const Json regions = cli::read_json(t.file("regions.geojson"));
  ASSERT_GT(regions["features"].size(), 0u);
  for (const Json& f : regions["features"])
    for (const Json& ring : f["geometry"]["coordinates"])
      for (const Json& c : ring) {
        minx = std::min(minx, c[0].get<double>());
        maxx = std::max(maxx, c[0].get<double>());
        miny = std::min(miny, c[1].get<double>());
        maxy = std::max(maxy, c[1].get<double>());
      }
  const double cx = 0.5 * (minx + maxx), cy = 0.5 * (miny + maxy);
  cli::write_text(t.file("lots.geojson"), lot_fc({{cx - 50, cy - 50, cx + 50, cy + 50}}).dump());
  const auto r = cli::run_tool("coverage-infer",
                               {"reconstruct", "-i", t.file("cov.tif"), "--lots", t.file("lots.geojson"), "--units",
                                "metres", "-o", t.file("veg.geojson"), "--preview", t.file("rec.png"), "--image", tif},
                               t);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(is_png(t.file("rec.png")));
  const Json veg = cli::read_json(t.file("veg.geojson"));
  ASSERT_GT(veg["features"].size(), 0u);
  for (const Json& f : veg["features"]) {
    EXPECT_EQ(f["properties"]["lot_id"], "lot-0");
    EXPECT_TRUE(f["properties"]["ppm"].contains("mu"));
    for (const Json& c : f["geometry"]["coordinates"][0]) {
      EXPECT_GE(c[0].get<double>(), cx - 50 - 1e-6);
      EXPECT_LE(c[0].get<double>(), cx + 50 + 1e-6);
    }
  }
  const auto placed =
      cli::run_ppm_place({"-i", t.file("veg.geojson"), "--units", "metres", "-o", t.file("p.geojson")}, t);
  ASSERT_EQ(placed.code, 0) << placed.err;
  EXPECT_GT(cli::load_plants(t.file("p.geojson")).size(), 0u);
}

// Lon/lat lots against maps in Web Mercator and in lon/lat: the covered
// regions come back where the map shows them (a lon/lat box of about
// 34 x 44 m), within a pixel or two.
TEST(CoverageInferReconstruct, MapsInWebMercatorAndLonLatMeetLonLatLots) {
  constexpr double lon0 = -121.84, lat0 = 39.73, kDeg = M_PI / 180.0;
  const double veg[4] = {lon0 - 0.0003, lat0 - 0.0002, lon0 + 0.0001, lat0 + 0.0002};  // covered lon/lat box
  cli::TempDir t;
  Json lots = lot_fc({{lon0 - 0.0006, lat0 - 0.00045, lon0 + 0.0006, lat0 + 0.00045}});
  cli::write_text(t.file("lots.geojson"), lots.dump());
  struct Case {
    const char* crs;
    double (*x)(double lon);
    double (*y)(double lat);
    double pixel;
  };
  const Case cases[] = {{"EPSG:3857", [](double lon) { return 6378137.0 * lon * kDeg; },
                         [](double lat) { return 6378137.0 * std::log(std::tan(M_PI / 4 + lat * kDeg / 2)); }, 0.5},
                        {"EPSG:4326", [](double lon) { return lon; }, [](double lat) { return lat; }, 0.000005}};
  for (const Case& c : cases) {
    // A map over lon0 +- 0.001, lat0 +- 0.001 in the case's CRS.
    gf::coverage::GeoReference g;
    g.valid = true;
    g.crs = c.crs;
    g.origin_x = c.x(lon0 - 0.001);
    g.origin_y = c.y(lat0 + 0.001);
    g.pixel_x = c.pixel;
    g.pixel_y = -c.pixel;
    const int w = static_cast<int>((c.x(lon0 + 0.001) - g.origin_x) / c.pixel);
    const int h = static_cast<int>((g.origin_y - c.y(lat0 - 0.001)) / c.pixel);
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 0);
    for (int row = 0; row < h; ++row)
      for (int col = 0; col < w; ++col) {
        const double x = g.origin_x + (col + 0.5) * c.pixel, y = g.origin_y - (row + 0.5) * c.pixel;
        if (x >= c.x(veg[0]) && x <= c.x(veg[2]) && y >= c.y(veg[1]) && y <= c.y(veg[3]))
          mask[static_cast<std::size_t>(row) * w + col] = 255;
      }
    const std::string map = t.file(std::string("map-") + (c.crs + 5) + ".tif");
    cli::write_text(map, gf::coverage::encode_coverage(mask, w, h, g, map));
    const std::string out = t.file(std::string("veg-") + (c.crs + 5) + ".geojson");
    const auto r =
        cli::run_tool("coverage-infer", {"reconstruct", "-i", map, "--lots", t.file("lots.geojson"), "-o", out}, t);
    ASSERT_EQ(r.code, 0) << c.crs << ": " << r.err;
    double box[4] = {1e300, 1e300, -1e300, -1e300};
    const Json v = cli::read_json(out);
    ASSERT_GT(v["features"].size(), 0u) << c.crs;
    for (const Json& f : v["features"])
      for (const Json& p : f["geometry"]["coordinates"][0]) {
        box[0] = std::min(box[0], p[0].get<double>()), box[1] = std::min(box[1], p[1].get<double>());
        box[2] = std::max(box[2], p[0].get<double>()), box[3] = std::max(box[3], p[1].get<double>());
      }
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(box[k], veg[k], 0.00002) << c.crs << " side " << k;  // about 2 m
  }
  // A map whose CRS is not known: a clear error, no file.
  gf::coverage::GeoReference unknown;
  unknown.valid = true;
  unknown.origin_x = 2600000, unknown.origin_y = 1200000;
  unknown.pixel_x = 1, unknown.pixel_y = -1;
  cli::write_text(t.file("unknown.tif"),
                  gf::coverage::encode_coverage(std::vector<std::uint8_t>(16, 0), 4, 4, unknown, "x.tif"));
  const auto bad = cli::run_tool(
      "coverage-infer",
      {"reconstruct", "-i", t.file("unknown.tif"), "--lots", t.file("lots.geojson"), "-o", t.file("bad.geojson")}, t);
  EXPECT_EQ(bad.code, 1) << bad.err;
  EXPECT_NE(bad.err.find("CRS is unknown"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(t.file("bad.geojson")));
}

// swisstopo's approximate formulas between WGS 84 and LV95 (EPSG:2056),
// about 1 m: an independent check of what PROJ does for the Zurich maps.
gf::geo::Vec2 lv95_from_wgs84(double lon, double lat) {
  const double p = (lat * 3600.0 - 169028.66) / 10000.0, l = (lon * 3600.0 - 26782.5) / 10000.0;
  return {2600072.37 + 211455.93 * l - 10938.51 * l * p - 0.36 * l * p * p - 44.54 * l * l * l,
          1200147.07 + 308807.95 * p + 3745.25 * l * l + 76.63 * p * p - 194.56 * l * l * p + 119.79 * p * p * p};
}
gf::geo::Vec2 wgs84_from_lv95(double e, double n) {
  const double y = (e - 2600000.0) / 1e6, x = (n - 1200000.0) / 1e6;
  const double l = 2.6779094 + 4.728982 * y + 0.791484 * y * x + 0.1306 * y * x * x - 0.0436 * y * y * y;
  const double p =
      16.9023892 + 3.238272 * x - 0.270978 * y * y - 0.002528 * x * x - 0.0447 * y * y * x - 0.0140 * x * x * x;
  return {l * 100.0 / 36.0, p * 100.0 / 36.0};
}

// A coverage map in the Swiss LV95 grid, the CRS of the Zurich imagery,
// meets lon/lat lots: the covered box comes back where the map shows it,
// within the approximate formulas' metre and a pixel.
TEST(CoverageInferReconstruct, MapInSwissLv95MeetsLonLatLots) {
  constexpr double lon0 = 8.5417, lat0 = 47.3769;  // Zurich
  const double veg[4] = {lon0 - 0.0003, lat0 - 0.0002, lon0 + 0.0001, lat0 + 0.0002};
  cli::TempDir t;
  cli::write_text(t.file("lots.geojson"),
                  lot_fc({{lon0 - 0.0006, lat0 - 0.00045, lon0 + 0.0006, lat0 + 0.00045}}).dump());
  gf::coverage::GeoReference g;
  g.valid = true;
  g.crs = "EPSG:2056";
  const gf::geo::Vec2 sw = lv95_from_wgs84(lon0 - 0.001, lat0 - 0.001),
                      ne = lv95_from_wgs84(lon0 + 0.001, lat0 + 0.001);
  const double pixel = 0.5;
  g.origin_x = std::floor(sw.x), g.origin_y = std::ceil(ne.y);
  g.pixel_x = pixel, g.pixel_y = -pixel;
  const int w = static_cast<int>((ne.x - g.origin_x) / pixel), h = static_cast<int>((g.origin_y - sw.y) / pixel);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 0);
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const gf::geo::Vec2 ll = wgs84_from_lv95(g.origin_x + (col + 0.5) * pixel, g.origin_y - (row + 0.5) * pixel);
      if (ll.x >= veg[0] && ll.x <= veg[2] && ll.y >= veg[1] && ll.y <= veg[3])
        mask[static_cast<std::size_t>(row) * w + col] = 255;
    }
  cli::write_text(t.file("map.tif"), gf::coverage::encode_coverage(mask, w, h, g, t.file("map.tif")));
  const auto r = cli::run_tool(
      "coverage-infer",
      {"reconstruct", "-i", t.file("map.tif"), "--lots", t.file("lots.geojson"), "-o", t.file("v.geojson")}, t);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json v = cli::read_json(t.file("v.geojson"));
  ASSERT_GT(v["features"].size(), 0u);
  double box[4] = {1e300, 1e300, -1e300, -1e300};
  for (const Json& f : v["features"])
    for (const Json& p : f["geometry"]["coordinates"][0]) {
      box[0] = std::min(box[0], p[0].get<double>()), box[1] = std::min(box[1], p[1].get<double>());
      box[2] = std::max(box[2], p[0].get<double>()), box[3] = std::max(box[3], p[1].get<double>());
    }
  // 0.00003 degrees: 2.3 m east-west, 3.3 m north-south; a wrong datum or
  // axis order is hundreds of metres off.
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(box[k], veg[k], 0.00003) << "side " << k;
}

// ---------------------------------------------------------------------------
// Hostile inputs that a small file cannot hold (tests/data/hostile/forestry.json
// has the rest): FIFOs, a real tile cut in half, a list of 100,000 lines.
namespace {

const std::string kHostileForestry = std::string(GF_TEST_DATA) + "/hostile/forestry";

// Runs coverage-infer under `timeout`, so that a run that waits on a FIFO
// fails the test instead of hanging it; code 124 = it timed out.
cli::RunResult run_bounded(const std::vector<std::string>& args, const cli::TempDir& t, int seconds = 60) {
  cli::RunResult r;
  std::string cmd = "GF_CONFIG_DIR='" + cli::config_dir() + "' timeout -k 5 " + std::to_string(seconds) + " '" +
                    std::string(GF_BIN_DIR) + "/coverage-infer'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  const std::string err = t.path().string() + ".bounded.err";
  const int status = std::system((cmd + " </dev/null >/dev/null 2>'" + err + "'").c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = cli::read_text(err);
  std::remove(err.c_str());
  return r;
}

}  // namespace

TEST(CoverageInferHostile, FifoImageOrWorldFileIsRefusedNotWaitedFor) {
  cli::TempDir t;
  // A FIFO as the image.
  ASSERT_EQ(mkfifo(t.file("pipe.png").c_str(), 0600), 0);
  const auto image = run_bounded({"-i", t.file("pipe.png"), "-o", t.file("map.png")}, t);
  EXPECT_EQ(image.code, 1) << image.err;
  EXPECT_NE(image.err.find("pipe.png: cannot read: not a regular file"), std::string::npos) << image.err;
  // A FIFO as the world file beside a good image.
  fs::copy_file(kHostileForestry + "/train-image.png", t.file("img.png"));
  ASSERT_EQ(mkfifo(t.file("img.pgw").c_str(), 0600), 0);
  const auto world = run_bounded({"-i", t.file("img.png"), "-o", t.file("map.png")}, t);
  EXPECT_EQ(world.code, 1) << world.err;
  EXPECT_NE(world.err.find("img.pgw: cannot read: not a regular file"), std::string::npos) << world.err;
  // A FIFO as the training list.
  const auto list = run_bounded({"--train-pixels", t.file("pipe.png"), "--model-out", t.file("m.yml.gz")}, t);
  EXPECT_EQ(list.code, 1) << list.err;
  EXPECT_FALSE(fs::exists(t.file("map.png")));
  EXPECT_FALSE(fs::exists(t.file("m.yml.gz")));
}

TEST(CoverageInferHostile, FifoOrBadPrjBesideAWorldFileIsRefused) {
  cli::TempDir t;
  fs::copy_file(kHostileForestry + "/train-image.png", t.file("img.png"));
  cli::write_text(t.file("img.pgw"), "0.5\n0\n0\n-0.5\n600000.25\n4400000.25\n");
  ASSERT_EQ(mkfifo(t.file("img.prj").c_str(), 0600), 0);
  const auto fifo = run_bounded({"-i", t.file("img.png"), "-o", t.file("map.tif")}, t);
  EXPECT_EQ(fifo.code, 1) << fifo.err;
  EXPECT_NE(fifo.err.find("img.prj: cannot read: not a regular file"), std::string::npos) << fifo.err;
  fs::remove(t.file("img.prj"));
  cli::write_text(t.file("img.prj"), "PROJCS[\"broken\"");
  const auto bad = run_bounded({"-i", t.file("img.png"), "-o", t.file("map.tif")}, t);
  EXPECT_EQ(bad.code, 1) << bad.err;
  EXPECT_NE(bad.err.find("img.prj"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(t.file("map.tif")));
}

TEST(CoverageInferHostile, NaipTileCutInHalfIsADecoderError) {
  const std::string tif = shared_image("urban-tree-detection-naip/images/chico_2018_12.tif");
  if (!fs::exists(tif)) GTEST_SKIP() << "shared imagery not found: " << tif;
  cli::TempDir t;
  const std::string whole = cli::read_text(tif);
  cli::write_text(t.file("half.tif"), whole.substr(0, whole.size() / 2));
  const auto r = run_bounded({"-i", t.file("half.tif"), "-o", t.file("map.png")}, t);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("half.tif: cannot decode the image"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(t.file("map.png")));
}

TEST(CoverageInferHostile, TrainingListOfHundredThousandLinesIsRefusedAtOnce) {
  cli::TempDir t;
  std::string list;
  for (int i = 0; i < 100000; ++i)
    list += kHostileForestry + "/train-image.png " + kHostileForestry + "/train-mask.png\n";
  cli::write_text(t.file("list.txt"), list);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_bounded({"--train-pixels", t.file("list.txt"), "--model-out", t.file("m.yml.gz")}, t);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("100000 images and masks"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--max-pixels"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 10.0);
  EXPECT_FALSE(fs::exists(t.file("m.yml.gz")));
}
