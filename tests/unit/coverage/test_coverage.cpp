#include <gtest/gtest.h>

#include "../test_util.h"
#include "mask_quality.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "coverage/coverage_map.h"
#include "coverage/image_ops.h"
#include "coverage/indices.h"
#include "coverage/raster.h"
#include "coverage/regions.h"
#include "geo/crs.h"
#include "geo/validate.h"

namespace {

namespace fs = std::filesystem;
using namespace gf::coverage;

fs::path shared_imagery() {
#ifdef GF_SHARED_DATA
  return fs::path(GF_SHARED_DATA) / "imagery";
#else
  return fs::path(__FILE__).parent_path() / "../../../../shared/data/imagery";
#endif
}

#define REQUIRE_SHARED(sub)                           \
  const fs::path data_dir = shared_imagery() / (sub); \
  if (!fs::is_directory(data_dir)) GTEST_SKIP() << "shared data not found: " << data_dir

using gf_test::temp_dir;
using gf_test::write_bytes;

Raster rgb_raster(int w, int h, float r, float g, float b) {
  Raster im;
  im.width = w;
  im.height = h;
  im.channels = 3;
  im.data.resize(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < im.data.size(); i += 3) im.data[i] = r, im.data[i + 1] = g, im.data[i + 2] = b;
  return im;
}

TEST(CoverageIndices, KnownValues) {
  EXPECT_NEAR(excess_green(0.2f, 0.6f, 0.2f), (1.2 - 0.4) / 1.0, 1e-6);  // 2g - r - b on chromatic coordinates
  EXPECT_NEAR(excess_green(0.5f, 0.5f, 0.5f), 0.0, 1e-6);
  EXPECT_NEAR(vari(0.2f, 0.6f, 0.2f), 0.4 / 0.6, 1e-6);
  EXPECT_NEAR(green_leaf_index(0.2f, 0.6f, 0.2f), 0.8 / 1.6, 1e-6);
  EXPECT_NEAR(ndvi(0.1f, 0.5f), 0.4 / 0.6, 1e-6);
  // Guards: black pixels and VARI's pole give finite values.
  EXPECT_EQ(excess_green(0, 0, 0), 0.0f);
  EXPECT_EQ(ndvi(0, 0), 0.0f);
  EXPECT_EQ(vari(0.2f, 0.2f, 0.4f), 0.0f);              // G + R - B = 0
  EXPECT_LE(std::fabs(vari(0.2f, 0.3f, 0.49f)), 1.0f);  // near the pole: clamped
  EXPECT_EQ(parse_index("vari", "--index"), VegetationIndex::vari);
  EXPECT_THROW(parse_index("ndwi", "--index"), gf::UsageError);
}

TEST(CoverageOtsu, SplitsBimodalValues) {
  std::vector<float> v;
  for (int i = 0; i < 3000; ++i) v.push_back(0.1f + 0.05f * std::sin(i * 0.37f));
  for (int i = 0; i < 1000; ++i) v.push_back(0.6f + 0.05f * std::cos(i * 0.91f));
  const double t = otsu_threshold(v);
  EXPECT_GT(t, 0.15);
  EXPECT_LT(t, 0.55);
  EXPECT_DOUBLE_EQ(otsu_threshold(std::vector<float>(10, 0.3f)), 0.3f);
}

TEST(CoverageMap, ThresholdAndMorphologyRemoveSpeckles) {
  // Grey image, a green 20x20 block and isolated green pixels.
  Raster im = rgb_raster(64, 48, 0.5f, 0.5f, 0.5f);
  auto paint = [&](int x, int y) { im.data[(y * 64 + x) * 3 + 1] = 0.9f, im.data[(y * 64 + x) * 3] = 0.2f; };
  for (int y = 10; y < 30; ++y)
    for (int x = 20; x < 40; ++x) paint(x, y);
  for (auto [x, y] : {std::pair{3, 3}, {50, 40}, {60, 5}, {5, 44}}) paint(x, y);
  CoverageOptions o;
  o.threshold_mode = CoverageOptions::Threshold::otsu;
  const CoverageResult r = coverage_map(im, o);
  EXPECT_EQ(r.index_used, VegetationIndex::exg);
  EXPECT_EQ(r.mask[3 * 64 + 3], 0);                                         // speck removed by the opening
  EXPECT_EQ(r.mask[20 * 64 + 30], 255);                                     // block kept
  EXPECT_NEAR(r.vegetation_fraction, 400.0 / (64 * 48), 30.0 / (64 * 48));  // the disc opening rounds corners only
  CoverageOptions raw = o;
  raw.open_radius = raw.close_radius = 0;
  EXPECT_NEAR(coverage_map(im, raw).vegetation_fraction, 404.0 / (64 * 48), 1e-9);
}

TEST(CoverageMap, SmallRegionsAndHolesRemoved) {
  Mask m(40 * 40, 0);
  for (int y = 5; y < 35; ++y)
    for (int x = 5; x < 35; ++x) m[y * 40 + x] = 255;
  m[20 * 40 + 20] = 0;  // pin hole
  m[1 * 40 + 1] = 255;  // speck
  remove_small_regions(m, 40, 40, 4);
  EXPECT_EQ(m[20 * 40 + 20], 255);
  EXPECT_EQ(m[1 * 40 + 1], 0);
}

TEST(CoverageMap, BandCountsAndLayouts) {
  Raster grey;
  grey.path = "grey.png";
  grey.width = grey.height = 4;
  grey.channels = 1;
  grey.data.assign(16, 0.5f);
  EXPECT_THROW(coverage_map(grey, {}), gf::InputError);
  Raster rgb = rgb_raster(4, 4, 0.2f, 0.6f, 0.2f);
  CoverageOptions o;
  o.index = VegetationIndex::ndvi;
  EXPECT_THROW(coverage_map(rgb, o), gf::UsageError);
  o.bands = BandLayout::rgbn;
  EXPECT_THROW(coverage_map(rgb, o), gf::InputError);
  // rgba: alpha 0 is no data, never vegetation.
  Raster rgba;
  rgba.width = 2, rgba.height = 1, rgba.channels = 4;
  rgba.data = {0.2f, 0.6f, 0.2f, 1.0f, 0.2f, 0.6f, 0.2f, 0.0f};
  CoverageOptions a;
  a.bands = BandLayout::rgba;
  a.threshold_mode = CoverageOptions::Threshold::fixed;
  a.threshold = 0.1;
  a.open_radius = a.close_radius = 0;
  const auto r = coverage_map(rgba, a);
  EXPECT_EQ(r.mask[0], 255);
  EXPECT_EQ(r.mask[1], 0);
  EXPECT_DOUBLE_EQ(r.vegetation_fraction, 1.0);
}

TEST(CoverageRegions, SquareWithHoleIsOnePolygonWithOneHole) {
  const int w = 32, h = 32;
  Mask m(w * h, 0);
  for (int y = 4; y < 24; ++y)
    for (int x = 6; x < 26; ++x) m[y * w + x] = 255;
  for (int y = 10; y < 16; ++y)
    for (int x = 12; x < 18; ++x) m[y * w + x] = 0;
  m[30 * w + 30] = 255;  // a lone pixel: a unit square
  GeoReference g;
  g.valid = true;
  g.origin_x = 1000.0;
  g.origin_y = 2000.0;
  g.pixel_x = 0.5;
  g.pixel_y = -0.5;
  const RegionSet set = mask_regions(m, w, h, g, {});
  ASSERT_EQ(set.regions.size(), 2u);
  EXPECT_EQ(set.dropped, 0);
  const Region& r = set.regions[0];
  ASSERT_EQ(r.polygon.holes.size(), 1u);
  EXPECT_NEAR(r.area_px, 400.0 - 36.0, 1e-6);
  EXPECT_NEAR(r.area, (400.0 - 36.0) * 0.25, 1e-6);
  EXPECT_NEAR(gf::geo::area(r.polygon), r.area, 1e-6);
  EXPECT_EQ(gf::geo::polygon_problem(r.polygon), "");
  EXPECT_GT(gf::geo::signed_area(r.polygon.outer), 0.0);  // RFC 7946: outer ring counter-clockwise
  const gf::geo::Box b = gf::geo::bounds(r.polygon);
  EXPECT_NEAR(b.min.x, 1003.0, 1e-9);
  EXPECT_NEAR(b.max.y, 1998.0, 1e-9);
  EXPECT_NEAR(set.regions[1].area_px, 1.0, 1e-9);
  const std::string json = regions_geojson(set, g, {{"tool", "test"}});
  EXPECT_NE(json.find("\"area_px\":364"), std::string::npos);
}

TEST(CoverageRegions, DiagonalTouchingAndRandomMasksGiveValidPolygons) {
  const int w = 48, h = 40;
  Mask m(w * h, 0);
  std::uint64_t s = 7;
  for (auto& v : m) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    v = (s >> 60) < 7 ? 255 : 0;
  }
  const RegionSet set = mask_regions(m, w, h, GeoReference{}, {});
  EXPECT_EQ(set.dropped, 0);
  double total = 0.0;
  for (const Region& r : set.regions) {
    EXPECT_EQ(gf::geo::polygon_problem(r.polygon), "");
    total += r.area_px;
  }
  // Exact outlines: the pixel count plus a quarter pixel for each corner-only
  // contact that was bridged; simplified ones stay near that.
  std::size_t on = 0, diagonal = 0;
  for (auto v : m) on += v != 0;
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const bool a = m[y * w + x], b = m[y * w + x + 1], c = m[(y + 1) * w + x], d = m[(y + 1) * w + x + 1];
      diagonal += (a && d && !b && !c) || (b && c && !a && !d);
    }
  const RegionSet exact = mask_regions(m, w, h, GeoReference{}, {0.0, 0.0});
  double exact_total = 0.0;
  for (const Region& r : exact.regions) {
    EXPECT_EQ(gf::geo::polygon_problem(r.polygon), "");
    exact_total += r.area_px;
  }
  EXPECT_EQ(exact.dropped, 0);
  EXPECT_NEAR(exact_total, on + 0.25 * diagonal, 1e-6);
  EXPECT_NEAR(total, exact_total, 0.15 * exact_total);  // worst case: salt-and-pepper, many 1-3 px regions
}

