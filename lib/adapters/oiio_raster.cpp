// Raster reading and PNG coverage writing over OpenImageIO; the contract is
// in coverage/raster.h. The georeference of the file itself and coverage
// GeoTIFFs go through GDAL (adapters/gdal_raster.cpp); world files and the
// .prj beside them are read here.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include <sys/stat.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "core/error.h"
#include "core/output.h"
#include "coverage/raster.h"
#include "geo/crs.h"

namespace gf::coverage {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string extension_of(const std::string& path) { return lower(std::filesystem::path(path).extension().string()); }

constexpr std::uint64_t kMaxWorldFileBytes = 64 * 1024;

// The text of a world file or .prj where one lies at `path`; one that is a
// folder, a FIFO, a device or over 64 kB is an InputError (never read).
std::optional<std::string> sidecar_text_at(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return std::nullopt;
  return read_file(path, kMaxWorldFileBytes);
}

std::vector<std::string> world_file_candidates(const std::string& image_path) {
  const std::filesystem::path p(image_path);
  const std::string ext = p.extension().string();  // ".png"
  std::vector<std::string> names;
  if (ext.size() >= 3) {
    const std::string short_ext = {ext[0], ext[1], ext.back(), 'w'};  // ".pgw"
    for (const std::string& e : {short_ext, ext + "w"}) {
      names.push_back(std::filesystem::path(p).replace_extension(lower(e)).string());
      std::string upper = e;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      names.push_back(std::filesystem::path(p).replace_extension(upper).string());
    }
  }
  names.push_back(std::filesystem::path(p).replace_extension(".wld").string());
  return names;
}

// The CRS of the .prj (or .PRJ) beside an image, as PROJ reads its WKT:
// "EPSG:n" when PROJ identifies it, else WKT 2; nullopt when there is none.
std::optional<std::string> prj_crs(const std::string& image_path) {
  for (const char* ext : {".prj", ".PRJ"}) {
    const std::string prj = std::filesystem::path(image_path).replace_extension(ext).string();
    const std::optional<std::string> text = sidecar_text_at(prj);
    if (!text) continue;
    const geo::Crs crs = geo::Crs::parse(*text, prj);
    return crs.identifier().value_or(crs.wkt());
  }
  return std::nullopt;
}

std::string encode_png(const std::vector<std::uint8_t>& mask, int width, int height) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("png");
  if (!out || !out->supports("ioproxy")) throw WriteError("", "OpenImageIO cannot write PNG to memory");
  OIIO::ImageSpec spec(width, height, 1, OIIO::TypeDesc::UINT8);
  spec.channelnames = {"Y"};
  spec.attribute("png:compressionLevel", 6);
  if (!out->set_ioproxy(&proxy) || !out->open("coverage.png", spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, mask.data()) || !out->close())
    throw WriteError("", "PNG encoding failed: " + out->geterror());
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

void refuse_no_data(const Raster& r, const std::string& what) {
  if (r.no_data.empty()) return;
  std::size_t n = 0;
  for (const std::uint8_t v : r.no_data) n += v;
  throw InputError(r.path,
                   "has " + std::to_string(n) + " no-data (NaN) pixels; " + what + " must hold data everywhere");
}

double GeoReference::pixel_area() const { return std::fabs(pixel_x * pixel_y - rotation_x * rotation_y); }

std::string georeference_problem(const GeoReference& g, int width, int height) {
  char buf[200];
  for (double v : {g.origin_x, g.origin_y, g.pixel_x, g.pixel_y, g.rotation_x, g.rotation_y})
    if (!std::isfinite(v)) return "a value is not a finite number";
  for (double v : {g.origin_x, g.origin_y, g.pixel_x, g.pixel_y, g.rotation_x, g.rotation_y})
    if (std::fabs(v) > kMaxWorldCoordinate) {
      std::snprintf(buf, sizeof buf, "%g is beyond any map (world coordinates and pixel sizes up to %g)", v,
                    kMaxWorldCoordinate);
      return buf;
    }
  const double step = std::sqrt(g.pixel_area());
  if (!(step >= kMinPixelSize)) {
    std::snprintf(buf, sizeof buf, "the pixel size is zero or degenerate (%g; at least %g)", step, kMinPixelSize);
    return buf;
  }
  for (const geo::Vec2 c : {g.to_world(width, 0), g.to_world(0, height), g.to_world(width, height)})
    if (!(std::fabs(c.x) <= kMaxWorldCoordinate && std::fabs(c.y) <= kMaxWorldCoordinate)) {
      std::snprintf(buf, sizeof buf, "the image's corner (%g, %g) is beyond any map (world coordinates up to %g)", c.x,
                    c.y, kMaxWorldCoordinate);
      return buf;
    }
  return {};
}

GeoReference georeference_from_extent(double minx, double miny, double maxx, double maxy, int width, int height) {
  if (!(std::isfinite(minx) && std::isfinite(miny) && std::isfinite(maxx) && std::isfinite(maxy)) || !(maxx > minx) ||
      !(maxy > miny))
    throw InputError("--extent", "the extent must be minx,miny,maxx,maxy with minx < maxx and miny < maxy");
  if (width <= 0 || height <= 0) throw InputError("--extent", "the image is empty");
  GeoReference g;
  g.valid = true;
  g.origin_x = minx;
  g.origin_y = maxy;
  g.pixel_x = (maxx - minx) / width;
  g.pixel_y = -(maxy - miny) / height;
  for (double v : {minx, miny, maxx, maxy})
    if (std::fabs(v) > kMaxWorldCoordinate) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%g is beyond any map (world coordinates up to %g)", v, kMaxWorldCoordinate);
      throw InputError("--extent", buf);
    }
  if (const std::string problem = georeference_problem(g, width, height); !problem.empty())
    throw InputError("--extent", problem);
  return g;
}

