#include <gtest/gtest.h>

#include "core/error.h"
#include "io/geojson.h"

namespace {

using namespace gf::io;

TEST(GeoJson, ReadsPolygonsWithHolesAndDropsClosingVertex) {
  const auto doc = parse_geojson(R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "id": "a", "properties": {"zone": "other"}, "geometry": {"type": "Polygon",
     "coordinates": [[[0,0],[10,0],[10,10],[0,10],[0,0]], [[2,2],[4,2],[4,4],[2,2]]]}},
    {"type": "Feature", "properties": {"id": 7}, "geometry": {"type": "Point", "coordinates": [1.5, 2.25]}}]})",
                                 "t.geojson");
  const auto f = read_features(doc, gf::geo::Projection());
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].id, "a");
  EXPECT_EQ(f[0].polygons[0].outer.size(), 4u);
  EXPECT_EQ(f[0].polygons[0].holes[0].size(), 3u);
  EXPECT_EQ(f[1].id, "7");
  EXPECT_EQ(f[1].kind, GeometryKind::point);
  EXPECT_EQ(coordinate_decimals(doc), 0);
}

TEST(GeoJson, ErrorsNameFileAndFeature) {
  try {
    parse_geojson("{not json", "bad.geojson");
    FAIL();
  } catch (const gf::InputError& e) {
    EXPECT_EQ(e.where(), "bad.geojson");
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos);
  }
  const auto doc = parse_geojson(R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "id": "x", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[0,0],[1,0]]]}}]})",
                                 "f.geojson");
  try {
    read_features(doc, gf::geo::Projection());
    FAIL();
  } catch (const gf::InputError& e) {
    EXPECT_EQ(e.where(), "f.geojson: feature 0 (id 'x')");
  }
  EXPECT_THROW(parse_geojson(R"({"type": "Topology"})", "t"), gf::InputError);
}

TEST(GeoJson, ProjectionRoundTripsLonLat) {
  const auto doc = parse_geojson(R"({"type": "Feature", "properties": {}, "geometry": {"type": "Point",
     "coordinates": [13.4414127, 52.4721647]}})",
                                 "p");
  const auto proj = choose_projection({&doc}, gf::geo::Units::lonlat);
  EXPECT_EQ(proj.zone(), 33);
  const auto f = read_features(doc, proj);
  const auto geometry = point_geometry(f[0].points[0], proj, coordinate_decimals(doc));
  EXPECT_EQ(geometry["coordinates"][0].get<double>(), 13.4414127);
  EXPECT_EQ(geometry["coordinates"][1].get<double>(), 52.4721647);
  EXPECT_EQ(coordinate_decimals(doc), 7);
}

TEST(GeoJson, RejectsMetresAsLonLat) {
  const auto doc = parse_geojson(R"({"type": "Feature", "properties": {}, "geometry": {"type": "Point",
     "coordinates": [385000, 5815000]}})",
                                 "m");
  EXPECT_THROW(choose_projection({&doc}, gf::geo::Units::lonlat), gf::InputError);
  EXPECT_NO_THROW(choose_projection({&doc}, gf::geo::Units::metres));
}

}  // namespace
