// Coordinate reference systems and the transformations between them, as
// PROJ knows them (the one adapter is adapters/proj_crs.cpp).
//
// A CRS is given as anything PROJ reads: "EPSG:2249", "OGC:CRS84",
// "urn:ogc:def:crs:EPSG::26986", WKT (1 or 2), PROJJSON or a "+proj=" string.
// Coordinates are always easting-first (x = longitude or easting), the order
// GIS files store them in, whatever axis order the CRS defines. Datum shifts
// are PROJ's choice of operation for the pair, WGS 84 taken as EPSG:4326 so
// that the choice is the one GDAL and QGIS make, with the grids Debian's
// proj-data installs and no network access: a run is the same on every
// machine with the same packages.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "geo/polygon.h"

namespace gf::geo {

namespace detail {
struct CrsHandle;
struct TransformHandle;
}  // namespace detail

class Crs {
 public:
  // WGS 84 longitude/latitude in degrees (EPSG:4326, easting-first as
  // everywhere here: OGC:CRS84), the CRS of RFC 7946 GeoJSON.
  static Crs wgs84_lonlat();
  // Throws InputError(where, ...) naming the definition when PROJ cannot
  // read it or it is not a CRS.
  static Crs parse(const std::string& definition, const std::string& where);

  // The definition as given.
  const std::string& definition() const;
  // e.g. "NAD83 / Massachusetts Mainland (ftUS)".
  std::string name() const;
  // "EPSG:2249" when the CRS is one of the EPSG registry's (or OGC's), else nullopt.
  std::optional<std::string> identifier() const;
  // Whether coordinates are angles (longitude, latitude).
  bool geographic() const;
  // Whether it is WGS 84 longitude/latitude (OGC:CRS84, or EPSG:4326 in
  // either axis order), the frame the geodesic code works from.
  bool is_wgs84_lonlat() const;
  // Metres per unit of a projected CRS's first axis (0.3048006 for US feet),
  // 0 for a geographic CRS.
  double metres_per_unit() const;
  // The area of use, longitude/latitude degrees, when the CRS declares one.
  std::optional<Box> area_of_use() const;
  // Same coordinates for the same points (names may differ).
  bool equivalent(const Crs& other) const;
  // WKT 2 (2019); `esri` gives the WKT 1 dialect of .prj files.
  std::string wkt(bool esri = false) const;

  const detail::CrsHandle& handle() const { return *handle_; }

 private:
  Crs() = default;
  std::shared_ptr<const detail::CrsHandle> handle_;
};

// A transformation from one CRS to another, both easting-first. Safe to use
// from several threads (all PROJ calls are serialised).
class CrsTransform {
 public:
  CrsTransform(const Crs& from, const Crs& to);
  // Throws InputError("projection", ...) naming the point when it cannot be
  // transformed (outside the projection's domain).
  Vec2 forward(Vec2 p) const;
  Vec2 inverse(Vec2 p) const;
  const Crs& from() const { return from_; }
  const Crs& to() const { return to_; }

 private:
  Crs from_, to_;
  std::shared_ptr<const detail::TransformHandle> handle_;
};

}  // namespace gf::geo
