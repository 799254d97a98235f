// Projection between the coordinates of the input files and the local
// planar metres the methods work in (the work frame), and back to the
// coordinates of the output.
//
// By default the work frame is the UTM zone (or UPS cap) of a reference
// point, as computed by GeographicLib: grid metres (scale error under 0.04 %
// inside a zone), easting/northing with no false origin shift applied by us.
// The zone is the standard zone of the reference point, so the frame changes
// only when the data moves to another zone. Input in WGS 84 lon/lat goes
// straight to GeographicLib; input in any other CRS is brought to WGS 84
// lon/lat by PROJ first (geo/crs.h), and output goes back the same way into
// the output CRS. A work CRS given by the user (a projected CRS in metres)
// replaces the UTM zone, and PROJ then does the whole way.
// `Units::metres` skips the projection: input coordinates are already planar
// metres and are written back unchanged.
#pragma once

#include <array>

#include <memory>
#include <optional>
#include <string>

#include "geo/crs.h"
#include "geo/polygon.h"

namespace gf::geo {

enum class Units { lonlat, metres };

class Projection {
 public:
  // Identity frame: coordinates are metres already.
  Projection() = default;
  // UTM/UPS frame of the point (lon, lat) in degrees.
  static Projection for_lonlat(double lon, double lat);
  // Input in `source`, output in `output`; the work frame is `work` or else
  // the UTM/UPS zone of (lon, lat). Throws UsageError for a work CRS that is
  // not projected in metres.
  static Projection for_crs(const Crs& source, const Crs& output, const std::optional<Crs>& work, double lon,
                            double lat);
  // Identity frame for planar input whose CRS is known (written with the output).
  static Projection planar(const Crs& crs);

  // metres for an identity frame, lonlat for a projected one.
  Units units() const { return units_; }
  // Input coordinates -> work metres; identity for Units::metres. Throws
  // InputError("projection", ...) for a point the CRS cannot project or one
  // far outside the input CRS's area of use.
  Vec2 forward(double x, double y) const;
  // Work metres -> output coordinates; identity for Units::metres.
  Vec2 reverse(Vec2 p) const;
  // Work metres -> WGS 84 lon/lat degrees (Units::lonlat only).
  Vec2 lonlat(Vec2 p) const;
  // The 4 x 4 matrix (column-major, as 3D Tiles' "transform") taking the
  // work frame at `origin` (x east, y north, z up from the ellipsoid, metres)
  // to WGS 84 ECEF metres: the columns are the frame's east, north and up
  // steps there, so grid convergence and scale are in (Units::lonlat only).
  std::array<double, 16> local_to_ecef(Vec2 origin) const;
  // e.g. "UTM zone 33N (WGS84)", "local metres", "EPSG:2249 via UTM zone 19N (WGS84)".
  std::string describe() const;
  int zone() const { return zone_; }
  bool north() const { return north_; }
  // Whether the work frame is a --work-crs rather than a UTM/UPS zone.
  bool custom_work_crs() const { return work_ != nullptr; }
  // The EPSG code of the work frame when it is a WGS 84 UTM zone (326zz,
  // 327zz), else 0 (UPS, a --work-crs, planar metres).
  int utm_epsg() const;
  // The CRS of the output coordinates when it is not plain WGS 84 lon/lat
  // (nor unknown planar metres); writers name it in their files.
  const std::optional<Crs>& output_crs() const { return output_crs_; }
  // Whether output coordinates are angles (WGS 84 lon/lat or another geographic CRS).
  bool output_geographic() const;
  // Whether output coordinates are in the input's CRS.
  bool output_as_input() const { return output_as_input_; }

 private:
  // InputError unless (lon, lat) `ll` of input point (x, y) is in area_.
  void check_area(double x, double y, Vec2 ll) const;

  Units units_ = Units::metres;
  int zone_ = 0;
  bool north_ = true;
  std::optional<Crs> output_crs_;
  bool output_as_input_ = true;
  // Input -> WGS 84 lon/lat, or input -> work CRS when `work_` is set.
  std::shared_ptr<const CrsTransform> in_;
  // WGS 84 lon/lat -> output, or work CRS -> output when `work_` is set.
  std::shared_ptr<const CrsTransform> out_;
  // Work CRS -> WGS 84 lon/lat when the user chose the work CRS.
  std::shared_ptr<const CrsTransform> work_;
  // The input CRS's area of use widened by a margin (lon/lat degrees).
  std::optional<Box> area_;
  std::string source_name_;
};

}  // namespace gf::geo
