// The GDAL adapter behind io/vector.h: vector formats other than GeoJSON,
// read from and written to GDAL's in-memory files (/vsimem), never to paths
// of the user's, under one mutex.
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <gdal_utils.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <mutex>

#include "adapters/gdal_common.h"
#include "core/error.h"
#include "core/output.h"
#include "io/json.h"
#include "io/vector.h"

namespace gf::io::detail {

namespace {

namespace fs = std::filesystem;

// One mutex, one registration and one message capture for all of GDAL (adapters/gdal_common.h).
std::mutex& gdal_mutex() { return gdal::mutex(); }
void init_gdal() { gdal::init(); }
using gdal::Capture;
using gdal::MemDir;

const char* driver_name(VectorFormat format) {
  switch (format) {
    case VectorFormat::geojson:
      return "GeoJSON";
    case VectorFormat::geojsonseq:
      return "GeoJSONSeq";
    case VectorFormat::gpkg:
      return "GPKG";
    case VectorFormat::shapefile:
      return "ESRI Shapefile";
    case VectorFormat::flatgeobuf:
      return "FlatGeobuf";
  }
  return "GeoJSON";
}

const char* format_title(VectorFormat format) {
  switch (format) {
    case VectorFormat::geojson:
      return "GeoJSON file";
    case VectorFormat::geojsonseq:
      return "GeoJSON text sequence";
    case VectorFormat::gpkg:
      return "GeoPackage";
    case VectorFormat::shapefile:
      return "Shapefile";
    case VectorFormat::flatgeobuf:
      return "FlatGeobuf file";
  }
  return "file";
}

// The sibling of a Shapefile's .shp with extension `ext` (either case), or "".
std::string sibling(const fs::path& shp, const std::string& ext) {
  for (const std::string& e : {ext, [&] {
                                 std::string u = ext;
                                 for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
                                 return u;
                               }()}) {
    fs::path p = shp;
    p.replace_extension(e);
    std::error_code ec;
    if (fs::exists(p, ec)) return p.string();
  }
  return "";
}

Json field_value(OGRFeatureH f, int i) {
  OGRFieldDefnH d = OGR_F_GetFieldDefnRef(f, i);
  switch (OGR_Fld_GetType(d)) {
    case OFTInteger:
      if (OGR_Fld_GetSubType(d) == OFSTBoolean) return OGR_F_GetFieldAsInteger(f, i) != 0;
      return OGR_F_GetFieldAsInteger(f, i);
    case OFTInteger64:
      return static_cast<long long>(OGR_F_GetFieldAsInteger64(f, i));
    case OFTReal:
      return OGR_F_GetFieldAsDouble(f, i);
    case OFTString: {
      const std::string s = OGR_F_GetFieldAsString(f, i);
      if (OGR_Fld_GetSubType(d) == OFSTJSON) {
        try {
          return parse_json(s, "field");
        } catch (const InputError&) {
          return s;
        }
      }
      return s;
    }
    case OFTIntegerList: {
      int n = 0;
      const int* v = OGR_F_GetFieldAsIntegerList(f, i, &n);
      return Json(std::vector<int>(v, v + n));
    }
    case OFTInteger64List: {
      int n = 0;
      const GIntBig* v = OGR_F_GetFieldAsInteger64List(f, i, &n);
      Json a = Json::array();
      for (int k = 0; k < n; ++k) a.push_back(static_cast<long long>(v[k]));
      return a;
    }
    case OFTRealList: {
      int n = 0;
      const double* v = OGR_F_GetFieldAsDoubleList(f, i, &n);
      return Json(std::vector<double>(v, v + n));
    }
    case OFTStringList: {
      Json a = Json::array();
      for (char** s = OGR_F_GetFieldAsStringList(f, i); s && *s; ++s) a.push_back(std::string(*s));
      return a;
    }
    default:
      return std::string(OGR_F_GetFieldAsString(f, i));
  }
}

Json geometry_json(OGRGeometryH g, const std::string& where) {
  if (!g) return nullptr;
  OGRGeometryH linear = nullptr;
  if (OGR_G_HasCurveGeometry(g, TRUE)) g = linear = OGR_G_GetLinearGeometry(g, 0.0, nullptr);
  const char* options[] = {"SIGNIFICANT_FIGURES=17", nullptr};
  char* text = OGR_G_ExportToJsonEx(g, const_cast<char**>(options));
  if (linear) OGR_G_DestroyGeometry(linear);
  if (!text) throw InputError(where, "geometry cannot be read");
  Json j;
  try {
    j = parse_json(text, where);
  } catch (...) {
    CPLFree(text);
    throw;
  }
  CPLFree(text);
  return j;
}

// The layer's CRS as a PROJ definition; "" for none or a local (engineering)
// CRS, which is what planar data of no known CRS is written with.
std::string layer_crs(OGRLayerH layer, const std::string& path) {
  OGRSpatialReferenceH srs = OGR_L_GetSpatialRef(layer);
  if (!srs || OSRIsLocal(srs)) return "";
  char* text = nullptr;
  const char* options[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  if (OSRExportToWktEx(srs, &text, options) != OGRERR_NONE || !text) {
    CPLFree(text);
    text = nullptr;
    if (OSRExportToPROJJSON(srs, &text, nullptr) != OGRERR_NONE || !text) {
      CPLFree(text);
      throw InputError(path, "the layer's CRS cannot be read");
    }
  }
  std::string s = text;
  CPLFree(text);
  return s;
}

// The name of a planar CRS of unknown kind: metres east and north.
constexpr const char* kLocalMetres =
    "LOCAL_CS[\"unknown planar metres\",UNIT[\"metre\",1],AXIS[\"Easting\",EAST],AXIS[\"Northing\",NORTH]]";

}  // namespace

GeoJsonDocument gdal_read(const std::string& path, VectorFormat format, const VectorReadOptions& options) {
  // Our own reads first: the same checks as every input, and GDAL sees no path of ours.
  std::vector<std::pair<std::string, std::string>> files;  // name in /vsimem, bytes
  const fs::path p(path);
  const std::string stem = p.stem().string().empty() ? "data" : p.stem().string();
  if (format == VectorFormat::shapefile) {
    files.emplace_back(stem + ".shp", read_file(path));
    for (const char* ext : {".shx", ".dbf"}) {
      const std::string s = sibling(p, ext);
      if (s.empty())
        throw InputError(path, std::string("the Shapefile has no ") + ext +
                                   " beside it (a Shapefile is the .shp with its "
                                   ".shx and .dbf)");
      files.emplace_back(stem + ext, read_file(s));
    }
    for (const char* ext : {".prj", ".cpg"}) {
      const std::string s = sibling(p, ext);
      if (!s.empty()) files.emplace_back(stem + ext, read_file(s));
    }
  } else {
    const char* ext = format == VectorFormat::gpkg         ? ".gpkg"
                      : format == VectorFormat::flatgeobuf ? ".fgb"
                                                           : ".geojsons";
    files.emplace_back(stem + ext, read_file(path));
  }

  std::lock_guard lock(gdal_mutex());
  init_gdal();
  Capture capture;
  MemDir dir;
  std::string main;
  for (auto& [name, bytes] : files) {
    const std::string m = dir.put(name, std::move(bytes));
    if (main.empty()) main = m;
  }
  const char* drivers[] = {driver_name(format), nullptr};
  GDALDatasetH ds = GDALOpenEx(main.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers, nullptr, nullptr);
  if (!ds)
    throw InputError(path,
                     std::string("not a ") + format_title(format) + " (" + capture.why("GDAL cannot open it") + ")");
  struct Closer {
    GDALDatasetH ds;
    ~Closer() { GDALClose(ds); }
  } closer{ds};

  const int n = GDALDatasetGetLayerCount(ds);
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.emplace_back(OGR_L_GetName(GDALDatasetGetLayer(ds, i)));
  auto list = [&] {
    std::string s;
    for (const auto& name : names) s += (s.empty() ? "" : ", ") + name;
    return s.empty() ? std::string("none") : s;
  };
  OGRLayerH layer = nullptr;
  if (!options.layer.empty()) {
    layer = GDALDatasetGetLayerByName(ds, options.layer.c_str());
    if (!layer) throw InputError(path, "no layer '" + options.layer + "' (layers: " + list() + ")");
  } else if (n == 1) {
    layer = GDALDatasetGetLayer(ds, 0);
  } else if (n > 1 && !options.role.empty() && GDALDatasetGetLayerByName(ds, options.role.c_str())) {
    layer = GDALDatasetGetLayerByName(ds, options.role.c_str());
  } else if (n == 0) {
    throw InputError(path, "the file has no vector layer");
  } else {
    throw InputError(path, "the file has " + std::to_string(n) + " layers (" + list() + "); name one with --layer" +
                               (options.role.empty() ? "" : " or call it '" + options.role + "'"));
  }

  GeoJsonDocument doc;
  doc.path = path;
  doc.crs = layer_crs(layer, path);
  doc.unstated_is_wgs84 = false;
  doc.root = {{"type", "FeatureCollection"}, {"features", Json::array()}};
  OGRFeatureDefnH defn = OGR_L_GetLayerDefn(layer);
  bool has_id_field = false;
  for (int i = 0; i < OGR_FD_GetFieldCount(defn); ++i)
    if (std::string(OGR_Fld_GetNameRef(OGR_FD_GetFieldDefn(defn, i))) == "id") has_id_field = true;
  Json& features = doc.root["features"];
  OGR_L_ResetReading(layer);
  std::size_t index = 0;
  while (OGRFeatureH f = OGR_L_GetNextFeature(layer)) {
    struct FeatureCloser {
      OGRFeatureH f;
      ~FeatureCloser() { OGR_F_Destroy(f); }
    } fc{f};
    const std::string where = path + ": feature " + std::to_string(index++);
    Json feature = {{"type", "Feature"}, {"properties", Json::object()}};
    if (!has_id_field && OGR_F_GetFID(f) != OGRNullFID) feature["id"] = static_cast<long long>(OGR_F_GetFID(f));
    // A null field is an attribute the feature does not have (a lot's
    // "kind" in a table that also holds buildings), as in GeoJSON.
    for (int i = 0; i < OGR_F_GetFieldCount(f); ++i)
      if (OGR_F_IsFieldSetAndNotNull(f, i))
        feature["properties"][OGR_Fld_GetNameRef(OGR_F_GetFieldDefnRef(f, i))] = field_value(f, i);
    feature["geometry"] = geometry_json(OGR_F_GetGeometryRef(f), where);
    features.push_back(std::move(feature));
  }
  if (!capture.messages.failure.empty()) throw InputError(path, capture.messages.failure);
  return doc;
}

std::vector<std::pair<std::string, std::string>> gdal_write(const std::string& path, const std::string& geojson,
                                                            bool crs, VectorFormat format, const WarnFn& warn) {
  const fs::path target(path);
  const std::string name = target.filename().string();
  const std::string stem = target.stem().string();
  std::lock_guard lock(gdal_mutex());
  init_gdal();
  Capture capture;
  MemDir dir;
  const std::string src_path = dir.put("source.geojson", geojson);
  VSIMkdir((dir.path() + "/out").c_str(), 0755);
  const std::string dst_path = dir.path() + "/out/" + name;

  const char* drivers[] = {"GeoJSON", nullptr};
  GDALDatasetH src = GDALOpenEx(src_path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers, nullptr, nullptr);
  if (!src) throw WriteError(path, "cannot convert the output (" + capture.why("GDAL cannot read it") + ")");
  struct Closer {
    GDALDatasetH ds;
    ~Closer() {
      if (ds) GDALClose(ds);
    }
  } src_closer{src};

  CPLStringList args;
  args.AddString("-f");
  args.AddString(driver_name(format));
  args.AddString("-nln");
  args.AddString(stem.c_str());
  if (!crs) {  // else GDAL would take the GeoJSON for WGS 84
    args.AddString("-a_srs");
    args.AddString(kLocalMetres);
  }
  if (format == VectorFormat::shapefile) {
    args.AddString("-lco");
    args.AddString("ENCODING=UTF-8");
    args.AddString("-lco");
    args.AddString("DBF_DATE_LAST_UPDATE=2000-01-01");
  }
  GDALVectorTranslateOptions* opts = GDALVectorTranslateOptionsNew(args.List(), nullptr);
  if (!opts) throw WriteError(path, "cannot convert the output (" + capture.why("bad conversion options") + ")");
  int usage_error = 0;
  GDALDatasetH dst = GDALVectorTranslate(dst_path.c_str(), nullptr, 1, &src, opts, &usage_error);
  GDALVectorTranslateOptionsFree(opts);
  const bool failed = !dst || !capture.messages.failure.empty();
  if (dst) GDALClose(dst);
  if (failed || !capture.messages.failure.empty())
    throw InputError(
        path, std::string("cannot write a ") + format_title(format) + ": " + capture.why("the conversion failed"));
  for (const std::string& w : capture.messages.warnings) warn(path, w);

  std::vector<std::pair<std::string, std::string>> out;
  std::pair<std::string, std::string> main;
  char** entries = VSIReadDir((dir.path() + "/out").c_str());
  std::vector<std::string> members;
  for (char** e = entries; e && *e; ++e) members.emplace_back(*e);
  CSLDestroy(entries);
  std::sort(members.begin(), members.end());
  for (const std::string& m : members) {
    vsi_l_offset size = 0;
    const std::string mp = dir.path() + "/out/" + m;
    GByte* data = VSIGetMemFileBuffer(mp.c_str(), &size, FALSE);
    if (!data) continue;
    std::pair<std::string, std::string> file{(target.parent_path() / m).string(),
                                             std::string(reinterpret_cast<const char*>(data), size)};
    if (m == name)
      main = std::move(file);
    else
      out.push_back(std::move(file));
  }
  if (main.first.empty()) throw WriteError(path, "GDAL wrote no file");
  out.push_back(std::move(main));  // the file the user named last, after its companions
  return out;
}

}  // namespace gf::io::detail
