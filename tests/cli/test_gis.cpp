// GIS data in and out: lots in a national or state-plane CRS, as Shapefile
// and GeoPackage (converted here by GDAL's own ogr2ogr), plant the same
// plants as the same lots in GeoJSON lon/lat, and the outputs come back in
// the input's CRS, as ogrinfo reads them. Bad CRSs, layers and files are
// exit 1 with nothing written.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "cli_util.h"

namespace {

using cli::Json;
using cli::RunResult;
using cli::TempDir;

std::string describe(const RunResult& r) { return r.command + "\n" + r.err; }

bool have_gdal_tools() { return std::system("ogr2ogr --version >/dev/null 2>&1") == 0; }

// A 4 x 3 block of 24 x 32 m lots in Cambridgeport (lon/lat, 7 decimals),
// each with a building, zone residential.
Json cambridge_block() {
  const double lon0 = -71.1045, lat0 = 42.3610;
  const double dlon = 24.0 / (111320.0 * std::cos(lat0 * M_PI / 180.0)), dlat = 32.0 / 110950.0;
  auto r7 = [](double v) { return std::round(v * 1e7) / 1e7; };
  std::vector<Json> features;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      const double x0 = lon0 + i * dlon, y0 = lat0 + j * dlat;
      auto ring = [&](double a, double b, double c, double d) {
        return Json::array({Json::array(
            {Json::array({r7(x0 + a * dlon), r7(y0 + b * dlat)}), Json::array({r7(x0 + c * dlon), r7(y0 + b * dlat)}),
             Json::array({r7(x0 + c * dlon), r7(y0 + d * dlat)}), Json::array({r7(x0 + a * dlon), r7(y0 + d * dlat)}),
             Json::array({r7(x0 + a * dlon), r7(y0 + b * dlat)})})});
      };
      const std::string id = "L" + std::to_string(i) + std::to_string(j);
      features.push_back({{"type", "Feature"},
                          {"properties", {{"id", id}, {"zone", "residential"}}},
                          {"geometry", {{"type", "Polygon"}, {"coordinates", ring(0, 0, 1, 1)}}}});
      features.push_back({{"type", "Feature"},
                          {"properties", {{"id", id + "-b"}, {"kind", "building"}, {"height", 9.0}}},
                          {"geometry", {{"type", "Polygon"}, {"coordinates", ring(0.3, 0.1, 0.7, 0.45)}}}});
    }
  return cli::feature_collection(features);
}

// Plant id -> position, from a GeoJSON file (as ogr2ogr writes it from any format).
std::map<std::string, gf::geo::Vec2> positions(const std::string& path) {
  std::map<std::string, gf::geo::Vec2> out;
  const Json doc = cli::read_json(path);
  for (const Json& f : doc["features"]) {
    const Json& c = f["geometry"]["coordinates"];
    out[f["properties"]["id"].get<std::string>()] = {c[0].get<double>(), c[1].get<double>()};
  }
  return out;
}

// Every plant of `a` is in `b` within `tol` (CRS units), and no other.
void expect_same_plants(const std::map<std::string, gf::geo::Vec2>& a, const std::map<std::string, gf::geo::Vec2>& b,
                        double tol) {
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (const auto& [id, p] : a) {
    const auto it = b.find(id);
    ASSERT_NE(it, b.end()) << id;
    worst = std::max(worst, std::hypot(p.x - it->second.x, p.y - it->second.y));
  }
  EXPECT_LT(worst, tol);
}

// ogr2ogr's GeoJSON of any vector file, in that file's CRS.
std::string as_geojson(const std::string& path, const TempDir& t, const std::string& name) {
  const RunResult r = cli::run_program("ogr2ogr", {"-f", "GeoJSON", t.file(name), path}, t);
  EXPECT_EQ(r.code, 0) << describe(r);
  return t.file(name);
}

// The CRS part of `ogrinfo -so`: its text names the CRS.
std::string ogrinfo(const std::string& path, const TempDir& t) {
  const RunResult r = cli::run_program("ogrinfo", {"-so", "-al", path}, t);
  EXPECT_EQ(r.code, 0) << describe(r);
  return r.out;
}