TEST(RasterIo, GeoTiffRoundTripKeepsGeoreference) {
  const int w = 37, h = 23;
  Mask m(w * h);
  for (int i = 0; i < w * h; ++i) m[i] = (i % 7 == 0 || (i / w) > 15) ? 255 : 0;
  GeoReference g;
  g.valid = true;
  g.origin_x = 597147.9;
  g.origin_y = 4401896.7;
  g.pixel_x = 0.6;
  g.pixel_y = -0.6;
  g.crs = "EPSG:26911";
  const fs::path dir = temp_dir("roundtrip");
  const fs::path tif = dir / "cov.tif";
  write_bytes(tif, encode_coverage(m, w, h, g, tif.string()));
  const Raster r = read_raster(tif.string());
  ASSERT_EQ(r.width, w);
  ASSERT_EQ(r.height, h);
  ASSERT_EQ(r.channels, 1);
  for (int i = 0; i < w * h; ++i) ASSERT_EQ(std::lround(r.data[i] * 255), m[i]) << i;
  EXPECT_TRUE(r.georef.valid);
  EXPECT_DOUBLE_EQ(r.georef.origin_x, g.origin_x);
  EXPECT_DOUBLE_EQ(r.georef.origin_y, g.origin_y);
  EXPECT_DOUBLE_EQ(r.georef.pixel_x, 0.6);
  EXPECT_DOUBLE_EQ(r.georef.pixel_y, -0.6);
  EXPECT_EQ(r.georef.crs, "EPSG:26911");

  // Rotated transform (ModelTransformation) and a geographic CRS.
  GeoReference rot = g;
  rot.rotation_x = 0.1;
  rot.rotation_y = -0.05;
  rot.crs = "EPSG:4326";
  write_bytes(tif, encode_coverage(m, w, h, rot, tif.string()));
  const Raster rr = read_raster(tif.string());
  EXPECT_DOUBLE_EQ(rr.georef.rotation_x, 0.1);
  EXPECT_DOUBLE_EQ(rr.georef.rotation_y, -0.05);
  EXPECT_EQ(rr.georef.crs, "EPSG:4326");

  // PNG + world file.
  const fs::path png = dir / "cov.png";
  write_bytes(png, encode_coverage(m, w, h, g, png.string()));
  write_bytes(world_file_path(png.string()), world_file_text(g));
  EXPECT_EQ(fs::path(world_file_path(png.string())).extension(), ".pgw");
  const Raster p = read_raster(png.string());
  ASSERT_EQ(p.channels, 1);
  for (int i = 0; i < w * h; ++i) ASSERT_EQ(std::lround(p.data[i] * 255), m[i]) << i;
  EXPECT_TRUE(p.georef.valid);
  EXPECT_NEAR(p.georef.origin_x, g.origin_x, 1e-6);
  EXPECT_NEAR(p.georef.origin_y, g.origin_y, 1e-6);
  EXPECT_NEAR(p.georef.pixel_y, -0.6, 1e-12);
  EXPECT_THROW(encode_coverage(m, w, h, g, "x.bmp"), gf::UsageError);
  fs::remove_all(dir);
}

