// Lots and buildings read from GeoJSON features (io/geojson.h).
//
// A feature with property kind = "building" is a building: a Polygon or
// MultiPolygon footprint, optional "height" (m), optional "doors" and
// "windows" as lists of positions in the file's coordinates. Any other
// polygon feature (kind absent or "lot") is a lot: "id", "zone", optional
// "strategy" (name, list of names, or list of {"strategy", "ppm"} layers),
// optional "ppm" parameter object, optional "species" list. Lot holes are
// part of the lot geometry; buildings are subtracted wherever they overlap
// a lot (a building may cross lots). A lot may give "edge_clearance" (m,
// overrides envelope.lot_edge). A LineString or MultiLineString feature with
// kind = "road" is a road: plants keep its optional "clearance" (m, default
// 3) from its centre line, in every lot it reaches.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geo/polygon.h"
#include "io/geojson.h"
#include "ppm/params.h"

namespace gf::ppm {

struct Building {
  std::string id;
  std::string where;
  geo::MultiPolygon footprint;
  std::optional<double> height;  // metres, when given
  std::vector<geo::Vec2> doors;
  std::vector<geo::Vec2> windows;
  geo::Box box;
};

// A line plants keep away from, e.g. a road centre line (metres).
struct KeepOff {
  geo::Vec2 a, b;
  double clearance = 0.0;
};

// A road (or path) centre line; plants keep `clearance` metres from it.
struct Road {
  std::vector<geo::Vec2> line;
  double clearance = 3.0;
  std::string where;  // the feature it comes from, for messages
};

// Roads are bucketed in pieces of at most 100 m; more pieces than this in
// all (a million kilometres of road) are refused by attach_roads.
inline constexpr double kMaxRoadPieces = 1.0e7;

struct Lot {
  std::string id;
  std::string where;
  std::string zone;
  geo::MultiPolygon shape;
  std::optional<std::vector<Layer>> layers;  // the lot's own strategy, if any
  ParamPatch patch;                          // the lot's own parameters
  std::vector<std::string> species;          // the lot's own species list, if any
  std::optional<double> edge_clearance;      // overrides envelope.lot_edge
  std::vector<KeepOff> keep_off;             // lines inside or along the lot to keep plants away from
  geo::Box box;
  double area = 0.0;
  geo::Vec2 centre;
};

struct Site {
  std::vector<Lot> lots;
  std::vector<Building> buildings;
  std::vector<Road> roads;
};

struct SiteOptions {
  std::string default_zone;   // zone for lots without one ("" = a missing zone is an error)
  bool skip_invalid = false;  // skip a bad lot with a warning instead of failing
  std::string id_property;    // take lot ids from this property instead of "id"
};

// Adds the features' lots and buildings to `site`. Problems throw InputError
// naming the feature; with skip_invalid, a bad lot or building is reported
// through `warn(where, what)` and skipped instead.
void add_features(Site& site, const std::vector<io::Feature>& features, const io::GeoJsonDocument& doc,
                  const geo::Projection& projection, const SiteOptions& options,
                  const std::function<void(const std::string&, const std::string&)>& warn);

// Gives every lot the road segments that come within their clearance of it.
// The work goes with the length of the roads and the number of lots, never
// with the area a long segment spans; InputError naming a road when the
// roads are longer than kMaxRoadPieces x 100 m in all or not finite.
void attach_roads(Site& site);

// Fails when two lots share an id (ids name lots in the output).
void check_unique_lot_ids(const Site& site);

}  // namespace gf::ppm
