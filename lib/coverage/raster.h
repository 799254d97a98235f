// Rasters for coverage mapping: reading RGB / RGB+NIR images with their
// georeference, and writing one-channel coverage maps.
//
// Pixel coordinates (col, row) are continuous with (0, 0) at the top-left
// corner of the top-left pixel; the centre of pixel (i, j) is (i + 0.5, j + 0.5).
// A GeoReference maps them to world coordinates (the CRS's units: metres for
// a projected CRS, degrees for a geographic one) by an affine transform, the
// same one a world file or GDAL's geotransform holds (corner-based):
//   x = origin_x + col * pixel_x + row * rotation_x
//   y = origin_y + col * rotation_y + row * pixel_y   (pixel_y < 0 for north-up)
// Without a georeference the default maps pixels to units of one pixel with
// y up (x = col, y = -row), as GIS software shows an unreferenced image.
//
// Pixels are read over OpenImageIO (adapters/oiio_raster.cpp); georeferences
// and CRSs are read, and coverage GeoTIFFs written, through GDAL
// (adapters/gdal_raster.cpp); .prj text comes from PROJ (geo/crs.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geo/polygon.h"

namespace gf::coverage {

struct GeoReference {
  bool valid = false;                         // false: no georeference known (the default transform below is pixels)
  double origin_x = 0.0, origin_y = 0.0;      // world position of the top-left corner
  double pixel_x = 1.0, pixel_y = -1.0;       // world size of one pixel step along a row / down a column
  double rotation_x = 0.0, rotation_y = 0.0;  // rotation / shear terms (0 for north-up)
  std::string crs;  // "EPSG:26911" when identified, else WKT 2 (geo::Crs::parse reads both); "" when unknown

  geo::Vec2 to_world(double col, double row) const {
    return {origin_x + col * pixel_x + row * rotation_x, origin_y + col * rotation_y + row * pixel_y};
  }
  bool rotated() const { return rotation_x != 0.0 || rotation_y != 0.0; }
  // Area of one pixel in world units squared (1 without a georeference).
  double pixel_area() const;
};

// Bounds of a usable georeference: no world coordinate or pixel size beyond
// kMaxWorldCoordinate (1e8: beyond any map in metres or degrees), pixels of
// at least kMinPixelSize units (sqrt of the pixel area).
inline constexpr double kMaxWorldCoordinate = 1.0e8;
inline constexpr double kMinPixelSize = 1.0e-9;
// "" when `g` is usable for a width x height raster (every number finite,
// within the bounds above, the pixel area not degenerate, the image's
// corners on the map), else the reason.
std::string georeference_problem(const GeoReference& g, int width = 0, int height = 0);

// A georeference that puts a w x h raster onto the box [minx, maxx] x [miny, maxy]
// (north up). Throws InputError naming "--extent" when the box is empty, not
// finite or beyond the bounds above.
GeoReference georeference_from_extent(double minx, double miny, double maxx, double maxy, int width, int height);

struct Raster {
  std::string path;
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;                 // interleaved, row by row; integer formats scaled to [0, 1]
  std::vector<std::string> channel_names;  // as the file names them ("R", "G", "B", "A", ...)
  GeoReference georef;
  // Per pixel, 1 where a band holds NaN, the no-data value of float rasters
  // (GDAL's convention for float GeoTIFFs); its values are set to 0. Empty
  // when every pixel holds data.
  std::vector<std::uint8_t> no_data;