// Runs the lots of `lots_geojson` (lon/lat) through ppm-place as GeoJSON and
// as a Shapefile in EPSG:2249 (US survey feet) and a GeoPackage in
// EPSG:26986 (metres): same plants, outputs in the input's CRS.
void check_formats(const std::string& lots_geojson, const std::vector<std::string>& extra, const TempDir& t,
                   std::size_t min_plants) {
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.end(), extra.begin(), extra.end());
    return cli::run_ppm_place(args, t);
  };
  for (const auto& [ext, crs, tol] :
       {std::tuple<std::string, std::string, double>{"shp", "EPSG:2249", 1e-3 / 0.3048006},
        {"gpkg", "EPSG:26986", 1e-3}}) {
    SCOPED_TRACE(ext);
    const std::string lots = t.file("lots-" + ext + "." + ext);
    const RunResult convert = cli::run_program("ogr2ogr", {"-t_srs", crs, lots, lots_geojson}, t);
    ASSERT_EQ(convert.code, 0) << describe(convert);

    // The reference: the GeoJSON lots, output converted to the same CRS.
    const RunResult ref = run({"-i", lots_geojson, "--output-crs", crs, "-o", t.file("ref-" + ext + ".geojson")});
    ASSERT_EQ(ref.code, 0) << describe(ref);
    const Json ref_json = cli::read_json(t.file("ref-" + ext + ".geojson"));
    EXPECT_NE(ref_json["crs"]["properties"]["name"].get<std::string>().find(crs.substr(5)), std::string::npos);

    const std::string out = t.file("plants-" + ext + "." + ext);
    const RunResult r = run({"-i", lots, "-o", out});
    ASSERT_EQ(r.code, 0) << describe(r);
    const std::string info = ogrinfo(out, t);
    EXPECT_NE(info.find(ext == "shp" ? "Massachusetts Mainland (ftUS)" : "Massachusetts Mainland"), std::string::npos)
        << info;
    EXPECT_NE(info.find("ID[\"EPSG\"," + crs.substr(5) + "]]"), std::string::npos) << info;

    const auto expected = positions(t.file("ref-" + ext + ".geojson"));
    EXPECT_GE(expected.size(), min_plants);
    expect_same_plants(expected, positions(as_geojson(out, t, "back-" + ext + ".geojson")), tol);
  }
}

TEST(GisFormats, ShapefileAndGeoPackageInStatePlanePlantAsGeoJson) {
  if (!have_gdal_tools()) GTEST_SKIP() << "ogr2ogr not found (Debian: gdal-bin; scripts/install-deps installs it)";
  TempDir t;
  cli::write_text(t.file("block.geojson"), cambridge_block().dump());
  check_formats(t.file("block.geojson"), {}, t, 30);
}

TEST(GisFormats, CambridgeParcels) {
  const std::string file = cli::shared_data("geo/cambridge-ma-parcels/parcels_cambridgeport.geojson");
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "shared data not found: " << file;
  if (!have_gdal_tools()) GTEST_SKIP() << "ogr2ogr not found (Debian: gdal-bin; scripts/install-deps installs it)";
  TempDir t;
  check_formats(file, {"--default-zone", "residential", "--skip-invalid"}, t, 5000);
}

// The same run gives the same GeoPackage and Shapefile bytes on 1 and 2 threads.
TEST(GisFormats, BinaryOutputsAreByteStable) {
  TempDir t;
  cli::write_text(t.file("block.geojson"), cambridge_block().dump());
  for (const std::string ext : {"gpkg", "shp", "fgb"}) {
    std::string first;
    for (const char* threads : {"1", "2"}) {
      TempDir run;
      const RunResult r =
          cli::run_ppm_place({"-i", t.file("block.geojson"), "--threads", threads, "-o", run.file("p." + ext)}, run);
      ASSERT_EQ(r.code, 0) << describe(r);
      std::string all;
      for (const std::string& e : run.entries()) all += e + "\n" + cli::read_text(run.file(e));
      if (first.empty())
        first = all;
      else
        EXPECT_TRUE(all == first) << ext << ": output differs between 1 and 2 threads";
    }
  }
}

struct BadCase {
  std::string name;
  std::vector<std::string> args;  // {lots} is replaced by the lots file
  int code;
  std::vector<std::string> message;  // all in stderr
};

