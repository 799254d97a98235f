// Lots, buildings and roads (GeoJSON in metres) as ppm-place reads them: each
// feature's properties (zone, strategy layers, ppm parameters, species,
// edge_clearance; a building's height, doors, windows; a road's clearance),
// buildings subtracted, roads attached, and every lot's plan resolved against
// the built-in presets and species. Bad features are skipped with a warning,
// so that the ones after them are read too.
#include "core/paths.h"
#include "fuzz.h"
#include "io/geojson.h"
#include "ppm/place.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  static const ppm::Presets presets = ppm::make_presets(io::read_json_file(config_file("zones.json")), nullptr, "", {});
  static const ppm::SpeciesCatalogue catalogue = ppm::load_species(config_file("species.json"));
  return fuzz::run([&] {
    const io::GeoJsonDocument doc = io::parse_geojson(std::string(fuzz::text(data, size)), "lots.geojson");
    const geo::Projection metres;
    ppm::Site site;
    const ppm::SiteOptions options{"other", true, ""};
    ppm::add_features(site, io::read_features(doc, metres), doc, metres, options,
                      [](const std::string&, const std::string&) {});
    ppm::attach_roads(site);
    ppm::check_unique_lot_ids(site);
    ppm::plan_lots(site, presets, catalogue, ppm::PlacementOptions{});
  });
}