  float at(int x, int y, int c) const { return data[(static_cast<std::size_t>(y) * width + x) * channels + c]; }
};

// Reads the first image of a file (any format OpenImageIO reads: TIFF/GeoTIFF,
// PNG, JPEG, ...). A fourth channel is returned as stored, never treated as
// alpha (no premultiplication), so NAIP's NIR band survives. The georeference
// is the file's own as GDAL reads it (raster_georeference: GeoTIFF tags and
// keys, or any other format's), else a world file beside the image
// (.pgw/.pngw, .jgw/.jpgw, .tfw/.tifw, .wld) with the CRS of the .prj beside
// it when there is one.
// Throws InputError naming the path (or the world file) for: a path that is
// not a regular file (a FIFO, /dev/zero: refused before it is opened); an
// unreadable, unknown or empty raster; more than max_pixels pixels,
// kMaxRasterBands bands or 4 x max_pixels values (pixels x bands: the
// floats are allocated before decoding; checked from the header); any
// decoder error (a strip beyond the end of the file, an unknown
// compression, a file cut short); an infinite pixel value (NaN is no data,
// see Raster::no_data), or no pixel with data at all; a georeference
// that raster_georeference refuses; a world file that georeference_problem
// refuses; a world file or .prj that is not a regular file of at most 64 kB;
// a .prj that PROJ cannot read.
inline constexpr std::uint64_t kMaxRasterPixels = 100'000'000;
inline constexpr int kMaxRasterBands = 16;
Raster read_raster(const std::string& path, std::uint64_t max_pixels = kMaxRasterPixels);

// For readers that take no no-data pixels (reference masks, training images,
// map backgrounds): throws InputError(raster.path, ...) counting them, with
// `what` saying what the raster was read as.
void refuse_no_data(const Raster& raster, const std::string& what);

// The georeference a raster file carries itself, as GDAL reads it (any GDAL
// raster format; GeoTIFF: ModelTiepoint + ModelPixelScale or
// ModelTransformation, PixelIsPoint shifted half a pixel to the corner, the
// CRS from the GeoKeys), never from files beside it (no world file, .aux.xml
// or .prj: the path is opened read-only, with no other file of its folder
// looked at). `crs` is "AUTH:code" ("EPSG:26911") when GDAL or PROJ identify
// the CRS, else its WKT 2; "" when the file names none (or a local CRS).
// A georeference of ground control points is taken when they fit an affine
// transform exactly. Not valid when the file has no georeference or GDAL
// cannot open it. Throws InputError naming the path for one that cannot be
// used: what georeference_problem refuses (a NaN, zero or huge pixel size or
// origin), or control points (a tie point with a zero ModelPixelScale) that
// give no transform; and, as read_raster, for a path that is not a regular
// file.
GeoReference raster_georeference(const std::string& path);

// The georeference from world-file text (six numbers: A D B E C F, the
// transform of pixel centres). Throws InputError naming `where` for fewer
// than six finite numbers, a zero pixel size or numbers that
// georeference_problem refuses.
GeoReference parse_world_file(const std::string& text, const std::string& where);
// World-file text for `g` (six lines, 12 significant digits).
std::string world_file_text(const GeoReference& g);
// The world file that belongs to an image path: "a/b.png" -> "a/b.pgw",
// "x.tif" -> "x.tfw", "y.jpeg" -> "y.jgw" (first and last letter of the
// extension + "w").
std::string world_file_path(const std::string& image_path);

// The .prj text (ESRI WKT 1, as GIS programs read beside a world file) of a
// CRS in any form geo::Crs::parse reads ("EPSG:2249", WKT, PROJJSON); ""
// when `crs` is empty. Throws InputError naming "CRS" when PROJ cannot read it.
std::string prj_text(const std::string& crs);
// "a/b.png" -> "a/b.prj".
std::string prj_path(const std::string& image_path);

// How coverage GeoTIFFs are written.
struct GeoTiffOptions {
  enum class Compression { deflate, packbits };
  Compression compression = Compression::deflate;
  // A Cloud-Optimized GeoTIFF (GDAL's COG driver: tiles of 512 pixels,
  // overviews by nearest neighbour when the map is larger than a tile,
  // DEFLATE only) instead of a striped GeoTIFF.
  bool cog = false;
};

// A one-band 8-bit GeoTIFF of `mask` (w*h bytes, row by row) written by GDAL:
// the geotransform when `g.valid` and the CRS when `g.crs` names one (any CRS
// PROJ reads; EPSG codes as GeoKeys), with no timestamp, so the same input
// gives the same bytes. Throws InputError naming "CRS" for a CRS PROJ cannot
// read, UsageError for a COG with PackBits, WriteError when GDAL fails.
std::string encode_geotiff(const std::vector<std::uint8_t>& mask, int width, int height, const GeoReference& g,
                           const GeoTiffOptions& options = {});

// Encodes a one-channel 8-bit mask (w*h bytes, row by row) as file bytes in
// the format the name of `path_for_format` asks for: ".tif"/".tiff" gives a
// GeoTIFF (encode_geotiff with `tiff`), ".png" or "-" (standard output) a PNG
// (its georeference goes in a world file: see world_file_text). Throws
// UsageError for any other extension or for a COG asked of a PNG, WriteError
// when encoding fails.
std::string encode_coverage(const std::vector<std::uint8_t>& mask, int width, int height, const GeoReference& g,
                            const std::string& path_for_format, const GeoTiffOptions& tiff = {});

}  // namespace gf::coverage
