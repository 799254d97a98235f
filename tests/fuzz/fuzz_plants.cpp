// Plants (GeoJSON points in metres, as ppm-place writes them) as grow-trees
// reads them: id, lot_id, species, age, pruning and height checked against
// one 100 m x 100 m lot "a" and the built-in species. Bad plants are skipped
// with a warning, so that the ones after them are read too.
#include "core/paths.h"
#include "fuzz.h"
#include "growth/plants_input.h"

namespace {

gf::ppm::Site one_lot_site() {
  using namespace gf;
  const io::GeoJsonDocument doc = io::parse_geojson(R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"id": "a", "zone": "residential"},
       "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [100, 0], [100, 100], [0, 100], [0, 0]]]}}]})",
                                                    "lot.geojson");
  const geo::Projection metres;
  ppm::Site site;
  ppm::add_features(site, io::read_features(doc, metres), doc, metres, ppm::SiteOptions{"other", false, ""},
                    [](const std::string&, const std::string&) {});
  return site;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  static const ppm::Site site = one_lot_site();
  static const ppm::SpeciesCatalogue catalogue = ppm::load_species(config_file("species.json"));
  return fuzz::run([&] {
    const io::GeoJsonDocument doc = io::parse_geojson(std::string(fuzz::text(data, size)), "plants.geojson");
    const geo::Projection metres;
    growth::PlantsInputOptions options;
    options.skip_invalid = true;
    growth::read_plants(io::read_features(doc, metres), site, catalogue, options,
                        [](const std::string&, const std::string&) {});
  });
}
