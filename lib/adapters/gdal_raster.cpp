// The GDAL adapter behind coverage/raster.h's georeferences: the
// geotransform and CRS of a raster file as GDAL reads them, and coverage
// GeoTIFFs (striped or Cloud-Optimized) written by GDAL into /vsimem. Every
// GDAL call is under the one mutex of adapters/gdal_common.h; pixels stay
// with OpenImageIO (adapters/oiio_raster.cpp).
#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "adapters/gdal_common.h"
#include "core/error.h"
#include "core/output.h"
#include "coverage/raster.h"
#include "geo/crs.h"

namespace gf::coverage {

namespace {

namespace fs = std::filesystem;

// A GDAL spatial reference as "AUTH:code" when it carries its authority's
// code, else WKT 2; "" for none or a local (engineering) CRS.
std::string crs_text(OGRSpatialReferenceH srs) {
  if (!srs || OSRIsLocal(srs)) return "";
  const char* auth = OSRGetAuthorityName(srs, nullptr);
  const char* code = OSRGetAuthorityCode(srs, nullptr);
  if (auth && code && *auth && *code) return std::string(auth) + ":" + code;
  char* text = nullptr;
  const char* options[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  std::string wkt;
  if (OSRExportToWktEx(srs, &text, options) == OGRERR_NONE && text) wkt = text;
  CPLFree(text);
  return wkt;
}

// `crs` as GDAL gave it, named by its EPSG (or other authority's) code when
// PROJ identifies the WKT as one; "" when PROJ cannot read it (the CRS is then
// unknown, as for a file that names none).
std::string identified(const std::string& crs, const std::string& where) {
  if (crs.find('[') == std::string::npos) return crs;  // "EPSG:26911", or empty
  try {
    const geo::Crs parsed = geo::Crs::parse(crs, where);
    return parsed.identifier().value_or(crs);
  } catch (const InputError&) {
    return "";
  }
}

// What the georeference of a file of GDAL driver `driver` came from, for messages.
std::string source_of(const std::string& driver) {
  if (driver == "GTiff" || driver == "COG")
    return "GeoTIFF georeference (ModelPixelScale / ModelTiepoint or ModelTransformation)";
  return "georeference (GDAL " + driver + ")";
}

}  // namespace

GeoReference raster_georeference(const std::string& path) {
  check_input_file(path);
  // A relative path that looks like one of GDAL's connection strings
  // ("GTIFF_DIR:1:x.tif") is still the file of that name.
  const std::string open_path = fs::path(path).is_absolute() ? path : "./" + path;
  const std::string name = fs::path(path).filename().string();
  double gt[6] = {0, 1, 0, 0, 0, 1};
  bool have_transform = false;
  int width = 0, height = 0, control_points = 0;
  std::string driver, crs;
  {
    std::lock_guard lock(gdal::mutex());
    gdal::init();
    gdal::Capture capture;
    const gdal::TiffHandlers tiff_handlers;
    // Only the file itself: the folder is not listed, so no world file,
    // .aux.xml, .prj or .ovr beside it is read (those are read_raster's).
    const char* siblings[] = {name.c_str(), nullptr};
    const char* options[] = {"GEOREF_SOURCES=INTERNAL", nullptr};
    GDALDatasetH ds = GDALOpenEx(open_path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, options, siblings);
    if (!ds) return {};
    gdal::DatasetCloser closer{ds};
    GDALDriverH d = GDALGetDatasetDriver(ds);
    driver = d ? GDALGetDriverShortName(d) : "unknown";
    width = GDALGetRasterXSize(ds);
    height = GDALGetRasterYSize(ds);
    if (GDALGetGeoTransform(ds, gt) == CE_None) {
      have_transform = true;
      crs = crs_text(GDALGetSpatialRef(ds));
    } else if ((control_points = GDALGetGCPCount(ds)) > 0) {
      // Control points that fit an affine transform within a quarter pixel.
      have_transform = GDALGCPsToGeoTransform(control_points, GDALGetGCPs(ds), gt, FALSE) != 0;
      crs = crs_text(GDALGetGCPSpatialRef(ds));
    } else {
      crs = crs_text(GDALGetSpatialRef(ds));
    }
  }
  GeoReference g;
  g.crs = identified(crs, path);
  if (!have_transform && control_points > 0) {
    const std::string n = std::to_string(control_points);
    if (driver == "GTiff" || driver == "COG")
      throw InputError(path,
                       "GeoTIFF ModelTiepoint without a usable ModelPixelScale: the pixel size is zero or "
                       "missing, and the " +
                           n + " tie point(s) give no affine transform");
    throw InputError(path, source_of(driver) + ": the " + n +
                               " ground control point(s) give no affine transform (warp the image first, e.g. "
                               "with gdalwarp)");
  }
  if (!have_transform) return g;  // not valid; the CRS alone is kept for a world file
  g.origin_x = gt[0];
  g.pixel_x = gt[1];
  g.rotation_x = gt[2];
  g.origin_y = gt[3];
  g.rotation_y = gt[4];
  g.pixel_y = gt[5];
  if (const std::string problem = georeference_problem(g, width, height); !problem.empty())
    throw InputError(path, source_of(driver) + ": " + problem);
  g.valid = true;
  return g;
}

std::string encode_geotiff(const std::vector<std::uint8_t>& mask, int width, int height, const GeoReference& g,
                           const GeoTiffOptions& options) {
  if (mask.size() != static_cast<std::size_t>(width) * height) throw std::logic_error("encode_geotiff: mask size");
  const bool packbits = options.compression == GeoTiffOptions::Compression::packbits;
  if (options.cog && packbits)
    throw UsageError("--cog", "a Cloud-Optimized GeoTIFF is written with DEFLATE, not PackBits");
  // PROJ reads the CRS (any form geo::Crs::parse takes) and hands GDAL its
  // WKT 2, which keeps the EPSG code where there is one.
  const std::string wkt = g.valid && !g.crs.empty() ? geo::Crs::parse(g.crs, "CRS").wkt() : std::string();

  std::lock_guard lock(gdal::mutex());
  gdal::init();
  gdal::Capture capture;
  const gdal::TiffHandlers tiff_handlers;
  gdal::MemDir dir;
  GDALDriverH mem = GDALGetDriverByName("MEM");
  GDALDriverH out_driver = GDALGetDriverByName(options.cog ? "COG" : "GTiff");
  if (!mem || !out_driver)
    throw WriteError("", std::string("GDAL has no ") + (options.cog ? "COG" : "GTiff") + " driver");
  GDALDatasetH src = GDALCreate(mem, "", width, height, 1, GDT_Byte, nullptr);
  if (!src) throw WriteError("", "GeoTIFF encoding failed: " + capture.why("GDAL cannot hold the map in memory"));
  gdal::DatasetCloser src_closer{src};
  if (GDALRasterIO(GDALGetRasterBand(src, 1), GF_Write, 0, 0, width, height, const_cast<std::uint8_t*>(mask.data()),
                   width, height, GDT_Byte, 0, 0) != CE_None)
    throw WriteError("", "GeoTIFF encoding failed: " + capture.why("GDAL cannot take the pixels"));
  if (g.valid) {
    double gt[6] = {g.origin_x, g.pixel_x, g.rotation_x, g.origin_y, g.rotation_y, g.pixel_y};
    GDALSetGeoTransform(src, gt);
    if (!wkt.empty()) {
      OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
      OSRSetAxisMappingStrategy(srs, OAMS_TRADITIONAL_GIS_ORDER);
      const bool ok = OSRSetFromUserInput(srs, wkt.c_str()) == OGRERR_NONE && GDALSetSpatialRef(src, srs) == CE_None;
      OSRRelease(srs);
      if (!ok) throw WriteError("", "GeoTIFF encoding failed: GDAL cannot take the CRS " + g.crs);
    }
  }
  CPLStringList create;
  create.AddNameValue("COMPRESS", packbits ? "PACKBITS" : "DEFLATE");
  if (options.cog) create.AddNameValue("OVERVIEW_RESAMPLING", "NEAREST");  // 0 / 255 stay 0 / 255
  const std::string name = "coverage.tif";
  GDALDatasetH dst =
      GDALCreateCopy(out_driver, (dir.path() + "/" + name).c_str(), src, FALSE, create.List(), nullptr, nullptr);
  if (!dst) throw WriteError("", "GeoTIFF encoding failed: " + capture.why("GDAL wrote no file"));
  GDALClose(dst);
  if (!capture.messages.failure.empty()) throw WriteError("", "GeoTIFF encoding failed: " + capture.messages.failure);
  std::string bytes;
  if (!dir.get(name, bytes)) throw WriteError("", "GeoTIFF encoding failed: GDAL wrote no file");
  return bytes;
}

}  // namespace gf::coverage