TEST(RasterIo, PrjTextForAnyCrs) {
  const std::string nad = prj_text("EPSG:26910");
  EXPECT_NE(nad.find("PROJCS[\"NAD_1983_UTM_Zone_10N\""), std::string::npos) << nad;
  EXPECT_NE(nad.find("\"Central_Meridian\",-123.0"), std::string::npos) << nad;
  EXPECT_NE(nad.find("GRS_1980"), std::string::npos) << nad;
  const std::string south = prj_text("EPSG:32733");
  EXPECT_NE(south.find("WGS_1984_UTM_Zone_33S"), std::string::npos) << south;
  EXPECT_NE(south.find("\"False_Northing\",10000000.0"), std::string::npos) << south;
  EXPECT_NE(south.find("\"Central_Meridian\",15.0"), std::string::npos) << south;
  EXPECT_NE(prj_text("EPSG:25832").find("ETRS_1989_UTM_Zone_32N"), std::string::npos);
  EXPECT_EQ(prj_text("EPSG:4326").rfind("GEOGCS[\"GCS_WGS_1984\"", 0), 0u);
  // Beyond the UTM families: state plane in US feet, the Swiss grid, Web Mercator, a WKT-only CRS.
  const std::string mass = prj_text("EPSG:2249");
  EXPECT_NE(mass.find("Massachusetts"), std::string::npos) << mass;
  EXPECT_NE(mass.find("0.3048006096"), std::string::npos) << mass;  // the US survey foot
  EXPECT_NE(prj_text("EPSG:2056").find("CH1903+_LV95"), std::string::npos) << prj_text("EPSG:2056");
  EXPECT_NE(prj_text("EPSG:3857").find("Mercator_Auxiliary_Sphere"), std::string::npos) << prj_text("EPSG:3857");
  const std::string laea = prj_text(
      "PROJCRS[\"Custom LAEA\",BASEGEOGCRS[\"WGS 84\",DATUM[\"World Geodetic System 1984\",ELLIPSOID[\"WGS 84\","
      "6378137,298.257223563]]],CONVERSION[\"LAEA\",METHOD[\"Lambert Azimuthal Equal Area\",ID[\"EPSG\",9820]],"
      "PARAMETER[\"Latitude of natural origin\",47.1,ANGLEUNIT[\"degree\",0.0174532925199433]],"
      "PARAMETER[\"Longitude of natural origin\",8.3,ANGLEUNIT[\"degree\",0.0174532925199433]],"
      "PARAMETER[\"False easting\",0,LENGTHUNIT[\"metre\",1]],PARAMETER[\"False northing\",0,LENGTHUNIT[\"metre\",1]]],"
      "CS[Cartesian,2],AXIS[\"easting\",east,ORDER[1],LENGTHUNIT[\"metre\",1]],"
      "AXIS[\"northing\",north,ORDER[2],LENGTHUNIT[\"metre\",1]]]");
  EXPECT_NE(laea.find("Lambert_Azimuthal_Equal_Area"), std::string::npos) << laea;
  EXPECT_NE(laea.find("\"Central_Meridian\",8.3"), std::string::npos) << laea;
  EXPECT_EQ(prj_text(""), "");
  EXPECT_THROW(prj_text("EPSG:3857x"), gf::InputError);
  EXPECT_EQ(fs::path(prj_path("a/b.png")).filename(), "b.prj");
}

