#include "geo/projection.h"

#include <GeographicLib/UTMUPS.hpp>

#include <cctype>
#include <cmath>
#include <exception>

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

namespace {

// lon/lat -> easting/northing in UTM zone `zone` (0 = UPS), northings in the
// convention of hemisphere `north` even across the equator.
Vec2 utm_forward(double lon, double lat, int zone, bool north) {
  int z = 0;
  bool n = false;
  double x = 0, y = 0, gamma = 0, k = 0;
  try {
    GeographicLib::UTMUPS::Forward(lat, lon, z, n, x, y, gamma, k, zone);
  } catch (const GeographicLib::GeographicErr& e) {
    throw InputError("projection", std::string("lon/lat (") + std::to_string(lon) + ", " + std::to_string(lat) +
                                       ") cannot be projected: " + e.what());
  }
  if (n != north) y += north ? -10000000.0 : 10000000.0;
  return {x, y};
}

}  // namespace

Vec2 Projection::forward(double lon, double lat) const {
  if (units_ == Units::metres) return {lon, lat};
  // One northing convention for the whole data set even if it crosses the equator.
  return utm_forward(lon, lat, zone_, north_);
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

std::optional<int> epsg_code(const std::string& crs) {
  if (crs.size() < 5) return std::nullopt;
  std::string prefix = crs.substr(0, 5);
  for (char& c : prefix) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (prefix != "epsg:") return std::nullopt;
  try {
    std::size_t used = 0;
    const int code = std::stoi(crs.substr(5), &used);
    if (used + 5 != crs.size() || code <= 0) return std::nullopt;
    return code;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<MapCrs> MapCrs::from_name(const std::string& crs) {
  const std::optional<int> epsg = epsg_code(crs);
  if (!epsg) return std::nullopt;
  const int code = *epsg;
  MapCrs m;
  if (code == 4326) return m;
  if (code == 3857) {
    m.kind_ = Kind::web_mercator;
    return m;
  }
  m.kind_ = Kind::utm;
  if (code >= 32601 && code <= 32660) m.zone_ = code - 32600;
  else if (code >= 32701 && code <= 32760) m.zone_ = code - 32700, m.north_ = false;
  else if (code >= 26901 && code <= 26923) m.zone_ = code - 26900, m.datum_ = Datum::nad83;
  else if (code >= 25828 && code <= 25838) m.zone_ = code - 25800, m.datum_ = Datum::etrs89;
  else return std::nullopt;
  return m;
}

Vec2 MapCrs::from_lonlat(double lon, double lat) const {
  switch (kind_) {
    case Kind::lonlat: return {lon, lat};
    case Kind::web_mercator: {
      if (!(std::abs(lat) < 85.06))
        throw InputError("projection", "latitude " + std::to_string(lat) + " is outside Web Mercator");
      constexpr double r = 6378137.0, deg = 3.14159265358979323846 / 180.0;
      return {r * lon * deg, r * std::log(std::tan(3.14159265358979323846 / 4 + lat * deg / 2))};
    }
    case Kind::utm: break;
  }
  return utm_forward(lon, lat, zone_, north_);
}

bool MapCrs::same_frame(const Projection& p) const {
  return kind_ == Kind::utm && p.units() == Units::lonlat && p.zone() == zone_ && p.north() == north_;
}

}  // namespace gf::geo
