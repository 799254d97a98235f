// A gestalt-group --config file over the default settings.
#include "fuzz.h"
#include "gestalt/settings.h"
#include "io/json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  return fuzz::run([&] {
    gestalt::GroupingSettings settings;
    gestalt::apply_grouping_config(io::parse_json(fuzz::text(data, size), "config.json"), "config.json", settings);
  });
}