// A custom Lambert azimuthal equal-area CRS (no EPSG code) as WKT 2.
const char* const kCustomLaea =
    "PROJCRS[\"Custom LAEA Zurich\",BASEGEOGCRS[\"WGS 84\",DATUM[\"World Geodetic System 1984\",ELLIPSOID[\"WGS 84\","
    "6378137,298.257223563,LENGTHUNIT[\"metre\",1]]],PRIMEM[\"Greenwich\",0,ANGLEUNIT[\"degree\",0.0174532925199433]]],"
    "CONVERSION[\"LAEA\",METHOD[\"Lambert Azimuthal Equal Area\",ID[\"EPSG\",9820]],"
    "PARAMETER[\"Latitude of natural origin\",47.37,ANGLEUNIT[\"degree\",0.0174532925199433]],"
    "PARAMETER[\"Longitude of natural origin\",8.54,ANGLEUNIT[\"degree\",0.0174532925199433]],"
    "PARAMETER[\"False easting\",1000000,LENGTHUNIT[\"metre\",1]],"
    "PARAMETER[\"False northing\",2000000,LENGTHUNIT[\"metre\",1]]],"
    "CS[Cartesian,2],AXIS[\"easting\",east,ORDER[1],LENGTHUNIT[\"metre\",1]],"
    "AXIS[\"northing\",north,ORDER[2],LENGTHUNIT[\"metre\",1]]]";

