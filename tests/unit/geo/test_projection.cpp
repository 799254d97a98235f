#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "geo/crs.h"
#include "geo/projection.h"

namespace {

using gf::geo::Projection;

TEST(Projection, UtmRoundTripAndZone) {
  const Projection p = Projection::for_lonlat(13.43, 52.48);  // Berlin: zone 33N
  EXPECT_EQ(p.zone(), 33);
  EXPECT_TRUE(p.north());
  const gf::geo::Vec2 m = p.forward(13.43, 52.48);
  EXPECT_NEAR(m.x, 393000, 2000);  // 15 deg E is the central meridian: west of it, below 500 km
  const gf::geo::Vec2 ll = p.reverse(m);
  EXPECT_NEAR(ll.x, 13.43, 1e-9);
  EXPECT_NEAR(ll.y, 52.48, 1e-9);
  EXPECT_THROW(Projection::for_lonlat(500000, 5800000), gf::InputError);
}

// The map CRSs of the imagery (WGS 84 / NAD83 / ETRS89 UTM, Web Mercator,
// lon/lat) through PROJ agree with the UTM work frame and the textbook values.
TEST(Projection, MapCrsFamiliesThroughProjAgreeWithTheWorkFrame) {
  using gf::geo::Crs;
  using gf::geo::CrsTransform;
  const Projection berlin = Projection::for_lonlat(13.43, 52.48);
  EXPECT_EQ(berlin.utm_epsg(), 32633);
  for (const char* same : {"EPSG:32633", "EPSG:25833"}) {
    const CrsTransform to_map(Crs::wgs84_lonlat(), Crs::parse(same, "test"));
    const gf::geo::Vec2 a = to_map.forward({13.43, 52.48}), b = berlin.forward(13.43, 52.48);
    EXPECT_NEAR(a.x, b.x, 1e-3) << same;  // ETRS89 is WGS 84 to PROJ without a grid
    EXPECT_NEAR(a.y, b.y, 1e-3) << same;
  }
  EXPECT_TRUE(
      Crs::parse("EPSG:32633", "test").equivalent(Crs::parse("EPSG:" + std::to_string(berlin.utm_epsg()), "test")));
  EXPECT_FALSE(Crs::parse("EPSG:32632", "test").equivalent(Crs::parse("EPSG:32633", "test")));
  // Another zone: the neighbouring zone's easting of the same point is larger (the point lies east of its meridian).
  EXPECT_GT(CrsTransform(Crs::wgs84_lonlat(), Crs::parse("EPSG:32632", "test")).forward({13.43, 52.48}).x, 800000);
  // Web Mercator: the equator at Greenwich is the origin; 180 deg is half the circumference.
  const CrsTransform merc(Crs::wgs84_lonlat(), Crs::parse("EPSG:3857", "test"));
  EXPECT_NEAR(merc.forward({0, 0}).x, 0, 1e-9);
  EXPECT_NEAR(merc.forward({180, 0}).x, 20037508.342789244, 1e-6);
  EXPECT_NEAR(merc.forward({0, 45}).y, 5621521.486192066, 1e-3);
  EXPECT_EQ(CrsTransform(Crs::wgs84_lonlat(), Crs::parse("EPSG:4326", "test")).forward({1.5, 2.5}).y, 2.5);
  const CrsTransform south(Crs::wgs84_lonlat(), Crs::parse("EPSG:32733", "test"));
  EXPECT_NEAR(south.forward({15, -10}).y, 10000000 - 0.9996 * 1105854.83, 1.0);  // 10 deg S: k0 x meridian arc
  for (const char* other : {"EPSG:326", "EPSG:32633x", "", "UTM33"})
    EXPECT_THROW(Crs::parse(other, "test"), gf::InputError) << other;
}

}  // namespace
