// World files (.pgw, .tfw, .wld: six numbers beside an image).
#include "coverage/raster.h"
#include "fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gf::fuzz::run([&] { gf::coverage::parse_world_file(std::string(gf::fuzz::text(data, size)), "raster.pgw"); });
}
