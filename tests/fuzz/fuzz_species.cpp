// A species catalogue (ppm-place and grow-trees --species, the layout of
// configs/species.json) and every species' growth parameters, as grow-trees
// checks them before any work.
#include "fuzz.h"
#include "growth/growth_params.h"
#include "io/json.h"
#include "ppm/species.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  return fuzz::run([&] {
    const ppm::SpeciesCatalogue catalogue =
        ppm::parse_species(io::parse_json(fuzz::text(data, size), "species.json"), "species.json");
    for (const ppm::Species& s : catalogue.species) growth::growth_params_for(s);
  });
}