Mask stripes(int w, int h) {
  Mask m(static_cast<std::size_t>(w) * h);
  for (int i = 0; i < w * h; ++i) m[i] = ((i % w) / 3 + (i / w) / 5) % 2 ? 255 : 0;
  return m;
}

TEST(RasterIo, GdalGeoTiffKeepsGeotransformAndAnyCrs) {
  const int w = 29, h = 17;
  const Mask m = stripes(w, h);
  const fs::path dir = temp_dir("gdal_geotiff");
  struct Case {
    const char* crs;
    double x0, y0, pixel;
  };
  for (const Case& c :
       {Case{"EPSG:2056", 2683000.25, 1248100.75, 0.5}, Case{kCustomLaea, 1000123.5, 2000456.5, 0.25}}) {
    GeoReference g;
    g.valid = true;
    g.origin_x = c.x0;
    g.origin_y = c.y0;
    g.pixel_x = c.pixel;
    g.pixel_y = -c.pixel;
    g.crs = c.crs;
    for (const auto compression : {GeoTiffOptions::Compression::deflate, GeoTiffOptions::Compression::packbits}) {
      for (const bool cog : {false, true}) {
        if (cog && compression == GeoTiffOptions::Compression::packbits) continue;
        GeoTiffOptions o;
        o.compression = compression;
        o.cog = cog;
        const fs::path tif = dir / "map.tif";
        const std::string bytes = encode_geotiff(m, w, h, g, o);
        EXPECT_EQ(bytes, encode_geotiff(m, w, h, g, o)) << "the same map twice gives the same bytes";
        write_bytes(tif, bytes);
        const GeoReference back = raster_georeference(tif.string());
        ASSERT_TRUE(back.valid);
        EXPECT_DOUBLE_EQ(back.origin_x, g.origin_x);
        EXPECT_DOUBLE_EQ(back.origin_y, g.origin_y);
        EXPECT_DOUBLE_EQ(back.pixel_x, g.pixel_x);
        EXPECT_DOUBLE_EQ(back.pixel_y, g.pixel_y);
        EXPECT_EQ(back.rotation_x, 0.0);
        EXPECT_EQ(back.rotation_y, 0.0);
        ASSERT_FALSE(back.crs.empty());
        EXPECT_TRUE(gf::geo::Crs::parse(back.crs, "back").equivalent(gf::geo::Crs::parse(c.crs, "given"))) << back.crs;
        const Raster r = read_raster(tif.string());
        ASSERT_EQ(r.channels, 1);
        for (int i = 0; i < w * h; ++i) ASSERT_EQ(std::lround(r.data[i] * 255), m[i]) << i;
        EXPECT_EQ(r.georef.crs, back.crs);
      }
    }
  }
  // An EPSG code comes back as the code.
  GeoReference g;
  g.valid = true;
  g.origin_x = 2683000, g.origin_y = 1248100, g.pixel_x = 1, g.pixel_y = -1, g.crs = "EPSG:2056";
  write_bytes(dir / "epsg.tif", encode_geotiff(m, w, h, g));
  EXPECT_EQ(raster_georeference((dir / "epsg.tif").string()).crs, "EPSG:2056");
  // Without a georeference: none comes back.
  write_bytes(dir / "plain.tif", encode_geotiff(m, w, h, GeoReference{}));
  EXPECT_FALSE(raster_georeference((dir / "plain.tif").string()).valid);
  EXPECT_FALSE(read_raster((dir / "plain.tif").string()).georef.valid);
  // DEFLATE and PackBits are different encodings of the same pixels.
  GeoTiffOptions packbits;
  packbits.compression = GeoTiffOptions::Compression::packbits;
  EXPECT_NE(encode_geotiff(m, w, h, g), encode_geotiff(m, w, h, g, packbits));
  // A COG is a GeoTIFF only, and never PackBits.
  GeoTiffOptions cog;
  cog.cog = true;
  EXPECT_THROW(encode_coverage(m, w, h, g, "x.png", cog), gf::UsageError);
  cog.compression = GeoTiffOptions::Compression::packbits;
  EXPECT_THROW(encode_geotiff(m, w, h, g, cog), gf::UsageError);
  // A CRS PROJ does not know is refused, not written without a CRS.
  g.crs = "EPSG:99999999";
  EXPECT_THROW(encode_geotiff(m, w, h, g), gf::InputError);
  fs::remove_all(dir);
}

