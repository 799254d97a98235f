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

namespace {

// Lots on both sides of the antimeridian (a town in Fiji) share one UTM
// frame: zone 1 or 60, not the zone of longitude 0 that the middle of the
// bounds would give, and the two lots lie metres apart in it.
TEST(GeoJson, LotsAcrossTheAntimeridianShareOneFrame) {
  const GeoJsonDocument doc = parse_geojson(R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"id": "east"}, "geometry": {"type": "Polygon", "coordinates":
      [[[179.9990, -16.5], [179.9999, -16.5], [179.9999, -16.4992], [179.9990, -16.4992], [179.9990, -16.5]]]}},
    {"type": "Feature", "properties": {"id": "west"}, "geometry": {"type": "Polygon", "coordinates":
      [[[-179.9999, -16.5], [-179.9990, -16.5], [-179.9990, -16.4992], [-179.9999, -16.4992], [-179.9999, -16.5]]]}}]})",
                                            "fiji.geojson");
  const gf::geo::Projection p = choose_projection({&doc}, gf::geo::Units::lonlat);
  EXPECT_TRUE(p.zone() == 1 || p.zone() == 60) << p.describe();
  EXPECT_FALSE(p.north());
  const std::vector<Feature> lots = read_features(doc, p);
  ASSERT_EQ(lots.size(), 2u);
  const gf::geo::Box east = gf::geo::bounds(lots[0].polygons), west = gf::geo::bounds(lots[1].polygons);
  // East lot's south-east corner (179.9999 E) and west lot's south-west
  // corner (179.9999 W): 0.0002 degrees of longitude at 16.5 S, 21.35 m on
  // the ground (times the UTM scale 3 degrees off the central meridian).
  const gf::geo::Vec2 se = lots[0].polygons[0].outer[1], sw = lots[1].polygons[0].outer[0];
  EXPECT_NEAR(gf::geo::distance(se, sw), 21.35 * 1.0009, 0.05);
  EXPECT_GT(west.min.x, east.max.x - 2.0) << "west of the line lies east of the east lot in the frame";
  // Round trip back to lon/lat keeps each side's sign.
  EXPECT_GT(p.reverse(gf::geo::Vec2{east.min.x, east.min.y}).x, 179.0);
  EXPECT_LT(p.reverse(gf::geo::Vec2{west.max.x, west.min.y}).x, -179.0);
  // Data that do go around the globe keep the plain middle.
  const GeoJsonDocument wide = parse_geojson(R"({"type": "Feature", "properties": {}, "geometry": {"type":
    "MultiPoint", "coordinates": [[-170, 10], [-60, 10], [50, 10], [160, 10]]}})",
                                             "wide.geojson");
  EXPECT_EQ(choose_projection({&wide}, gf::geo::Units::lonlat).zone(), 30);
}

}  // namespace
