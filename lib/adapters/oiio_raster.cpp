// Raster reading and coverage writing over OpenImageIO; the contract is in
// coverage/raster.h. OIIO 2.4 (Debian 12) neither reads nor writes GeoTIFF
// tags, so this file reads them from the TIFF directory itself and writes
// coverage GeoTIFFs directly (baseline TIFF 6.0, PackBits, one strip).
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <sys/stat.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "core/error.h"
#include "core/output.h"
#include "coverage/raster.h"
#include "geo/projection.h"

namespace gf::coverage {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string extension_of(const std::string& path) { return lower(std::filesystem::path(path).extension().string()); }

// ---- GeoTIFF tags (GeoTIFF 1.1, OGC 19-008r4) -------------------------------

constexpr std::uint16_t kModelPixelScale = 33550, kModelTiepoint = 33922, kModelTransformation = 34264,
                        kGeoKeyDirectory = 34735;
constexpr std::uint16_t kModelTypeKey = 1024, kRasterTypeKey = 1025, kGeographicTypeKey = 2048,
                        kProjectedCsTypeKey = 3072;
constexpr std::uint16_t kUserDefined = 32767;
constexpr std::uint16_t kPixelIsPoint = 2;
constexpr std::uint64_t kMaxWorldFileBytes = 64 * 1024;

struct TiffTags {
  std::map<std::uint16_t, std::vector<double>> values;  // numeric tags of interest, as doubles
};

// Reads the numeric tags listed in `wanted` from the first directory of a
// classic or BigTIFF file. nullopt when the file is not a TIFF or is cut short.
std::optional<TiffTags> read_tiff_tags(const std::string& path, const std::vector<std::uint16_t>& wanted) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  unsigned char head[16] = {};
  if (!in.read(reinterpret_cast<char*>(head), 8)) return std::nullopt;
  const bool little = head[0] == 'I' && head[1] == 'I';
  if (!little && !(head[0] == 'M' && head[1] == 'M')) return std::nullopt;
  auto uint = [&](const unsigned char* p, int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[little ? i : n - 1 - i]) << (8 * i);
    return v;
  };
  const std::uint64_t magic = uint(head + 2, 2);
  const bool big = magic == 43;
  if (magic != 42 && !big) return std::nullopt;
  std::uint64_t ifd = 0;
  if (big) {
    if (!in.read(reinterpret_cast<char*>(head + 8), 8)) return std::nullopt;
    ifd = uint(head + 8, 8);
  } else {
    ifd = uint(head + 4, 4);
  }
  const int count_size = big ? 8 : 2, entry_size = big ? 20 : 12, inline_size = big ? 8 : 4;
  unsigned char buf[8];
  in.seekg(static_cast<std::streamoff>(ifd));
  if (!in.read(reinterpret_cast<char*>(buf), count_size)) return std::nullopt;
  const std::uint64_t entries = uint(buf, count_size);
  if (entries > 4096) return std::nullopt;
  std::vector<unsigned char> dir(entries * entry_size);
  if (!in.read(reinterpret_cast<char*>(dir.data()), static_cast<std::streamsize>(dir.size()))) return std::nullopt;
  TiffTags tags;
  for (std::uint64_t e = 0; e < entries; ++e) {
    const unsigned char* p = dir.data() + e * entry_size;
    const auto tag = static_cast<std::uint16_t>(uint(p, 2));
    if (std::find(wanted.begin(), wanted.end(), tag) == wanted.end()) continue;
    const std::uint64_t type = uint(p + 2, 2);
    const std::uint64_t count = big ? uint(p + 4, 8) : uint(p + 4, 4);
    const int size = type == 3 ? 2 : type == 4 ? 4 : type == 12 ? 8 : type == 16 ? 8 : 0;  // SHORT LONG DOUBLE LONG8
    if (size == 0 || count == 0 || count > 65536) continue;
    std::vector<unsigned char> raw(count * size);
    const unsigned char* value_field = p + (big ? 12 : 8);
    if (raw.size() <= static_cast<std::size_t>(inline_size)) {
      std::memcpy(raw.data(), value_field, raw.size());
    } else {
      in.seekg(static_cast<std::streamoff>(uint(value_field, inline_size)));
      if (!in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()))) return std::nullopt;
    }
    std::vector<double> v(count);
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint64_t bits = uint(raw.data() + i * size, size);
      if (type == 12) {
        double d;
        std::memcpy(&d, &bits, sizeof d);
        v[i] = d;
      } else {
        v[i] = static_cast<double>(bits);
      }
    }
    tags.values[tag] = std::move(v);
  }
  return tags;
}