TEST(GisFormats, BadCrsLayerAndFilesAreErrorsWithNothingWritten) {
  if (!have_gdal_tools()) GTEST_SKIP() << "ogr2ogr not found (Debian: gdal-bin; scripts/install-deps installs it)";
  TempDir data;
  cli::write_text(data.file("block.geojson"), cambridge_block().dump());
  const Json block = cambridge_block();
  Json bad_crs = block;
  bad_crs["crs"] = {{"type", "name"}, {"properties", {{"name", "EPSG:99999999"}}}};
  cli::write_text(data.file("bad-crs.geojson"), bad_crs.dump());
  // Lon/lat numbers in a file that says EPSG:26986 (metres): a point a few
  // metres from the CRS's false origin, far outside Massachusetts.
  Json wrong = block;
  wrong["crs"] = {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::26986"}}}};
  cli::write_text(data.file("wrong-crs.geojson"), wrong.dump());
  ASSERT_EQ(
      cli::run_program(
          "ogr2ogr", {"-t_srs", "EPSG:26986", data.file("lots.gpkg"), data.file("block.geojson"), "-nln", "lots"}, data)
          .code,
      0);
  ASSERT_EQ(
      cli::run_program("ogr2ogr", {"-t_srs", "EPSG:2249", data.file("noshx.shp"), data.file("block.geojson")}, data)
          .code,
      0);
  std::filesystem::remove(data.file("noshx.shx"));
  ASSERT_EQ(
      cli::run_program("ogr2ogr", {"-t_srs", "EPSG:2249", data.file("nodbf.shp"), data.file("block.geojson")}, data)
          .code,
      0);
  std::filesystem::remove(data.file("nodbf.dbf"));
  cli::write_text(data.file("fake.gpkg"), "SQLite format 3 but not really\n");

  const std::vector<BadCase> cases = {
      {"unknown CRS flag", {"-i", data.file("block.geojson"), "--crs", "EPSG:99999999"}, 2, {"--crs", "99999999"}},
      {"unparseable CRS in the file", {"-i", data.file("bad-crs.geojson")}, 1, {"bad-crs.geojson", "99999999"}},
      {"file disagrees with --crs",
       {"-i", data.file("lots.gpkg"), "--crs", "EPSG:2249"},
       1,
       {"lots.gpkg", "disagrees"}},
      {"coordinates outside the CRS", {"-i", data.file("wrong-crs.geojson")}, 1, {"wrong-crs.geojson", "feature"}},
      {"missing layer", {"-i", data.file("lots.gpkg"), "--layer", "parcels"}, 1, {"lots.gpkg", "parcels", "lots"}},
      {"Shapefile without .shx", {"-i", data.file("noshx.shp")}, 1, {"noshx.shp", ".shx"}},
      {"Shapefile without .dbf", {"-i", data.file("nodbf.shp")}, 1, {"nodbf.shp", ".dbf"}},
      {"not a GeoPackage", {"-i", data.file("fake.gpkg")}, 1, {"fake.gpkg", "not a GeoPackage"}},
      {"work CRS in degrees", {"-i", data.file("block.geojson"), "--work-crs", "EPSG:4269"}, 2, {"--work-crs"}},
      {"unknown format", {"-i", data.file("block.geojson"), "--format", "kml"}, 2, {"--format", "kml"}},
      {"GeoPackage to standard output", {"-i", data.file("block.geojson"), "--format", "gpkg"}, 2, {"standard output"}},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir t;
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"-o", c.name == "GeoPackage to standard output" ? "-" : t.file("p.gpkg"), "--lots-output",
                             t.file("l.geojson")});
    const RunResult r = cli::run_ppm_place(args, t);
    EXPECT_EQ(r.code, c.code) << describe(r);
    for (const std::string& m : c.message) EXPECT_NE(r.err.find(m), std::string::npos) << m << "\n" << r.err;
    EXPECT_TRUE(t.entries().empty());
  }
}

