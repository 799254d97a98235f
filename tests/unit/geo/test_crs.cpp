// CRSs through PROJ: what the adapter says of a CRS, transformations checked
// against independent figures (GeographicLib's geodesics, published
// parameters), and the Projection that chains PROJ to the UTM frame.
#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <cmath>

#include "core/error.h"
#include "geo/crs.h"
#include "geo/projection.h"

namespace {

using gf::geo::Crs;
using gf::geo::CrsTransform;
using gf::geo::Projection;
using gf::geo::Vec2;

TEST(Crs, DescribesStatePlaneAndLonLat) {
  const Crs ma = Crs::parse("EPSG:2249", "test");
  EXPECT_NE(ma.name().find("Massachusetts Mainland (ftUS)"), std::string::npos) << ma.name();
  EXPECT_EQ(ma.identifier().value_or(""), "EPSG:2249");
  EXPECT_FALSE(ma.geographic());
  EXPECT_NEAR(ma.metres_per_unit(), 1200.0 / 3937.0, 1e-12);  // the US survey foot
  ASSERT_TRUE(ma.area_of_use());
  EXPECT_TRUE(ma.area_of_use()->contains({-71.1, 42.36}));
  EXPECT_FALSE(ma.area_of_use()->contains({13.4, 52.5}));
  // The same CRS written as WKT is recognised, and keeps its identity.
  const Crs from_wkt = Crs::parse(ma.wkt(), "test");
  EXPECT_TRUE(from_wkt.equivalent(ma));
  EXPECT_EQ(from_wkt.identifier().value_or(""), "EPSG:2249");
  EXPECT_NE(ma.wkt(true).find("PROJCS["), std::string::npos);  // the .prj dialect

  for (const char* lonlat : {"EPSG:4326", "OGC:CRS84", "urn:ogc:def:crs:OGC:1.3:CRS84", "+proj=longlat +datum=WGS84"})
    EXPECT_TRUE(Crs::parse(lonlat, "test").is_wgs84_lonlat()) << lonlat;
  for (const char* other : {"EPSG:4269", "EPSG:2249", "EPSG:3857"})
    EXPECT_FALSE(Crs::parse(other, "test").is_wgs84_lonlat()) << other;
  EXPECT_TRUE(Crs::parse("EPSG:4269", "test").geographic());
  EXPECT_EQ(Crs::parse("EPSG:3857", "test").metres_per_unit(), 1.0);
}

TEST(Crs, RefusesWhatIsNotAHorizontalCrs) {
  for (const char* bad : {"", "EPSG:99999999", "not a crs", "EPSG:4978" /* geocentric */, "EPSG:5703" /* heights */,
                          "+proj=utm +zone=99"}) {
    try {
      (void)Crs::parse(bad, "lots.gpkg");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const gf::InputError& e) {
      EXPECT_EQ(e.where(), "lots.gpkg") << bad;
    }
  }
}

// Distances in a conformal projection are geodesic distances times the
// local scale: here checked against GeographicLib over 1 km in Cambridge.
TEST(CrsTransform, StatePlaneMatchesGeodesicsAndRoundTrips) {
  const Crs ma = Crs::parse("EPSG:26986", "test");  // NAD83 / Massachusetts Mainland, metres
  const CrsTransform t(Crs::wgs84_lonlat(), ma);
  const Vec2 a{-71.1040, 42.3600}, b{-71.0920, 42.3650};
  const Vec2 pa = t.forward(a), pb = t.forward(b);
  double s12 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.y, a.x, b.y, b.x, s12);
  // Scale of the Lambert conic between its standard parallels: within 1e-4 of 1.
  EXPECT_NEAR(std::hypot(pb.x - pa.x, pb.y - pa.y) / s12, 1.0, 1e-4);
  // The false origin: 200 km east and 750 km north of (41 N, 71.5 W).
  EXPECT_NEAR(t.forward({-71.5, 41.0}).x, 200000.0, 1e-3);
  EXPECT_NEAR(t.forward({-71.5, 41.0}).y, 750000.0, 1e-3);
  const Vec2 back = t.inverse(pa);
  EXPECT_NEAR(back.x, a.x, 1e-10);
  EXPECT_NEAR(back.y, a.y, 1e-10);
  EXPECT_THROW(CrsTransform(Crs::wgs84_lonlat(), Crs::parse("EPSG:32633", "test")).forward({15.0, 95.0}),
               gf::InputError);
}

// Input in a state plane reaches the same UTM metres as the same points in
// lon/lat, output comes back in the state plane, and a point far outside
// the CRS's area of use is an error naming it.
TEST(Projection, FromAnyCrsThroughLonLat) {
  const Crs ma = Crs::parse("EPSG:2249", "test");
  const CrsTransform to_ma(Crs::wgs84_lonlat(), ma);
  const Projection plain = Projection::for_lonlat(-71.1, 42.36);
  const Projection p = Projection::for_crs(ma, ma, std::nullopt, -71.1, 42.36);
  EXPECT_EQ(p.zone(), 19);
  EXPECT_TRUE(p.output_as_input());
  EXPECT_FALSE(p.output_geographic());
  ASSERT_TRUE(p.output_crs());
  EXPECT_NE(p.describe().find("EPSG:2249 via UTM zone 19N"), std::string::npos) << p.describe();
  for (const Vec2 ll : {Vec2{-71.1, 42.36}, Vec2{-71.05, 42.40}}) {
    const Vec2 ft = to_ma.forward(ll);
    const Vec2 m = p.forward(ft.x, ft.y), ref = plain.forward(ll.x, ll.y);
    EXPECT_NEAR(m.x, ref.x, 1e-6);
    EXPECT_NEAR(m.y, ref.y, 1e-6);
    const Vec2 out = p.reverse(m);
    EXPECT_NEAR(out.x, ft.x, 1e-6);
    EXPECT_NEAR(out.y, ft.y, 1e-6);
    EXPECT_NEAR(p.lonlat(m).x, ll.x, 1e-9);
  }
  // Berlin in Massachusetts feet: not a parcel of that CRS.
  const Vec2 berlin = CrsTransform(Crs::wgs84_lonlat(), ma).forward({13.4, 52.5});
  if (std::isfinite(berlin.x)) {
    EXPECT_THROW(p.forward(berlin.x, berlin.y), gf::InputError);
  }
  EXPECT_THROW(p.forward(-5e7, 9e7), gf::InputError);

  // Another output CRS, and a work CRS in degrees refused.
  const Projection to_lonlat = Projection::for_crs(ma, Crs::wgs84_lonlat(), std::nullopt, -71.1, 42.36);
  EXPECT_FALSE(to_lonlat.output_as_input());
  EXPECT_TRUE(to_lonlat.output_geographic());
  EXPECT_FALSE(to_lonlat.output_crs());
  EXPECT_THROW(Projection::for_crs(ma, ma, Crs::parse("EPSG:4269", "test"), -71.1, 42.36), gf::UsageError);
  EXPECT_THROW(Projection::for_crs(ma, ma, ma, -71.1, 42.36), gf::UsageError);  // projected, but in feet
  const Projection work = Projection::for_crs(ma, ma, Crs::parse("EPSG:26986", "test"), -71.1, 42.36);
  const Vec2 ft = to_ma.forward({-71.1, 42.36});
  const Vec2 m = work.forward(ft.x, ft.y);
  EXPECT_NEAR(m.x, ft.x * 1200.0 / 3937.0, 1e-3);  // the two share the projection; only units differ
  EXPECT_NEAR(work.reverse(m).y, ft.y, 1e-6);
}

}  // namespace
