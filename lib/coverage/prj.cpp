// .prj text for the CRS families of coverage/raster.h's prj_text.
#include <filesystem>
#include <optional>
#include <string>

#include "coverage/raster.h"
#include "geo/projection.h"

namespace gf::coverage {

namespace {

struct Datum {
  const char* gcs;       // "GCS_WGS_1984"
  const char* datum;     // "D_WGS_1984"
  const char* spheroid;  // "WGS_1984",6378137.0,298.257223563
  const char* prefix;    // of the projected name: "WGS_1984"
};

constexpr Datum kWgs84{"GCS_WGS_1984", "D_WGS_1984", "\"WGS_1984\",6378137.0,298.257223563", "WGS_1984"};
constexpr Datum kNad83{"GCS_North_American_1983", "D_North_American_1983", "\"GRS_1980\",6378137.0,298.257222101",
                       "NAD_1983"};
constexpr Datum kEtrs89{"GCS_ETRS_1989", "D_ETRS_1989", "\"GRS_1980\",6378137.0,298.257222101", "ETRS_1989"};

std::string geogcs(const Datum& d) {
  return std::string("GEOGCS[\"") + d.gcs + "\",DATUM[\"" + d.datum + "\",SPHEROID[" + d.spheroid +
         "]],PRIMEM[\"Greenwich\",0.0],UNIT[\"Degree\",0.0174532925199433]]";
}

std::string utm(const Datum& d, int zone, bool north) {
  const std::string z = std::to_string(zone) + (north ? "N" : "S");
  return std::string("PROJCS[\"") + d.prefix + "_UTM_Zone_" + z + "\"," + geogcs(d) +
         ",PROJECTION[\"Transverse_Mercator\"],PARAMETER[\"False_Easting\",500000.0],PARAMETER[\"False_Northing\"," +
         (north ? "0.0" : "10000000.0") + "],PARAMETER[\"Central_Meridian\"," + std::to_string(6 * zone - 183) +
         ".0],PARAMETER[\"Scale_Factor\",0.9996],PARAMETER[\"Latitude_Of_Origin\",0.0],UNIT[\"Meter\",1.0]]";
}

}  // namespace

std::string prj_text(const std::string& crs) {
  const std::optional<geo::MapCrs> m = geo::MapCrs::from_name(crs);
  if (!m) return "";
  switch (m->kind()) {
    case geo::MapCrs::Kind::lonlat: return geogcs(kWgs84);
    case geo::MapCrs::Kind::web_mercator: return "";
    case geo::MapCrs::Kind::utm: break;
  }
  switch (m->datum()) {
    case geo::MapCrs::Datum::wgs84: return utm(kWgs84, m->zone(), m->north());
    case geo::MapCrs::Datum::nad83: return utm(kNad83, m->zone(), m->north());
    case geo::MapCrs::Datum::etrs89: return utm(kEtrs89, m->zone(), m->north());
  }
  return "";
}

std::string prj_path(const std::string& image_path) {
  return std::filesystem::path(image_path).replace_extension(".prj").string();
}

}  // namespace gf::coverage
