#include "geo/projection.h"

#include <GeographicLib/UTMUPS.hpp>

#include "core/error.h"

namespace gf::geo {

Projection Projection::for_lonlat(double lon, double lat) {
  if (!(lat >= -90.0 && lat <= 90.0 && lon >= -180.0 && lon <= 180.0))
    throw InputError("projection", "coordinates are not lon/lat degrees (use --units metres for planar data)");
  Projection p;
  p.units_ = Units::lonlat;
  p.zone_ = GeographicLib::UTMUPS::StandardZone(lat, lon);
  p.north_ = lat >= 0.0;
  return p;
}

Vec2 Projection::forward(double lon, double lat) const {
  if (units_ == Units::metres) return {lon, lat};
  int zone = 0;
  bool north = false;
  double x = 0, y = 0, gamma = 0, k = 0;
  try {
    GeographicLib::UTMUPS::Forward(lat, lon, zone, north, x, y, gamma, k, zone_);
  } catch (const GeographicLib::GeographicErr& e) {
    throw InputError("projection", std::string("lon/lat (") + std::to_string(lon) + ", " + std::to_string(lat) +
                                       ") cannot be projected: " + e.what());
  }
  // Keep one northing convention for the whole data set even if it crosses the equator.
  if (north != north_) y += north_ ? -10000000.0 : 10000000.0;
  return {x, y};
}

Vec2 Projection::reverse(Vec2 p) const {
  if (units_ == Units::metres) return p;
  double lat = 0, lon = 0;
  double y = p.y;
  bool north = north_;
  if (zone_ != 0 && y < 0 && north_) {
    y += 10000000.0;
    north = false;
  }
  try {
    GeographicLib::UTMUPS::Reverse(zone_, north, p.x, y, lat, lon);
  } catch (const GeographicLib::GeographicErr& e) {
    throw InputError("projection", std::string("point cannot be converted back to lon/lat: ") + e.what());
  }
  return {lon, lat};
}

std::string Projection::describe() const {
  if (units_ == Units::metres) return "local metres";
  if (zone_ == 0) return std::string("UPS ") + (north_ ? "north" : "south") + " (WGS84)";
  return "UTM zone " + std::to_string(zone_) + (north_ ? "N" : "S") + " (WGS84)";
}

}  // namespace gf::geo