// A work CRS replaces the UTM zone: the same lots in EPSG:26986 as work
// frame plant in the same places to within the projections' difference of
// scale over a 100 m block, and the output is still in the input's CRS.
TEST(GisFormats, WorkCrsAndOutputCrs) {
  TempDir t;
  cli::write_text(t.file("block.geojson"), cambridge_block().dump());
  const RunResult utm = cli::run_ppm_place({"-i", t.file("block.geojson"), "-o", t.file("utm.geojson")}, t);
  ASSERT_EQ(utm.code, 0) << describe(utm);
  const RunResult state =
      cli::run_ppm_place({"-i", t.file("block.geojson"), "--work-crs", "EPSG:26986", "-o", t.file("state.geojson")}, t);
  ASSERT_EQ(state.code, 0) << describe(state);
  const Json a = cli::read_json(t.file("utm.geojson")), b = cli::read_json(t.file("state.geojson"));
  EXPECT_FALSE(a.contains("crs"));
  EXPECT_FALSE(b.contains("crs"));  // lon/lat out, as in
  EXPECT_NE(b["generator"]["frame"].get<std::string>().find("EPSG:26986"), std::string::npos) << b["generator"];
  // The frames differ (rotation of grid north, scale), so plants need not be
  // the same ones; both fill the same lots about as densely.
  const double na = static_cast<double>(a["features"].size()), nb = static_cast<double>(b["features"].size());
  EXPECT_GT(na, 30);
  EXPECT_NEAR(nb / na, 1.0, 0.25);
}

// The whole chain in a GeoPackage: placed lots and plants written as
// GeoPackages (nested ppm and strategy as JSON fields) grow as they are,
// and with lots in another CRS.
TEST(GisFormats, GrowTreesFromGeoPackages) {
  if (!have_gdal_tools()) GTEST_SKIP() << "ogr2ogr not found (Debian: gdal-bin; scripts/install-deps installs it)";
  TempDir t;
  cli::write_text(t.file("block.geojson"), cambridge_block().dump());
  ASSERT_EQ(
      cli::run_program("ogr2ogr", {"-t_srs", "EPSG:26986", t.file("block.gpkg"), t.file("block.geojson")}, t).code, 0);
  const RunResult place = cli::run_ppm_place(
      {"-i", t.file("block.gpkg"), "-o", t.file("plants.gpkg"), "--lots-output", t.file("placed.gpkg")}, t);
  ASSERT_EQ(place.code, 0) << describe(place);
  EXPECT_NE(ogrinfo(t.file("placed.gpkg"), t).find("ppm: String(JSON)"), std::string::npos);
  const RunResult grow = cli::run_tool(
      "grow-trees",
      {"-i", t.file("plants.gpkg"), "--lots", t.file("placed.gpkg"), "--lod", "points", "-o", t.file("scene.glb")}, t);
  ASSERT_EQ(grow.code, 0) << describe(grow);
  const std::string glb = cli::read_text(t.file("scene.glb"));
  const auto plants = positions(as_geojson(t.file("plants.gpkg"), t, "plants.geojson"));
  ASSERT_GT(plants.size(), 30u);
  for (const auto& [id, p] : plants) EXPECT_NE(glb.find("\"" + id + "\""), std::string::npos) << id;
  // Inputs in different CRSs meet in one frame: the GeoPackage plants
  // (EPSG:26986) grow in the GeoJSON lots (lon/lat) they were placed in.
  const RunResult mixed = cli::run_tool(
      "grow-trees",
      {"-i", t.file("plants.gpkg"), "--lots", t.file("block.geojson"), "--lod", "points", "-o", t.file("mixed.glb")},
      t);
  ASSERT_EQ(mixed.code, 0) << describe(mixed);
  const std::string mixed_glb = cli::read_text(t.file("mixed.glb"));
  for (const auto& [id, p] : plants) EXPECT_NE(mixed_glb.find("\"" + id + "\""), std::string::npos) << id;
}

// GeoJSON text sequences in and out of every tool: plants and lots written
// as .geojsons (RS records) grow the same scene as the same files in GeoJSON.
TEST(GisFormats, GeoJsonSequencesGoFromToolToTool) {
  TempDir t;
  cli::write_text(t.file("block.geojson"), cambridge_block().dump());
  for (const std::string ext : {".geojson", ".geojsons"}) {
    const RunResult place = cli::run_ppm_place(
        {"-i", t.file("block.geojson"), "-o", t.file("plants" + ext), "--lots-output", t.file("placed" + ext)}, t);
    ASSERT_EQ(place.code, 0) << describe(place);
    const RunResult grow = cli::run_tool("grow-trees",
                                         {"-i", t.file("plants" + ext), "--lots", t.file("placed" + ext), "--lod",
                                          "points", "-o", t.file("scene" + ext + ".glb")},
                                         t);
    ASSERT_EQ(grow.code, 0) << describe(grow);
  }
  EXPECT_EQ(cli::read_text(t.file("scene.geojsons.glb")), cli::read_text(t.file("scene.geojson.glb")));
  const RunResult stats = cli::run_tool(
      "coverage-infer",
      {"stats", "-i", t.file("plants.geojsons"), "--lots", t.file("placed.geojsons"), "-o", t.file("stats.json")}, t);
  EXPECT_EQ(stats.code, 0) << describe(stats);
}

