// ppm-place --set NAME=VALUE arguments, one per line, over the built-in presets.
#include <sstream>
#include <vector>

#include "core/paths.h"
#include "fuzz.h"
#include "io/geojson.h"
#include "ppm/presets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  static const nlohmann::json builtin = io::read_json_file(config_file("zones.json"));
  return fuzz::run([&] {
    std::vector<std::string> sets;
    std::istringstream lines{std::string(fuzz::text(data, size))};
    for (std::string line; std::getline(lines, line);) sets.push_back(line);
    ppm::make_presets(builtin, nullptr, "", sets);
  });
}
