// PLY models through mesh::read_model.
#include "model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gf::fuzz::read_model_file(data, size, ".ply");
}