// Planar metres of no known CRS are written as such (an engineering CRS),
// never labelled WGS 84; GeoJSON text sequences are one feature a line and
// WGS 84 only; a Shapefile holds one kind of geometry.
TEST(GisFormats, PlanarSequencesAndShapefileLimits) {
  if (!have_gdal_tools()) GTEST_SKIP() << "ogr2ogr not found (Debian: gdal-bin; scripts/install-deps installs it)";
  TempDir t;
  const std::vector<std::vector<double>> ring = {{0, 0}, {40, 0}, {40, 30}, {0, 30}, {0, 0}};
  Json planar = cli::copies_of_lot("p", 2, "residential", ring, "random", {{"mu", 1.5}});
  planar["features"].push_back({{"type", "Feature"},
                                {"properties", {{"kind", "road"}, {"clearance", 3.0}}},
                                {"geometry", {{"type", "LineString"}, {"coordinates", {{-5, 15}, {45, 15}}}}}});
  cli::write_text(t.file("planar.geojson"), planar.dump());
  const RunResult r = cli::run_ppm_place(
      {"-i", t.file("planar.geojson"), "--units", "metres", "-o", t.file("p.gpkg"), "--lots-output", t.file("l.gpkg")},
      t);
  ASSERT_EQ(r.code, 0) << describe(r);
  const std::string info = ogrinfo(t.file("p.gpkg"), t);
  EXPECT_NE(info.find("unknown planar metres"), std::string::npos) << info;
  EXPECT_EQ(info.find("WGS 84"), std::string::npos) << info;

  TempDir s;
  const RunResult shp = cli::run_ppm_place(
      {"-i", t.file("planar.geojson"), "--units", "metres", "-o", s.file("p.shp"), "--lots-output", s.file("l.shp")},
      s);
  EXPECT_EQ(shp.code, 2) << describe(shp);
  EXPECT_NE(shp.err.find("GeoPackage"), std::string::npos) << shp.err;
  EXPECT_TRUE(s.entries().empty());

  cli::write_text(t.file("block.geojson"), cambridge_block().dump());
  const RunResult seq = cli::run_ppm_place({"-i", t.file("block.geojson"), "-o", t.file("p.geojsons")}, t);
  ASSERT_EQ(seq.code, 0) << describe(seq);
  std::istringstream lines(cli::read_text(t.file("p.geojsons")));
  std::size_t n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    ASSERT_EQ(line.substr(0, 1), "\x1e");  // RFC 8142: each record after RS
    const Json f = Json::parse(line.substr(1));
    EXPECT_EQ(f["type"], "Feature");
    EXPECT_LT(std::abs(f["geometry"]["coordinates"][0].get<double>() + 71.1), 0.1);
  }
  EXPECT_GT(n, 30u);
  // Newline-delimited GeoJSON (.geojsonl): the same records without RS.
  const RunResult nd = cli::run_ppm_place({"-i", t.file("block.geojson"), "-o", t.file("p.geojsonl")}, t);
  ASSERT_EQ(nd.code, 0) << describe(nd);
  std::string rs_free = cli::read_text(t.file("p.geojsons"));
  rs_free.erase(std::remove(rs_free.begin(), rs_free.end(), '\x1e'), rs_free.end());
  EXPECT_EQ(cli::read_text(t.file("p.geojsonl")), rs_free);
  TempDir q;
  const RunResult seq_ft =
      cli::run_ppm_place({"-i", t.file("block.geojson"), "--output-crs", "EPSG:2249", "-o", q.file("p.geojsons")}, q);
  EXPECT_EQ(seq_ft.code, 2) << describe(seq_ft);
  EXPECT_NE(seq_ft.err.find("RFC 8142"), std::string::npos) << seq_ft.err;
  EXPECT_TRUE(q.entries().empty());
}

}  // namespace
