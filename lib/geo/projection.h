// Projection between WGS84 lon/lat (degrees) and local planar metres.
//
// The frame is the UTM zone (or UPS cap) of a reference point, as computed by
// GeographicLib: grid metres (scale error under 0.04 % inside a zone),
// easting/northing with no false origin shift applied by us. The zone is the
// standard zone of the reference point, so the frame changes only when the
// data moves to another zone. `Units::metres` skips the projection: input
// coordinates are already planar metres and are written back unchanged.
#pragma once

#include <optional>
#include <string>

#include "geo/polygon.h"

namespace gf::geo {

enum class Units { lonlat, metres };

class Projection {
 public:
  // Identity frame: coordinates are metres already.
  Projection() = default;
  // UTM/UPS frame of the point (lon, lat) in degrees.
  static Projection for_lonlat(double lon, double lat);

  Units units() const { return units_; }
  // lon/lat (degrees) -> metres; identity for Units::metres.
  Vec2 forward(double lon, double lat) const;
  // metres -> lon/lat (degrees); identity for Units::metres.
  Vec2 reverse(Vec2 p) const;
  // e.g. "UTM zone 33N (WGS84)", "local metres".
  std::string describe() const;
  int zone() const { return zone_; }
  bool north() const { return north_; }

 private:
  Units units_ = Units::metres;
  int zone_ = 0;
  bool north_ = true;
};

// The code n of a CRS named "EPSG:n" (any case), nullopt for other names.
std::optional<int> epsg_code(const std::string& crs);

// The CRS of a georeferenced map, for the families imagery comes in:
// EPSG:4326 (WGS 84 lon/lat, degrees), EPSG:3857 (Web Mercator, metres),
// 326zz / 327zz (WGS 84 / UTM zone zz north / south), 269zz (NAD83 / UTM,
// zones 1-23) and 258zz (ETRS89 / UTM, zones 28-38). NAD83 and ETRS89 are
// taken as WGS 84: they differ from it by about a metre, under a pixel of
// the imagery here.
class MapCrs {
 public:
  // "EPSG:n"; nullopt for any other CRS.
  static std::optional<MapCrs> from_name(const std::string& crs);
  // lon/lat (degrees) -> the map's coordinates. Throws InputError where the
  // CRS does not reach (e.g. Web Mercator beyond 85 degrees).
  Vec2 from_lonlat(double lon, double lat) const;
  // Whether the map's coordinates are those of `p` (a UTM frame of the same
  // zone and hemisphere), so no conversion is needed.
  bool same_frame(const Projection& p) const;

  enum class Kind { lonlat, web_mercator, utm };
  enum class Datum { wgs84, nad83, etrs89 };  // as named; all computed as WGS 84
  Kind kind() const { return kind_; }
  Datum datum() const { return datum_; }
  int zone() const { return zone_; }  // UTM only
  bool north() const { return north_; }

 private:
  Kind kind_ = Kind::lonlat;
  Datum datum_ = Datum::wgs84;
  int zone_ = 0;
  bool north_ = true;
};

}  // namespace gf::geo
