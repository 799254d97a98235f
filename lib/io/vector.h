// Vector files in the formats GIS users hold: GeoJSON (read and written
// here, io/geojson.h), and through GDAL (adapters/gdal_vector.cpp) GeoJSON
// Text Sequences, GeoPackage, Shapefile and FlatGeobuf.
//
// Every format is read into the GeoJSON document the tools already work
// from, in the file's own coordinates and with the file's CRS recorded, and
// written from the tools' GeoJSON features, so that formats differ only
// here. GDAL sees only bytes we read ourselves (the same checks as any input:
// regular files, size cap) and writes into memory; the files then go out
// through OutputSet like every other output, all or nothing.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/output.h"
#include "io/geojson.h"

namespace gf::io {

enum class VectorFormat { geojson, geojsonseq, gpkg, shapefile, flatgeobuf };

// The names --format takes, for --help: "geojson, geojsonseq, gpkg, shapefile, flatgeobuf".
std::string vector_format_names();
// `name` (a --format value, any case; empty: by the extension of `path`:
// .gpkg, .shp, .fgb, .geojsons/.geojsonl/.geojsonseq; anything else is
// GeoJSON). UsageError for an unknown name.
VectorFormat vector_format(const std::string& path, const std::string& name);
// The same for an output, checked before any work: UsageError when
// standard output ("-") is asked for in a format other than GeoJSON.
VectorFormat output_vector_format(const std::string& path, const std::string& name);

struct VectorReadOptions {
  std::string format;  // as vector_format's `name`
  // The layer of a file with several (GeoPackage); empty: the only layer, or
  // the one named `role` when there are several.
  std::string layer;
  std::string role;  // "lots", "buildings", ... (see `layer`)
};

// Reads one layer of a vector file. InputError naming the file for a file
// that is not of its format, a missing layer, a Shapefile without its .shx
// or .dbf, an unreadable CRS.
GeoJsonDocument load_vector(const std::string& path, const VectorReadOptions& options = {});

using WarnFn = std::function<void(const std::string& where, const std::string& what)>;

// The CRS an output names, taken from the projection's output side.
struct OutputCrs {
  Json member;        // the legacy GeoJSON "crs" member; null for WGS 84 lon/lat and unknown planar metres
  bool known = true;  // false for planar metres of no known CRS
  std::string name;   // the CRS's name, for messages
  static OutputCrs of(const geo::Projection& projection);
};

// Queues the file(s) of a FeatureCollection for `path` in `format`, its
// coordinates in the projection's output CRS, which the file names: one
// file, or for a Shapefile the .shp with its .shx, .dbf, .prj and .cpg.
// GeoJSON (with the "crs" member when not WGS 84) and GeoJSON text
// sequences (RFC 8142: one feature a record, each after an RS character
// for .geojsons, newline-delimited for .geojsonl and .geojsonseq; WGS 84 or
// planar only, as RFC 8142 says) are written here, the others by GDAL.
// GDAL's warnings (e.g. Shapefile field names cut to 10 characters) go to
// `warn`. Byte-identical for the same features. UsageError for a Shapefile
// whose features mix points, lines and polygons, or whose name does not end
// in .shp.
void add_vector_output(OutputSet& outputs, const std::string& path, const std::vector<Json>& features,
                       const Json& generator, const geo::Projection& projection, VectorFormat format,
                       const WarnFn& warn);
// The same for features already written as text (io/geojson.h FeatureText),
// which must live until the set is committed (GeoJSON is streamed from it).
void add_vector_output(OutputSet& outputs, const std::string& path, const FeatureText& features, const Json& generator,
                       const OutputCrs& crs, VectorFormat format, const WarnFn& warn);

// Features made one at a time as text: produce(emit) calls emit once a
// feature, in order, with what dump() prints for it.
using FeatureProducer = std::function<void(const std::function<void(std::string_view)>& emit)>;
// The same for features too many to hold: GeoJSON and text sequences are
// streamed into the file as `produce` makes them (OutputSet::add_streamed:
// it runs at commit, so what it reads must live until then); other formats
// collect them for GDAL first. Same bytes as the other overloads.
void add_vector_output(OutputSet& outputs, const std::string& path, FeatureProducer produce, const Json& generator,
                       const OutputCrs& crs, VectorFormat format, const WarnFn& warn);

namespace detail {
// The GDAL side, for formats other than GeoJSON. `geojson` is the
// FeatureCollection's text; `crs` is false for planar data of no known CRS.
GeoJsonDocument gdal_read(const std::string& path, VectorFormat format, const VectorReadOptions& options);
std::vector<std::pair<std::string, std::string>> gdal_write(const std::string& path, const std::string& geojson,
                                                            bool crs, VectorFormat format, const WarnFn& warn);
}  // namespace detail

}  // namespace gf::io
