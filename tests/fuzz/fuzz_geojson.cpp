// GeoJSON: parsing, bounds and precision, the projection chosen from the
// lon/lat bounds (metres when they are no lon/lat), the features in local
// metres, and their geometry written back.
#include <algorithm>

#include "fuzz.h"
#include "io/geojson.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gf::fuzz::run([&] {
    using namespace gf;
    const io::GeoJsonDocument doc = io::parse_geojson(std::string(fuzz::text(data, size)), "fuzz.geojson");
    io::coordinate_bounds(doc);
    const int decimals = std::clamp(io::coordinate_decimals(doc), 3, 12);
    geo::Projection projection;
    try {
      projection = io::choose_projection({&doc}, geo::Units::lonlat);
    } catch (const InputError&) {
      projection = io::choose_projection({&doc}, geo::Units::metres);
    }
    for (const io::Feature& f : io::read_features(doc, projection)) {
      if (!f.polygons.empty()) io::polygon_geometry(f.polygons, projection, decimals);
      for (const geo::Vec2& p : f.points) io::point_geometry(p, projection, decimals);
    }
  });
}