GeoReference georeference_from_tiff(const std::string& path, int width, int height) {
  GeoReference g;
  const auto tags =
      read_tiff_tags(path, {kModelPixelScale, kModelTiepoint, kModelTransformation, kGeoKeyDirectory});
  if (!tags) return g;
  const auto& v = tags->values;
  std::map<std::uint16_t, std::uint16_t> keys;  // short-valued geokeys stored inline
  if (auto it = v.find(kGeoKeyDirectory); it != v.end() && it->second.size() >= 4) {
    const auto& d = it->second;
    const std::size_t n = static_cast<std::size_t>(d[3]);
    for (std::size_t k = 0; k < n && 4 * (k + 2) <= d.size(); ++k)
      if (d[4 * (k + 1) + 1] == 0) keys[static_cast<std::uint16_t>(d[4 * (k + 1)])] = static_cast<std::uint16_t>(d[4 * (k + 1) + 3]);
  }
  auto tie = v.find(kModelTiepoint);
  auto scale = v.find(kModelPixelScale);
  auto matrix = v.find(kModelTransformation);
  std::string tag;  // the tags the transform came from, for messages
  if (matrix != v.end() && matrix->second.size() >= 16) {
    const auto& m = matrix->second;
    g.pixel_x = m[0];
    g.rotation_x = m[1];
    g.origin_x = m[3];
    g.rotation_y = m[4];
    g.pixel_y = m[5];
    g.origin_y = m[7];
    g.valid = true;
    tag = "GeoTIFF ModelTransformation";
  } else if (tie != v.end() && tie->second.size() >= 6 && scale != v.end() && scale->second.size() >= 2) {
    const auto& t = tie->second;
    const auto& s = scale->second;
    for (double x : {s[0], s[1], t[0], t[1], t[3], t[4]})
      if (!std::isfinite(x))
        throw InputError(path, "GeoTIFF ModelPixelScale / ModelTiepoint: a value is not a finite number");
    g.pixel_x = s[0];
    g.pixel_y = -s[1];
    g.origin_x = t[3] - t[0] * s[0];
    g.origin_y = t[4] + t[1] * s[1];
    g.valid = true;
    tag = "GeoTIFF ModelPixelScale / ModelTiepoint";
  } else if (matrix != v.end() || (scale != v.end() && tie != v.end())) {
    throw InputError(path, "GeoTIFF georeference tags are too short");
  }
  if (!g.valid) return GeoReference{};
  if (const std::string problem = georeference_problem(g, width, height); !problem.empty())
    throw InputError(path, tag + ": " + problem);
  if (auto it = keys.find(kRasterTypeKey); it != keys.end() && it->second == kPixelIsPoint) {
    // The transform maps pixel centres: move the origin to the corner.
    g.origin_x -= 0.5 * (g.pixel_x + g.rotation_x);
    g.origin_y -= 0.5 * (g.rotation_y + g.pixel_y);
  }
  for (std::uint16_t key : {kProjectedCsTypeKey, kGeographicTypeKey}) {
    auto it = keys.find(key);
    if (it != keys.end() && it->second != 0 && it->second != kUserDefined) {
      g.crs = "EPSG:" + std::to_string(it->second);
      break;
    }
  }
  return g;
}