GeoReference parse_world_file(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  std::array<double, 6> v{};
  for (double& x : v)
    if (!(in >> x) || !std::isfinite(x)) throw InputError(where, "a world file needs six finite numbers (A D B E C F)");
  GeoReference g;
  g.pixel_x = v[0];
  g.rotation_y = v[1];
  g.rotation_x = v[2];
  g.pixel_y = v[3];
  // C, F are the centre of the top-left pixel.
  g.origin_x = v[4] - 0.5 * (v[0] + v[2]);
  g.origin_y = v[5] - 0.5 * (v[1] + v[3]);
  if (g.pixel_area() == 0.0) throw InputError(where, "the world file's pixel size is zero");
  if (const std::string problem = georeference_problem(g); !problem.empty())
    throw InputError(where, "world file: " + problem);
  g.valid = true;
  return g;
}

std::string world_file_text(const GeoReference& g) {
  const double c = g.origin_x + 0.5 * (g.pixel_x + g.rotation_x);
  const double f = g.origin_y + 0.5 * (g.rotation_y + g.pixel_y);
  std::string out;
  char line[64];
  for (double v : {g.pixel_x, g.rotation_y, g.rotation_x, g.pixel_y, c, f}) {
    std::snprintf(line, sizeof line, "%.12g\n", v == 0.0 ? 0.0 : v);
    out += line;
  }
  return out;
}

std::string world_file_path(const std::string& image_path) {
  const std::filesystem::path p(image_path);
  const std::string ext = lower(p.extension().string());
  const std::string w = ext.size() >= 3 ? std::string{ext[0], ext[1], ext.back(), 'w'} : std::string(".wld");
  return std::filesystem::path(p).replace_extension(w).string();
}