TEST(RasterIo, PrjBesideAWorldFiledImageGivesItsCrs) {
  const int w = 12, h = 9;
  const Mask m = stripes(w, h);
  const fs::path dir = temp_dir("prj_beside");
  GeoReference g;
  g.valid = true;
  g.origin_x = 775000.5, g.origin_y = 2955000.5, g.pixel_x = 2, g.pixel_y = -2;  // US survey feet
  const fs::path png = dir / "map.png";
  write_bytes(png, encode_coverage(m, w, h, g, png.string()));
  write_bytes(world_file_path(png.string()), world_file_text(g));
  EXPECT_EQ(read_raster(png.string()).georef.crs, "");  // no .prj: the CRS is unknown
  write_bytes(prj_path(png.string()), prj_text("EPSG:2249") + "\n");
  const Raster r = read_raster(png.string());
  ASSERT_TRUE(r.georef.valid);
  EXPECT_NEAR(r.georef.origin_x, g.origin_x, 1e-6);
  ASSERT_FALSE(r.georef.crs.empty());
  EXPECT_TRUE(gf::geo::Crs::parse(r.georef.crs, "prj").equivalent(gf::geo::Crs::parse("EPSG:2249", "epsg")))
      << r.georef.crs;
  // A .prj that is not a CRS is an error naming it, not a map without a CRS.
  write_bytes(prj_path(png.string()), "GEOGCS[nonsense");
  std::string e;
  try {
    read_raster(png.string());
  } catch (const gf::InputError& err) {
    e = err.where();
  }
  EXPECT_EQ(fs::path(e).filename(), "map.prj");
  // GDAL does not take the world file beside a GeoTIFF on its own: read_raster does.
  const fs::path tif = dir / "plain.tif";
  write_bytes(tif, encode_geotiff(m, w, h, GeoReference{}));
  write_bytes(world_file_path(tif.string()), world_file_text(g));
  EXPECT_FALSE(raster_georeference(tif.string()).valid);
  EXPECT_TRUE(read_raster(tif.string()).georef.valid);
  EXPECT_FALSE(fs::exists(dir / "plain.tif.aux.xml"));
  fs::remove_all(dir);
}

