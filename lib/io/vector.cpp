#include "io/vector.h"

#include <algorithm>
#include <cctype>
#include <memory>

#include "core/error.h"

namespace gf::io {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string vector_format_names() { return "geojson, geojsonseq, gpkg, shapefile, flatgeobuf"; }

VectorFormat vector_format(const std::string& path, const std::string& name) {
  if (!name.empty()) {
    const std::string n = lower(name);
    if (n == "geojson") return VectorFormat::geojson;
    if (n == "geojsonseq") return VectorFormat::geojsonseq;
    if (n == "gpkg" || n == "geopackage") return VectorFormat::gpkg;
    if (n == "shapefile" || n == "shp" || n == "esri shapefile") return VectorFormat::shapefile;
    if (n == "flatgeobuf" || n == "fgb") return VectorFormat::flatgeobuf;
    throw UsageError("--format", "unknown vector format '" + name + "' (" + vector_format_names() + ")");
  }
  const std::string p = lower(path);
  if (ends_with(p, ".gpkg")) return VectorFormat::gpkg;
  if (ends_with(p, ".shp")) return VectorFormat::shapefile;
  if (ends_with(p, ".fgb")) return VectorFormat::flatgeobuf;
  if (ends_with(p, ".geojsons") || ends_with(p, ".geojsonl") || ends_with(p, ".geojsonseq"))
    return VectorFormat::geojsonseq;
  return VectorFormat::geojson;
}

VectorFormat output_vector_format(const std::string& path, const std::string& name) {
  const VectorFormat format = vector_format(path, name);
  if (path == "-" && format != VectorFormat::geojson)
    throw UsageError(path, "standard output takes GeoJSON only; name a file for other formats");
  if (format == VectorFormat::shapefile && !ends_with(lower(path), ".shp"))
    throw UsageError(path, "a Shapefile's name ends in .shp");
  return format;
}

GeoJsonDocument load_vector(const std::string& path, const VectorReadOptions& options) {
  const VectorFormat format = vector_format(path, options.format);
  if (format == VectorFormat::geojson) {
    if (!options.layer.empty())
      throw UsageError("--layer", "a GeoJSON file has one layer; --layer is for GeoPackage files");
    return load_geojson(path);
  }
  return detail::gdal_read(path, format, options);
}

namespace {

// The families a Shapefile keeps apart: 1 points, 2 lines, 3 polygons.
int geometry_family(const Json& feature) {
  if (!feature.contains("geometry") || !feature["geometry"].is_object()) return 0;
  const std::string t = feature["geometry"].value("type", "");
  if (t == "Point" || t == "MultiPoint") return 1;
  if (t == "LineString" || t == "MultiLineString") return 2;
  if (t == "Polygon" || t == "MultiPolygon") return 3;
  return 0;
}

}  // namespace

OutputCrs OutputCrs::of(const geo::Projection& projection) {
  OutputCrs crs;
  crs.member = crs_member(projection);
  crs.known = projection.units() == geo::Units::lonlat || projection.output_crs().has_value();
  if (projection.output_crs()) crs.name = projection.output_crs()->name();
  return crs;
}

namespace {

// RFC 8142 starts each record with RS (0x1E); .geojsonl and .geojsonseq are
// the newline-delimited kind without it, as GDAL does.
bool record_separator(const std::string& path) { return ends_with(lower(path), ".geojsons"); }

// The formats GDAL writes, from the whole FeatureCollection's text.
void add_gdal_output(OutputSet& outputs, const std::string& path, const FeatureText& features, const Json& generator,
                     const OutputCrs& crs, VectorFormat format, const WarnFn& warn) {
  if (path == "-") throw UsageError(path, "standard output takes GeoJSON only; name a file for other formats");
  if (format == VectorFormat::shapefile) {
    if (!ends_with(lower(path), ".shp")) throw UsageError(path, "a Shapefile's name ends in .shp");
    int family = 0;
    features.for_each([&](std::string_view text) {
      const int k = geometry_family(Json::parse(text));
      if (k && family && k != family)
        throw UsageError(path,
                         "a Shapefile holds one kind of geometry, and this output mixes points, lines or "
                         "polygons (lots, buildings and roads): write it as a GeoPackage");
      if (k) family = k;
    });
  }
  for (auto& [name, bytes] :
       detail::gdal_write(path, dump_feature_collection(features, generator, crs.member), crs.known, format, warn))
    outputs.add(name, std::move(bytes));
}

}  // namespace

void add_vector_output(OutputSet& outputs, const std::string& path, const std::vector<Json>& features,
                       const Json& generator, const geo::Projection& projection, VectorFormat format,
                       const WarnFn& warn) {
  auto text = std::make_shared<FeatureText>();
  for (const Json& f : features) text->add(f.dump());
  add_vector_output(
      outputs, path, [text](const auto& emit) { text->for_each(emit); }, generator, OutputCrs::of(projection), format,
      warn);
}

void add_vector_output(OutputSet& outputs, const std::string& path, const FeatureText& features, const Json& generator,
                       const OutputCrs& crs, VectorFormat format, const WarnFn& warn) {
  if (format != VectorFormat::geojson && format != VectorFormat::geojsonseq)
    return add_gdal_output(outputs, path, features, generator, crs, format, warn);
  add_vector_output(
      outputs, path, [&features](const auto& emit) { features.for_each(emit); }, generator, crs, format, warn);
}

void add_vector_output(OutputSet& outputs, const std::string& path, FeatureProducer produce, const Json& generator,
                       const OutputCrs& crs, VectorFormat format, const WarnFn& warn) {
  // Streamed in pieces of about a megabyte.
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  if (format == VectorFormat::geojson) {
    outputs.add_streamed(path, [head = feature_collection_head(generator, crs.member),
                                produce = std::move(produce)](const OutputSet::Write& write) {
      std::string piece = head;
      bool any = false;
      produce([&](std::string_view f) {
        if (any) piece += ",\n";
        any = true;
        piece += f;
        if (piece.size() >= kPiece) {
          write(piece);
          piece.clear();
        }
      });
      piece += feature_collection_tail(any);
      write(piece);
    });
    return;
  }
  if (format == VectorFormat::geojsonseq) {
    if (!crs.member.is_null())
      throw UsageError(path, "GeoJSON text sequences are WGS 84 lon/lat (RFC 8142): write " + crs.name +
                                 " to another format, or add --output-crs EPSG:4326");
    outputs.add_streamed(path,
                         [rs = record_separator(path), produce = std::move(produce)](const OutputSet::Write& write) {
                           std::string piece;
                           produce([&](std::string_view f) {
                             if (rs) piece += '\x1e';
                             piece += f;
                             piece += '\n';
                             if (piece.size() >= kPiece) {
                               write(piece);
                               piece.clear();
                             }
                           });
                           write(piece);
                         });
    return;
  }
  FeatureText text;
  produce([&](std::string_view f) { text.add(f); });
  add_gdal_output(outputs, path, text, generator, crs, format, warn);
}

}  // namespace gf::io
