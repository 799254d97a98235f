// .prj text of coverage/raster.h's prj_text: PROJ writes the ESRI WKT 1.
#include <filesystem>
#include <string>

#include "coverage/raster.h"
#include "geo/crs.h"

namespace gf::coverage {

std::string prj_text(const std::string& crs) {
  if (crs.empty()) return "";
  return geo::Crs::parse(crs, "CRS").wkt(/*esri=*/true);
}

std::string prj_path(const std::string& image_path) {
  return std::filesystem::path(image_path).replace_extension(".prj").string();
}

}  // namespace gf::coverage