TEST(RasterIo, BadFilesAreInputErrors) {
  const fs::path dir = temp_dir("bad");
  EXPECT_THROW(read_raster((dir / "missing.tif").string()), gf::InputError);
  write_bytes(dir / "empty.png", "");
  EXPECT_THROW(read_raster((dir / "empty.png").string()), gf::InputError);
  write_bytes(dir / "junk.tif", "II*\0garbage, not a tiff at all");
  EXPECT_THROW(read_raster((dir / "junk.tif").string()), gf::InputError);
  EXPECT_THROW(parse_world_file("1 0 0\n", "x.pgw"), gf::InputError);
  EXPECT_THROW(georeference_from_extent(1, 1, 0, 2, 10, 10), gf::InputError);
  fs::remove_all(dir);
}

TEST(RasterIo, ZurichGeoTiffGeoreference) {
  REQUIRE_SHARED("detectree-zurich");
  const Raster r = read_raster((data_dir / "img/1091-322_00.tif").string());
  EXPECT_EQ(r.channels, 3);
  ASSERT_TRUE(r.georef.valid);
  EXPECT_EQ(r.georef.crs, "EPSG:2056");
  EXPECT_NEAR(r.georef.origin_x, 2679062.5, 1e-6);  // SOURCES.md: origin of tile _00
  EXPECT_NEAR(r.georef.origin_y, 1248000.0, 1e-6);
  EXPECT_NEAR(r.georef.pixel_x, 0.5, 1e-9);
}

TEST(RasterIo, NaipFourBandsNdviPositiveOnTrees) {
  REQUIRE_SHARED("urban-tree-detection-naip");
  int tiles = 0;
  std::size_t trees = 0, positive = 0;
  for (const char* name : {"chico_2018_12", "claremont_2016_0", "long_beach_2016_26", "riverside_2016_42"}) {
    const Raster r = read_raster((data_dir / "images" / (std::string(name) + ".tif")).string());
    ASSERT_EQ(r.channels, 4) << name;
    EXPECT_TRUE(r.georef.valid);
    EXPECT_EQ(r.georef.crs.rfind("EPSG:269", 0), 0u) << r.georef.crs;
    EXPECT_NEAR(r.georef.pixel_x, 0.6, 1e-6);
    std::ifstream csv(data_dir / "csv" / (std::string(name) + ".csv"));
    std::string line;
    std::getline(csv, line);  // header x,y
    while (std::getline(csv, line)) {
      double x = 0, y = 0;
      if (std::sscanf(line.c_str(), "%lf,%lf", &x, &y) != 2) continue;
      const int xi = std::clamp(static_cast<int>(x), 0, r.width - 1),
                yi = std::clamp(static_cast<int>(y), 0, r.height - 1);
      ++trees;
      positive += ndvi(r.at(xi, yi, 0), r.at(xi, yi, 3)) > 0.0f;
    }
    ++tiles;
  }
  std::printf("NAIP: NDVI > 0 at %zu of %zu tree points (%d tiles)\n", positive, trees, tiles);
  ASSERT_GT(trees, 100u);
  EXPECT_GT(static_cast<double>(positive) / trees, 0.8);
}

// ---- Quality on the labelled sets ---------------------------------------------

struct Labelled {
  Raster image;
  std::vector<std::uint8_t> truth;
};

using gf_test::Quality;

Quality evaluate(const std::vector<Labelled>& set, const CoverageOptions& o) {
  gf_test::QualityAccumulator acc;
  for (const Labelled& l : set) acc.add(coverage_map(l.image, o).mask, l.truth);
  return acc.result();
}

CoverageOptions method(VegetationIndex index, CoverageOptions::Threshold mode, double t = 0.0) {
  CoverageOptions o;
  o.index = index;
  o.threshold_mode = mode;
  o.threshold = t;
  return o;
}

Quality report(const char* set, const char* label, const std::vector<Labelled>& data, const CoverageOptions& o) {
  const Quality q = evaluate(data, o);
  std::printf("%-7s %-22s mean IoU %.3f  pooled IoU %.3f  mean |fraction error| %.3f  mean fraction error %+.3f\n", set,
              label, q.mean_iou, q.pooled_iou, q.mean_abs_fraction_error, q.mean_fraction_error);
  return q;
}

using T = CoverageOptions::Threshold;

