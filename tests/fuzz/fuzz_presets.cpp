// A ppm-place --config file (the layout of configs/zones.json) merged over
// the built-in presets, as ppm-place combines them.
#include "core/paths.h"
#include "fuzz.h"
#include "io/geojson.h"
#include "io/json.h"
#include "ppm/presets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  static const nlohmann::json builtin = io::read_json_file(config_file("zones.json"));
  return fuzz::run([&] {
    const nlohmann::json user = io::parse_json(fuzz::text(data, size), "config.json");
    ppm::make_presets(builtin, &user, "config.json", {});
  });
}