Raster read_raster(const std::string& path, std::uint64_t max_pixels) {
  // OpenImageIO opens the file itself: a FIFO or a device must not reach it.
  check_input_file(path);
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep a 4th band as stored (NAIP NIR is not alpha)
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    std::string why = OIIO::geterror();
    throw InputError(path, "cannot read the image" + (why.empty() ? std::string() : ": " + why));
  }
  const OIIO::ImageSpec& spec = in->spec();
  Raster r;
  r.path = path;
  r.width = spec.width;
  r.height = spec.height;
  r.channels = spec.nchannels;
  if (r.width <= 0 || r.height <= 0 || r.channels <= 0) throw InputError(path, "the image is empty");
  if (r.channels > kMaxRasterBands)
    throw InputError(
        path, "the image has " + std::to_string(r.channels) + " bands, more than " + std::to_string(kMaxRasterBands));
  const std::uint64_t pixels = static_cast<std::uint64_t>(r.width) * static_cast<std::uint64_t>(r.height);
  if (pixels > max_pixels)
    throw InputError(path, "the image is " + std::to_string(r.width) + " x " + std::to_string(r.height) + " = " +
                               std::to_string(pixels) + " pixels, more than the limit of " +
                               std::to_string(max_pixels) + " (--max-pixels)");
  // Values, too: the decoded image is held as floats, four bytes a value,
  // allocated before decoding (8 bands of 10^8 pixels would be 3.2 GB).
  if (pixels * static_cast<std::uint64_t>(r.channels) > 4 * max_pixels)
    throw InputError(path, "the image is " + std::to_string(r.width) + " x " + std::to_string(r.height) + " x " +
                               std::to_string(r.channels) +
                               " bands = " + std::to_string(pixels * static_cast<std::uint64_t>(r.channels)) +
                               " values, more than 4 x the limit of " + std::to_string(max_pixels) +
                               " pixels (--max-pixels)");
  if (spec.depth > 1 || spec.full_depth > 1) throw InputError(path, "volume images are not supported");
  r.channel_names = spec.channelnames;
  r.data.resize(static_cast<std::size_t>(pixels) * static_cast<std::size_t>(r.channels));
  // A decoder error (a strip beyond the end of the file, an unknown
  // compression, a file cut short) must not pass as an image of zeros.
  const bool read = in->read_image(0, 0, 0, r.channels, OIIO::TypeDesc::FLOAT, r.data.data());
  const std::string error = in->has_error() ? in->geterror() : std::string();
  if (!read || !error.empty())
    throw InputError(path, "cannot decode the image" + (error.empty() ? std::string() : ": " + error));
  in->close();
  // NaN is no data (float GeoTIFFs); infinities are damage.
  std::size_t missing = 0;
  for (std::size_t i = 0; i < r.data.size(); ++i) {
    const float v = r.data[i];
    if (std::isnan(v)) {
      if (r.no_data.empty()) r.no_data.assign(static_cast<std::size_t>(pixels), 0);
      const std::size_t p = i / static_cast<std::size_t>(r.channels);
      missing += r.no_data[p] ? 0 : 1;
      r.no_data[p] = 1;
      r.data[i] = 0.0f;
    } else if (!std::isfinite(v)) {
      throw InputError(path, "the image holds an infinite pixel value");
    }
  }
  if (missing > 0 && missing == static_cast<std::size_t>(pixels))
    throw InputError(path, "holds no data: every pixel is NaN (no data)");
  // A band that is NaN where the others are not: the whole pixel is no data.
  if (!r.no_data.empty())
    for (std::size_t p = 0; p < r.no_data.size(); ++p)
      if (r.no_data[p])
        for (int c = 0; c < r.channels; ++c)
          r.data[p * static_cast<std::size_t>(r.channels) + static_cast<std::size_t>(c)] = 0.0f;
  // The file's own georeference (GeoTIFF tags, or any format GDAL reads),
  // else a world file, with the CRS of the .prj beside it or of the file.
  const GeoReference own = raster_georeference(path);
  if (own.valid) {
    r.georef = own;
    return r;
  }
  for (const std::string& w : world_file_candidates(path)) {
    if (auto text = sidecar_text_at(w)) {
      r.georef = parse_world_file(*text, w);
      if (const std::string problem = georeference_problem(r.georef, r.width, r.height); !problem.empty())
        throw InputError(w, "world file: " + problem);
      r.georef.crs = prj_crs(path).value_or(own.crs);
      break;
    }
  }
  return r;
}

std::string encode_coverage(const std::vector<std::uint8_t>& mask, int width, int height, const GeoReference& g,
                            const std::string& path_for_format, const GeoTiffOptions& tiff) {
  if (mask.size() != static_cast<std::size_t>(width) * height) throw std::logic_error("encode_coverage: mask size");
  const std::string ext = extension_of(path_for_format);
  if (ext == ".tif" || ext == ".tiff") return encode_geotiff(mask, width, height, g, tiff);
  if (tiff.cog) throw UsageError(path_for_format, "a Cloud-Optimized GeoTIFF (--cog) must be written to .tif or .tiff");
  if (ext == ".png" || path_for_format == "-") return encode_png(mask, width, height);
  throw UsageError(path_for_format, "coverage output must be .png, .tif or .tiff");
}

}  // namespace gf::coverage