// A world file's text where one lies at `path`; a world file that is a
// folder, a FIFO, a device or over 64 kB is an InputError (never read).
std::optional<std::string> world_file_text_at(const std::string& path) {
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

// ---- TIFF writing ------------------------------------------------------------

// PackBits (TIFF 6.0 section 9), one row at a time.
void packbits_row(const std::uint8_t* row, int n, std::string& out) {
  int i = 0;
  while (i < n) {
    int run = 1;
    while (i + run < n && run < 128 && row[i + run] == row[i]) ++run;
    if (run >= 2) {
      out.push_back(static_cast<char>(1 - run));
      out.push_back(static_cast<char>(row[i]));
      i += run;
      continue;
    }
    int lit = 1;  // literal bytes until a run of 2 starts
    while (i + lit < n && lit < 128 && !(i + lit + 1 < n && row[i + lit] == row[i + lit + 1])) ++lit;
    out.push_back(static_cast<char>(lit - 1));
    out.append(reinterpret_cast<const char*>(row + i), lit);
    i += lit;
  }
}

class TiffWriter {
 public:
  void entry(std::uint16_t tag, std::uint16_t type, std::vector<double> values) { entries_[tag] = {type, std::move(values)}; }

  std::string write(const std::string& strip) {
    // Layout: header, directory, out-of-line values, strip.
    const std::size_t n = entries_.size() + 2;  // + StripOffsets, StripByteCounts
    entries_[273] = {4, {0}};
    entries_[279] = {4, {static_cast<double>(strip.size())}};
    std::string extra;
    const std::size_t dir_start = 8, extra_start = dir_start + 2 + n * 12 + 4;
    std::string dir;
    put(dir, n, 2);
    std::size_t strip_field = 0;
    for (auto& [tag, e] : entries_) {
      const int size = e.type == 3 ? 2 : e.type == 4 ? 4 : 8;
      put(dir, tag, 2);
      put(dir, e.type, 2);
      put(dir, e.values.size(), 4);
      std::string data;
      for (double v : e.values) {
        if (e.type == 12) {
          std::uint64_t bits;
          std::memcpy(&bits, &v, sizeof bits);
          put(data, bits, 8);
        } else {
          put(data, static_cast<std::uint64_t>(v), size);
        }
      }
      if (tag == 273) strip_field = 8 + dir.size();
      if (data.size() <= 4) {
        data.resize(4, '\0');
        dir += data;
      } else {
        if (extra.size() % 2) extra.push_back('\0');  // word alignment
        put(dir, extra_start + extra.size(), 4);
        extra += data;
      }
    }
    put(dir, 0, 4);  // no next directory
    std::string file = "II";
    put(file, 42, 2);
    put(file, dir_start, 4);
    file += dir;
    file += extra;
    const std::size_t strip_start = file.size();
    for (int i = 0; i < 4; ++i) file[strip_field + i] = static_cast<char>((strip_start >> (8 * i)) & 0xff);
    file += strip;
    return file;
  }

 private:
  static void put(std::string& s, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  struct Entry {
    std::uint16_t type;
    std::vector<double> values;
  };
  std::map<std::uint16_t, Entry> entries_;  // sorted by tag, as TIFF requires
};

std::optional<int> epsg_code(const std::string& crs) {
  const std::optional<int> code = geo::epsg_code(crs);
  if (!code || *code >= kUserDefined) return std::nullopt;
  return code;
}

std::string encode_geotiff(const std::vector<std::uint8_t>& mask, int width, int height, const GeoReference& g) {
  std::string strip;
  for (int y = 0; y < height; ++y) packbits_row(mask.data() + static_cast<std::size_t>(y) * width, width, strip);
  TiffWriter t;
  t.entry(256, 4, {static_cast<double>(width)});
  t.entry(257, 4, {static_cast<double>(height)});
  t.entry(258, 3, {8});
  t.entry(259, 3, {32773});  // PackBits
  t.entry(262, 3, {1});      // BlackIsZero
  t.entry(277, 3, {1});
  t.entry(278, 4, {static_cast<double>(height)});
  t.entry(284, 3, {1});
  if (g.valid) {
    if (g.rotated()) {
      t.entry(kModelTransformation, 12,
              {g.pixel_x, g.rotation_x, 0, g.origin_x, g.rotation_y, g.pixel_y, 0, g.origin_y, 0, 0, 0, 0, 0, 0, 0, 1});
    } else {
      t.entry(kModelPixelScale, 12, {g.pixel_x, -g.pixel_y, 0});
      t.entry(kModelTiepoint, 12, {0, 0, 0, g.origin_x, g.origin_y, 0});
    }
    std::vector<std::array<double, 2>> keys = {{kRasterTypeKey, 1}};  // PixelIsArea
    if (auto code = epsg_code(g.crs)) {
      // EPSG 4000-4999 are geographic 2D CRSs; the rest are taken as projected.
      const bool geographic = *code >= 4000 && *code < 5000;
      keys.push_back({kModelTypeKey, geographic ? 2.0 : 1.0});
      keys.push_back({static_cast<double>(geographic ? kGeographicTypeKey : kProjectedCsTypeKey), static_cast<double>(*code)});
    }
    std::sort(keys.begin(), keys.end());
    std::vector<double> dir = {1, 1, 0, static_cast<double>(keys.size())};
    for (const auto& k : keys) dir.insert(dir.end(), {k[0], 0, 1, k[1]});
    t.entry(kGeoKeyDirectory, 3, dir);
  }
  return t.write(strip);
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
  const std::string format = in->format_name();
  in->close();
  for (const float v : r.data)
    if (!std::isfinite(v)) throw InputError(path, "the image holds a pixel value that is not a finite number");
  if (format == "tiff") r.georef = georeference_from_tiff(path, r.width, r.height);
  if (!r.georef.valid) {
    for (const std::string& w : world_file_candidates(path)) {
      if (auto text = world_file_text_at(w)) {
        r.georef = parse_world_file(*text, w);
        if (const std::string problem = georeference_problem(r.georef, r.width, r.height); !problem.empty())
          throw InputError(w, "world file: " + problem);
        break;
      }
    }
  }
  return r;
}

std::string encode_coverage(const std::vector<std::uint8_t>& mask, int width, int height, const GeoReference& g,
                            const std::string& path_for_format) {
  if (mask.size() != static_cast<std::size_t>(width) * height) throw std::logic_error("encode_coverage: mask size");
  const std::string ext = extension_of(path_for_format);
  if (ext == ".tif" || ext == ".tiff") return encode_geotiff(mask, width, height, g);
  if (ext == ".png" || path_for_format == "-") return encode_png(mask, width, height);
  throw UsageError(path_for_format, "coverage output must be .png, .tif or .tiff");
}

}  // namespace gf::coverage
