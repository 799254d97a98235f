#include "io/vector.h"

#include <algorithm>
#include <cctype>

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

void add_vector_output(OutputSet& outputs, const std::string& path, const std::string& text, VectorFormat format,
                       const WarnFn& warn) {
  if (format == VectorFormat::geojson) {
    outputs.add(path, text);
    return;
  }
  if (path == "-") throw UsageError(path, "standard output takes GeoJSON only; name a file for other formats");
  for (auto& [name, bytes] : detail::gdal_write(path, text, format, warn)) outputs.add(name, std::move(bytes));
}

}  // namespace gf::io