// Zurich: 4 hand-drawn tree masks (1 = tree) for the matching RGB tiles.
TEST(CoverageQuality, ZurichTreeMasks) {
  REQUIRE_SHARED("detectree-zurich");
  std::vector<Labelled> set;
  for (const char* n : {"00", "05", "11", "19"}) {
    Labelled l;
    l.image = read_raster((data_dir / "img" / ("1091-322_" + std::string(n) + ".tif")).string());
    const Raster m = read_raster((data_dir / "response_img" / ("1091-322_" + std::string(n) + ".tif")).string());
    ASSERT_EQ(m.width, l.image.width);
    ASSERT_EQ(m.channels, 1);
    l.truth.resize(m.data.size());
    for (std::size_t i = 0; i < m.data.size(); ++i) l.truth[i] = m.data[i] > 0.0f;
    set.push_back(std::move(l));
  }
  const Quality otsu = report("Zurich", "exg + otsu", set, method(VegetationIndex::exg, T::otsu));
  const Quality fixed = report("Zurich", "exg > 0.10 (fixed)", set, method(VegetationIndex::exg, T::fixed, 0.10));
  const Quality gli = report("Zurich", "gli + auto", set, method(VegetationIndex::gli, T::guarded));
  const Quality vari = report("Zurich", "vari + auto", set, method(VegetationIndex::vari, T::guarded));
  const Quality best = report("Zurich", "exg + auto (default)", set, {});
  EXPECT_GE(otsu.mean_iou, 0.39);
  EXPECT_GE(fixed.mean_iou, 0.38);
  EXPECT_GE(gli.mean_iou, 0.38);
  EXPECT_GE(vari.mean_iou, 0.38);
  EXPECT_GE(best.mean_iou, 0.41);
  EXPECT_LE(best.mean_abs_fraction_error, 0.12);
}

// Dubai: 39 satellite tiles, 6-class masks; Vegetation = (254, 221, 58).
TEST(CoverageQuality, DubaiVegetationMasks) {
  REQUIRE_SHARED("dubai-aerial-hitl");
  std::vector<Labelled> set;
  for (const char* tile : {"tile1", "tile3", "tile4", "tile6", "tile8"}) {
    std::vector<fs::path> images;
    for (const auto& e : fs::directory_iterator(data_dir / tile / "images")) images.push_back(e.path());
    std::sort(images.begin(), images.end());
    for (const fs::path& p : images) {
      Labelled l;
      l.image = read_raster(p.string());
      const Raster m = read_raster((data_dir / tile / "masks" / p.filename().replace_extension(".png")).string());
      ASSERT_EQ(m.width, l.image.width);
      ASSERT_GE(m.channels, 3);
      l.truth.resize(static_cast<std::size_t>(m.width) * m.height);
      for (std::size_t i = 0; i < l.truth.size(); ++i) {
        const float* c = &m.data[i * m.channels];
        l.truth[i] = std::lround(c[0] * 255) == 254 && std::lround(c[1] * 255) == 221 && std::lround(c[2] * 255) == 58;
      }
      set.push_back(std::move(l));
    }
  }
  ASSERT_EQ(set.size(), 39u);
  const Quality otsu = report("Dubai", "exg + otsu", set, method(VegetationIndex::exg, T::otsu));
  const Quality fixed = report("Dubai", "exg > 0.02 (fixed)", set, method(VegetationIndex::exg, T::fixed, 0.02));
  const Quality vfixed = report("Dubai", "vari > 0.02 (fixed)", set, method(VegetationIndex::vari, T::fixed, 0.02));
  const Quality vari = report("Dubai", "vari + auto", set, method(VegetationIndex::vari, T::guarded));
  const Quality best = report("Dubai", "exg + auto (default)", set, {});
  EXPECT_GE(otsu.mean_iou, 0.08);
  EXPECT_GE(fixed.mean_iou, 0.13);
  EXPECT_GE(vfixed.pooled_iou, 0.24);
  EXPECT_GE(vari.mean_iou, 0.12);
  EXPECT_GE(best.mean_iou, 0.10);
  EXPECT_LE(best.mean_abs_fraction_error, otsu.mean_abs_fraction_error);
  EXPECT_LE(best.mean_abs_fraction_error, 0.18);
}

}  // namespace
