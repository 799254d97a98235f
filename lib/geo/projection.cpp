#include "geo/projection.h"

#include <array>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <cstdio>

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

Projection Projection::for_crs(const Crs& source, const Crs& output, const std::optional<Crs>& work, double lon,
                               double lat) {
  Projection p = work ? Projection() : for_lonlat(lon, lat);
  p.units_ = Units::lonlat;
  p.source_name_ = source.identifier().value_or(source.name());
  if (!output.is_wgs84_lonlat()) p.output_crs_ = output;
  p.output_as_input_ = output.equivalent(source) || (output.is_wgs84_lonlat() && source.is_wgs84_lonlat());
  if (!source.is_wgs84_lonlat()) {
    if (const std::optional<Box> area = source.area_of_use()) {
      // A margin: parcels a little beyond the declared area are common and
      // project well; points a degree away are a wrong CRS, not a parcel.
      constexpr double margin = 1.0;
      p.area_ = area->inflated(margin);
    }
  }
  if (work) {
    if (work->geographic() || std::abs(work->metres_per_unit() - 1.0) > 1e-12)
      throw UsageError("--work-crs", "the work CRS must be a projected CRS in metres, not " + work->name());
    p.in_ = std::make_shared<CrsTransform>(source, *work);
    p.out_ = std::make_shared<CrsTransform>(*work, output);
    p.work_ = std::make_shared<CrsTransform>(*work, Crs::wgs84_lonlat());
    p.zone_ = 0;
    return p;
  }
  if (!source.is_wgs84_lonlat()) p.in_ = std::make_shared<CrsTransform>(source, Crs::wgs84_lonlat());
  if (!output.is_wgs84_lonlat()) p.out_ = std::make_shared<CrsTransform>(Crs::wgs84_lonlat(), output);
  return p;
}

Projection Projection::planar(const Crs& crs) {
  Projection p;
  p.output_crs_ = crs;
  p.source_name_ = crs.identifier().value_or(crs.name());
  return p;
}

Vec2 Projection::forward(double x, double y) const {
  if (units_ == Units::metres) return {x, y};
  if (work_) {
    const Vec2 w = in_->forward({x, y});
    if (area_) check_area(x, y, work_->forward(w));
    return w;
  }
  const Vec2 ll = in_ ? in_->forward({x, y}) : Vec2{x, y};
  if (area_) check_area(x, y, ll);
  // One northing convention for the whole data set even if it crosses the equator.
  return utm_forward(ll.x, ll.y, zone_, north_);
}

void Projection::check_area(double x, double y, Vec2 ll) const {
  if (!area_->contains(ll)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "point (%.10g, %.10g) lies at lon/lat (%.5f, %.5f), outside the area of use of ", x,
                  y, ll.x, ll.y);
    throw InputError("projection", buf + source_name_ + ": the coordinates are not in that CRS");
  }
}

namespace {

Vec2 utm_reverse(Vec2 p, int zone, bool north) {
  double lat = 0, lon = 0;
  double y = p.y;
  if (zone != 0 && y < 0 && north) {
    y += 10000000.0;
    north = false;
  }
  try {
    GeographicLib::UTMUPS::Reverse(zone, north, p.x, y, lat, lon);
  } catch (const GeographicLib::GeographicErr& e) {
    throw InputError("projection", std::string("point cannot be converted back to lon/lat: ") + e.what());
  }
  return {lon, lat};
}

}  // namespace

Vec2 Projection::reverse(Vec2 p) const {
  if (units_ == Units::metres) return p;
  if (work_) return out_->forward(p);
  const Vec2 ll = utm_reverse(p, zone_, north_);
  return out_ ? out_->forward(ll) : ll;
}

Vec2 Projection::lonlat(Vec2 p) const {
  if (units_ == Units::metres) throw InputError("projection", "planar metres have no lon/lat");
  if (work_) return work_->forward(p);
  return utm_reverse(p, zone_, north_);
}

std::array<double, 16> Projection::local_to_ecef(Vec2 origin) const {
  // Measured, not derived: the work frame's east and north steps at the
  // origin carried to ECEF give the columns (grid convergence and scale
  // included), up is the ellipsoid normal.
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  auto ecef = [&](Vec2 p, double h, std::array<double, 3>& out) {
    const Vec2 ll = lonlat(p);
    earth.Forward(ll.y, ll.x, h, out[0], out[1], out[2]);
  };
  constexpr double step = 1.0;
  std::array<double, 3> o, e, n, u;
  ecef(origin, 0.0, o);
  ecef({origin.x + step, origin.y}, 0.0, e);
  ecef({origin.x, origin.y + step}, 0.0, n);
  ecef(origin, step, u);
  std::array<double, 16> m{};
  for (int i = 0; i < 3; ++i) {
    m[static_cast<std::size_t>(i)] = (e[i] - o[i]) / step;
    m[static_cast<std::size_t>(4 + i)] = (n[i] - o[i]) / step;
    m[static_cast<std::size_t>(8 + i)] = (u[i] - o[i]) / step;
    m[static_cast<std::size_t>(12 + i)] = o[i];
  }
  m[15] = 1.0;
  return m;
}

int Projection::utm_epsg() const {
  if (units_ == Units::metres || work_ || zone_ == 0) return 0;
  return (north_ ? 32600 : 32700) + zone_;
}

bool Projection::output_geographic() const {
  if (units_ == Units::metres) return false;
  return !output_crs_ || output_crs_->geographic();
}

std::string Projection::describe() const {
  if (units_ == Units::metres) return output_crs_ ? "planar " + source_name_ + " (no projection)" : "local metres";
  if (work_) return source_name_ + " via " + in_->to().identifier().value_or(in_->to().name());
  std::string frame = zone_ == 0 ? std::string("UPS ") + (north_ ? "north" : "south") + " (WGS84)"
                                 : "UTM zone " + std::to_string(zone_) + (north_ ? "N" : "S") + " (WGS84)";
  if (in_ || out_) frame = source_name_ + " via " + frame;
  return frame;
}

}  // namespace gf::geo
