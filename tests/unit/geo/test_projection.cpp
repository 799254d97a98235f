#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "geo/projection.h"

namespace {

using gf::geo::MapCrs;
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

TEST(MapCrs, KnownFamiliesAndTheirCoordinates) {
  const Projection berlin = Projection::for_lonlat(13.43, 52.48);
  for (const char* same : {"EPSG:32633", "EPSG:25833"}) {
    const auto crs = MapCrs::from_name(same);
    ASSERT_TRUE(crs) << same;
    EXPECT_TRUE(crs->same_frame(berlin)) << same;
    const gf::geo::Vec2 a = crs->from_lonlat(13.43, 52.48), b = berlin.forward(13.43, 52.48);
    EXPECT_NEAR(a.x, b.x, 1e-6);
    EXPECT_NEAR(a.y, b.y, 1e-6);
  }
  // Another zone: the neighbouring zone's easting of the same point is larger (the point lies east of its meridian).
  const auto z32 = MapCrs::from_name("EPSG:32632");
  ASSERT_TRUE(z32);
  EXPECT_FALSE(z32->same_frame(berlin));
  EXPECT_GT(z32->from_lonlat(13.43, 52.48).x, 800000);
  // Web Mercator: the equator at Greenwich is the origin; 180 deg is half the circumference.
  const auto merc = MapCrs::from_name("EPSG:3857");
  ASSERT_TRUE(merc);
  EXPECT_NEAR(merc->from_lonlat(0, 0).x, 0, 1e-9);
  EXPECT_NEAR(merc->from_lonlat(180, 0).x, 20037508.342789244, 1e-6);
  EXPECT_NEAR(merc->from_lonlat(0, 45).y, 5621521.486192066, 1e-3);
  EXPECT_THROW(merc->from_lonlat(0, 89), gf::InputError);
  const auto ll = MapCrs::from_name("EPSG:4326");
  ASSERT_TRUE(ll);
  EXPECT_EQ(ll->from_lonlat(1.5, 2.5).y, 2.5);
  const auto south = MapCrs::from_name("EPSG:32733");
  ASSERT_TRUE(south);
  EXPECT_NEAR(south->from_lonlat(15, -10).y, 10000000 - 0.9996 * 1105854.83, 1.0);  // 10 deg S: k0 x meridian arc
  for (const char* other : {"EPSG:2056", "EPSG:26924", "EPSG:326", "EPSG:32633x", "", "UTM33"})
    EXPECT_FALSE(MapCrs::from_name(other)) << other;
}

}  // namespace
