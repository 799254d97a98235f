// GeoJSON (RFC 7946) reading and writing.
//
// Reading is two steps so that all input files share one frame: load and
// check the structure of each file, choose the projection from their lon/lat
// bounds, then convert features to local metres (geo/projection.h).
// Supported geometries: Point, MultiPoint, LineString, MultiLineString,
// Polygon, MultiPolygon (with holes). A repeated closing vertex is dropped.
// Malformed structure throws InputError naming the file and feature.
//
// Writing rounds coordinates to a fixed number of decimals (by default the
// most common precision of the input) and prints objects with sorted keys,
// so output is byte-stable.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/polygon.h"
#include "geo/projection.h"

namespace gf::io {

using Json = nlohmann::json;

struct GeoJsonDocument {
  std::string path;
  Json root;
  // The CRS the file states (a PROJ definition: the legacy "crs" member's
  // name, or what GDAL read for other formats); empty when it states none,
  // which RFC 7946 reads as WGS 84 lon/lat.
  std::string crs;
  // Whether a missing CRS means WGS 84 lon/lat (GeoJSON), rather than one
  // not known (a Shapefile without its .prj: taken as the other inputs').
  bool unstated_is_wgs84 = true;
};

// Any JSON file (a configuration, a camera); InputError naming the path for
// an unreadable file or invalid JSON.
Json read_json_file(const std::string& path);

// Parses a file and checks it is a FeatureCollection or a Feature.
GeoJsonDocument load_geojson(const std::string& path);
// Parses text (for tests and standard input); `path` is used in messages.
GeoJsonDocument parse_geojson(const std::string& text, const std::string& path);

// Bounds of the raw coordinates, before any projection.
geo::Box coordinate_bounds(const GeoJsonDocument& doc);
// The most common number of decimals among the coordinates (0 if none).
int coordinate_decimals(const GeoJsonDocument& doc);

enum class GeometryKind { none, point, multipoint, linestring, multilinestring, polygon, multipolygon };
const char* geometry_kind_name(GeometryKind kind);

struct Feature {
  std::size_t index = 0;  // position in the file
  std::string where;      // "file: feature 12 (id 'x')" for messages
  std::string id;         // the feature's "id", else properties.id, else ""
  Json properties = Json::object();
  GeometryKind kind = GeometryKind::none;
  geo::MultiPolygon polygons;                 // polygon, multipolygon
  std::vector<geo::Vec2> points;              // point, multipoint
  std::vector<std::vector<geo::Vec2>> lines;  // linestring, multilinestring
};

// Converts every feature to local metres. Unsupported geometry types
// (GeometryCollection) and malformed coordinates throw InputError.
std::vector<Feature> read_features(const GeoJsonDocument& doc, const geo::Projection& projection);

// The CRS flags of the forestry tools (PROJ definitions; empty: not given).
struct CrsOptions {
  std::string crs;         // --crs: the inputs' CRS; a file stating another is an error
  std::string work_crs;    // --work-crs: the work frame instead of the UTM zone of the centre
  std::string output_crs;  // --output-crs: the outputs' CRS instead of the inputs'
};

// Projections for a set of documents, one each, into one work frame: the
// UTM zone of their common bounds' centre (or --work-crs), from each
// document's CRS (--crs, else the one it states, else WGS 84 lon/lat for
// GeoJSON and the other inputs' for a file of unknown CRS), with output in
// the first document's CRS (or --output-crs). Identity for every document
// when `units` is metres. Throws InputError when lon/lat data is out of
// range or a file states a CRS other than --crs.
std::vector<geo::Projection> choose_projections(const std::vector<const GeoJsonDocument*>& docs, geo::Units units,
                                                const CrsOptions& crs = {});
// The first of choose_projections, for a single document.
geo::Projection choose_projection(const std::vector<const GeoJsonDocument*>& docs, geo::Units units,
                                  const CrsOptions& crs = {});

// Decimals for output coordinates: the input's precision (never coarser than
// 1 cm in degrees or 1 mm in metres or feet) when output is in the input's
// CRS, else 8 for degrees and 4 for projected units (1 mm and 0.1 mm).
int output_decimals(const GeoJsonDocument& first, const geo::Projection& projection);

// The legacy GeoJSON "crs" member naming the projection's output CRS, which
// GDAL and QGIS read; null for WGS 84 lon/lat and unknown planar metres.
Json crs_member(const geo::Projection& projection);

// Rounds to `decimals` places (a value that prints short and exact).
double round_to(double v, int decimals);

// A GeoJSON Point/Polygon geometry object for local-metre input.
Json point_geometry(geo::Vec2 p, const geo::Projection& projection, int decimals);
Json polygon_geometry(const geo::MultiPolygon& polygons, const geo::Projection& projection, int decimals);

// Serialises a FeatureCollection: {"type", "features", "generator"} and
// "crs" when `crs` is not null; one feature per line.
std::string dump_feature_collection(const std::vector<Json>& features, const Json& generator,
                                    const Json& crs = nullptr);
// Features written as text (each what Json::dump() prints for it, e.g.
// through io/json_text.h) into one buffer, for outputs too large to hold
// as documents: the body of a FeatureCollection, features separated by
// ",\n" (a dumped feature holds no raw newline, so the split is exact).
class FeatureText {
 public:
  // The buffer to append the next feature to (the separator written).
  std::string& next() {
    if (count_++) body_ += ",\n";
    return body_;
  }
  void add(std::string_view feature) { next().append(feature); }
  std::size_t size() const { return count_; }
  const std::string& body() const { return body_; }
  void reserve(std::size_t bytes) { body_.reserve(bytes); }
  // Calls f(std::string_view) with each feature's text in order.
  template <class F>
  void for_each(F&& f) const {
    std::size_t at = 0;
    for (std::size_t k = 0; k < count_; ++k) {
      const std::size_t end = k + 1 < count_ ? body_.find(",\n", at) : body_.size();
      f(std::string_view(body_).substr(at, end - at));
      at = end + 2;
    }
  }

 private:
  std::string body_;
  std::size_t count_ = 0;
};

// The same from features already written as text.
std::string dump_feature_collection(const FeatureText& features, const Json& generator, const Json& crs = nullptr);
// The text of such a file before its first feature, and after its last
// (`any`: whether it has features), for writers that stream the features.
std::string feature_collection_head(const Json& generator, const Json& crs);
std::string feature_collection_tail(bool any);

// A file that dump_feature_collection wrote, split back into its parts
// without parsing the features (each stays the bytes it was written as).
struct FeatureCollectionText {
  std::string text;  // the whole file; `features` point into it
  Json generator;
  Json crs;  // null when the file has none
  std::vector<std::string_view> features;
};
// InputError naming `path` when the text is not laid out as
// dump_feature_collection lays it out (another writer's GeoJSON: read it
// with load_geojson instead).
FeatureCollectionText split_feature_collection(std::string text, const std::string& path);

}  // namespace gf::io
