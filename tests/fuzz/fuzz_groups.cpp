// Groups files (gestalt-group -o, read by abstract).
#include "fuzz.h"
#include "gestalt/groups_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gf::fuzz::run([&] { gf::gestalt::parse_groups(gf::fuzz::text(data, size), "groups.json"); });
}
